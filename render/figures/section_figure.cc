#include "figures/section_figure.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "core/integrable_cases.h"
#include "draw/render_error.h"
#include "figures/integrable_overlays.h"
#include "figures/panel.h"

namespace atlas {
namespace {

const Colour kInk{0.08f, 0.08f, 0.08f, 1};
constexpr float kPad = 3, kTick = 2.5f, kGap = 2.0f, kThin = 0.5f;
// Tableau 10: ten hues told apart on screen and in print.
const Rgb kOrbitPalette[] = {{0.122f, 0.467f, 0.706f}, {1.000f, 0.498f, 0.055f},
                             {0.173f, 0.627f, 0.173f}, {0.839f, 0.153f, 0.157f},
                             {0.580f, 0.404f, 0.741f}, {0.549f, 0.337f, 0.294f},
                             {0.890f, 0.467f, 0.761f}, {0.498f, 0.498f, 0.498f},
                             {0.737f, 0.741f, 0.133f}, {0.090f, 0.745f, 0.812f}};

struct Axis {
  double lo = 0, hi = 1;
  std::vector<double> ticks;
  std::vector<std::string> labels;
};

// φ spans the circle: −π … π with ticks at multiples of π/2.
Axis AngleAxis() {
  Axis a{-std::numbers::pi, std::numbers::pi, {}, {}};
  const char* labels[] = {"\u2212\u03c0", "\u2212\u03c0/2", "0", "\u03c0/2", "\u03c0"};
  for (int k = 0; k < 5; ++k) {
    a.ticks.push_back((k - 2) * std::numbers::pi / 2);
    a.labels.push_back(labels[k]);
  }
  return a;
}

// The values' range widened by 4 % on each side (a dot on the edge stays
// whole), with nice ticks inside it.
Axis ValueAxis(double lo, double hi, int target) {
  if (!(hi > lo)) {
    const double half = std::max(std::abs(lo) * 0.05, 0.05);
    lo -= half;
    hi += half;
  }
  const double margin = 0.04 * (hi - lo);
  Axis a{lo - margin, hi + margin, {}, {}};
  const AxisTicks ticks = MakeAxisTicks(a.lo, a.hi, target);
  a.ticks = ticks.values;
  a.labels = ticks.labels;
  return a;
}

bool IsDefaultPlane(const SectionPlane& plane) {
  return plane.normal == State::Unit(5) && plane.offset == 0;
}

std::string PlaneTitle(const SectionPlane& plane) {
  std::string direction;
  switch (plane.direction) {
    case SectionPlane::Direction::kIncreasing:
      direction = IsDefaultPlane(plane) ? "d\u0393\u2083/dt > 0" : "increasing";
      break;
    case SectionPlane::Direction::kDecreasing:
      direction = IsDefaultPlane(plane) ? "d\u0393\u2083/dt < 0" : "decreasing";
      break;
    case SectionPlane::Direction::kBoth:
      direction = "both ways";
      break;
  }
  if (IsDefaultPlane(plane)) return "\u0393\u2083 = 0, " + direction;
  char text[64];
  std::snprintf(text, sizeof text, "\u27e8n, x\u27e9 = %g, ", plane.offset);
  return text + direction;
}

double ColourValue(const SectionOrbit& orbit, SectionColouring colouring) {
  if (!orbit.on_surface) return std::nan("");
  return colouring == SectionColouring::kFli ? orbit.orbit.indicators.fli
                                             : orbit.orbit.indicators.mle;
}

}  // namespace

std::string_view SectionColouringName(SectionColouring colouring) {
  switch (colouring) {
    case SectionColouring::kOrbit:
      return "orbit";
    case SectionColouring::kMle:
      return "mle";
    case SectionColouring::kFli:
      return "fli";
  }
  return "mle";
}

std::optional<SectionColouring> ParseSectionColouring(std::string_view name) {
  for (SectionColouring c :
       {SectionColouring::kOrbit, SectionColouring::kMle, SectionColouring::kFli}) {
    if (SectionColouringName(c) == name) return c;
  }
  return std::nullopt;
}

bool SectionFigureOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  for (const std::string* name : {&x, &y}) {
    if (FindSectionCoordinate(*name) == nullptr) {
      std::string known;
      for (const SectionCoordinate& c : SectionCoordinates()) {
        known += (known.empty() ? "" : ", ") + std::string(c.name);
      }
      return fail("section figure: unknown coordinate '" + *name + "' (one of " + known + ")");
    }
  }
  if (x == y) return fail("section figure: the two coordinates must differ");
  if (!(width >= 150 && width <= 2000)) {
    return fail("section figure: the width must be 150 to 2000 pt");
  }
  if (!(dot > 0 && dot <= 10)) return fail("section figure: the dot must be 0 to 10 pt across");
  return true;
}

Point SectionFigure::DataToPoint(double x, double y) const {
  return {plot.x + static_cast<float>((x - x_min) / (x_max - x_min)) * plot.width,
          plot.bottom() - static_cast<float>((y - y_min) / (y_max - y_min)) * plot.height};
}

namespace {

// OKLCh (Ottosson's Oklab in polar form: lightness, chroma, hue in radians)
// to sRGB, clamped to the gamut.
Rgb FromOklch(double L, double C, double h) {
  const double a = C * std::cos(h), b = C * std::sin(h);
  const double l = std::pow(L + 0.3963377774 * a + 0.2158037573 * b, 3);
  const double m = std::pow(L - 0.1055613458 * a - 0.0638541728 * b, 3);
  const double s = std::pow(L - 0.0894841775 * a - 1.2914855480 * b, 3);
  auto encode = [](double linear) {
    linear = std::clamp(linear, 0.0, 1.0);
    return static_cast<float>(linear <= 0.0031308 ? 12.92 * linear
                                                  : 1.055 * std::pow(linear, 1 / 2.4) - 0.055);
  };
  return {encode(4.0767416621 * l - 3.3077115913 * m + 0.2309699292 * s),
          encode(-1.2684380046 * l + 2.6097574011 * m - 0.3413193965 * s),
          encode(-0.0041960863 * l - 0.7034186147 * m + 1.7076147010 * s)};
}

}  // namespace

Rgb OrbitColour(int k, int orbits) {
  constexpr int kPalette = sizeof kOrbitPalette / sizeof kOrbitPalette[0];
  const int n = std::max(orbits, 1);
  k = ((k % n) + n) % n;
  if (n <= kPalette) return kOrbitPalette[k];
  // More orbits than the palette has hues: n hues evenly round the OKLCh
  // circle, every second one lighter, so that each orbit has a colour of
  // its own and the two of neighbouring hue differ in lightness too.
  constexpr double kChroma = 0.12;  // inside the sRGB gamut at both lightnesses for most hues
  const double lightness = k % 2 == 0 ? 0.58 : 0.76;
  return FromOklch(lightness, kChroma, 2 * std::numbers::pi * k / n);
}

SectionFigure DrawSectionFigure(const std::shared_ptr<const Font>& font,
                                const SectionResult& section, const SectionFigureOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw RenderError(error);
  if (!font) throw RenderError("section figure: no font");
  if (section.CrossingCount() == 0) {
    throw RenderError(
        "section figure: no orbit crossed the plane; use a longer --time, more --samples or "
        "another energy or plane");
  }
  const SectionCoordinate& cx = *FindSectionCoordinate(options.x);
  const SectionCoordinate& cy = *FindSectionCoordinate(options.y);
  const Body& body = section.options.body;

  // The data and its limits.
  double x_lo = INFINITY, x_hi = -INFINITY, y_lo = INFINITY, y_hi = -INFINITY;
  std::vector<double> colour_values;
  for (const SectionOrbit& orbit : section.orbits) {
    for (const SectionCrossing& c : orbit.crossings) {
      x_lo = std::min(x_lo, cx.value(body, c.x));
      x_hi = std::max(x_hi, cx.value(body, c.x));
      y_lo = std::min(y_lo, cy.value(body, c.x));
      y_hi = std::max(y_hi, cy.value(body, c.x));
    }
    const double v = ColourValue(orbit, options.colour_by);
    if (!orbit.crossings.empty() && std::isfinite(v)) colour_values.push_back(v);
  }
  const Axis x_axis = cx.name == "phi" ? AngleAxis() : ValueAxis(x_lo, x_hi, 6);
  const Axis y_axis = cy.name == "phi" ? AngleAxis() : ValueAxis(y_lo, y_hi, 8);

  SectionFigure figure;
  if (options.colour_by != SectionColouring::kOrbit) {
    ColourScaleSpec spec;
    spec.colormap = "viridis";
    figure.scale = ChooseColourScale(colour_values, spec);
  }

  // Layout, top to bottom: title, subtitle, plot, x ticks and label, colour
  // bar with its ticks and label (or the colouring's note).
  auto line_height = [&](double size) {
    return static_cast<float>(font->Layout("Ag", size).height());
  };
  const float width = static_cast<float>(options.width);
  const float title_h = line_height(options.title_pt), tick_h = line_height(options.tick_pt),
              label_h = line_height(options.label_pt);
  const float y_tick_w = WidestLabel(*font, y_axis.labels, options.tick_pt);
  const float left = kPad + label_h + kGap + y_tick_w + kGap + kTick;
  const float x_tick_half = 0.5f * WidestLabel(*font, x_axis.labels, options.tick_pt);
  const float right = std::max(kPad + 2, x_tick_half + 1);
  const float plot_w = width - left - right;
  const float plot_h = plot_w * 0.8f;
  const float top = kPad + title_h + 1.5f + tick_h + 4;
  figure.plot = {left, top, plot_w, plot_h};
  figure.x_min = x_axis.lo;
  figure.x_max = x_axis.hi;
  figure.y_min = y_axis.lo;
  figure.y_max = y_axis.hi;
  float y = top + plot_h + kTick + kGap + tick_h + 1.5f + label_h + 5;
  Rect bar;
  if (figure.scale) {
    bar = {left + 4, y, plot_w - 8, 4.5f};
    y += bar.height + kTick + kGap + tick_h + 1.5f;
  }
  const float note_y = y;
  const float height = note_y + tick_h + kPad + 1;

  Drawing& d = figure.drawing = Drawing(width, height);
  d.FillRect({0, 0, width, height}, kWhite);

  // Title: the plane and the body's case; subtitle: the body, energy, leaf.
  const std::string regime(Regime(body));
  std::string title = "Poincar\u00e9 section " + PlaneTitle(section.options.plane);
  if (regime != "generic") title += ": " + IntegrableTopTitle(regime);
  double title_size = options.title_pt;
  while (title_size > 6 && font->MeasureWidth(title, title_size) > width - 6) title_size -= 0.25;
  d.DrawText(
      font, title, {width / 2, kPad},
      {.size = title_size, .colour = kInk, .h_align = HAlign::kCenter, .v_align = VAlign::kTop});
  char subtitle[256];
  const int n = std::snprintf(
      subtitle, sizeof subtitle, "I = (%g, %g, %g), \u03bc = (%g, %g, %g), H = %g", body.inertia[0],
      body.inertia[1], body.inertia[2], body.mu[0], body.mu[1], body.mu[2], section.options.energy);
  std::string sub(subtitle, static_cast<std::size_t>(std::max(0, n)));
  if (section.options.area) {
    std::snprintf(subtitle, sizeof subtitle, ", \u2113 = %g", *section.options.area);
    sub += subtitle;
  }
  std::snprintf(subtitle, sizeof subtitle, "; %zu orbits, T = %g", section.orbits.size(),
                section.options.orbit.indicators.time);
  sub += subtitle;
  double sub_size = options.tick_pt;
  while (sub_size > 5.5 && font->MeasureWidth(sub, sub_size) > width - 6) sub_size -= 0.25;
  d.DrawText(
      font, sub, {width / 2, kPad + title_h + 1.5f},
      {.size = sub_size, .colour = kInk, .h_align = HAlign::kCenter, .v_align = VAlign::kTop});

  // The dots. Coloured by an indicator, the most chaotic orbits go first so
  // that the regular curves (islands) stay visible on top of the sea.
  std::vector<std::size_t> order(section.orbits.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  if (figure.scale) {
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      const double va = ColourValue(section.orbits[a], options.colour_by);
      const double vb = ColourValue(section.orbits[b], options.colour_by);
      return (std::isnan(va) ? INFINITY : va) > (std::isnan(vb) ? INFINITY : vb);
    });
  }
  const float radius = static_cast<float>(options.dot / 2);
  int orbit_colours = 0;  // one per sample number
  for (const SectionOrbit& orbit : section.orbits)
    orbit_colours = std::max(orbit_colours, orbit.sample + 1);
  for (std::size_t k : order) {
    const SectionOrbit& orbit = section.orbits[k];
    const Colour colour =
        figure.scale ? Colour(figure.scale->ColourOf(ColourValue(orbit, options.colour_by)))
                     : Colour(OrbitColour(orbit.sample, orbit_colours));
    for (const SectionCrossing& c : orbit.crossings) {
      d.FillCircle(figure.DataToPoint(cx.value(body, c.x), cy.value(body, c.x)), radius, colour);
      ++figure.marks;
    }
  }

  // Axes.
  const Rect& plot = figure.plot;
  d.StrokeRect(plot, kThin, kInk);
  const TextStyle tick{.size = options.tick_pt, .colour = kInk};
  for (std::size_t k = 0; k < x_axis.ticks.size(); ++k) {
    const float px = figure.DataToPoint(x_axis.ticks[k], y_axis.lo).x;
    d.StrokeLine({px, plot.bottom()}, {px, plot.bottom() + kTick}, kThin, kInk);
    TextStyle s = tick;
    s.h_align = HAlign::kCenter;
    s.v_align = VAlign::kTop;
    d.DrawText(font, x_axis.labels[k], {px, plot.bottom() + kTick + kGap}, s);
  }
  for (std::size_t k = 0; k < y_axis.ticks.size(); ++k) {
    const float py = figure.DataToPoint(x_axis.lo, y_axis.ticks[k]).y;
    d.StrokeLine({plot.x - kTick, py}, {plot.x, py}, kThin, kInk);
    TextStyle s = tick;
    s.h_align = HAlign::kRight;
    s.v_align = VAlign::kMiddle;
    d.DrawText(font, y_axis.labels[k], {plot.x - kTick - kGap, py}, s);
  }
  const TextStyle label{.size = options.label_pt,
                        .colour = kInk,
                        .h_align = HAlign::kCenter,
                        .v_align = VAlign::kTop};
  d.DrawText(font, std::string(cx.label),
             {plot.x + plot.width / 2, plot.bottom() + kTick + kGap + tick_h + 1.5f}, label);
  TextStyle vertical = label;
  vertical.vertical = true;
  d.DrawText(font, std::string(cy.label), {kPad, plot.y + plot.height / 2}, vertical);

  // The colours' key.
  std::string note;
  if (figure.scale) {
    DrawColourBar(d, font, *figure.scale, bar, options.tick_pt);
    note = options.colour_by == SectionColouring::kFli
               ? "FLI of the orbit (ln of the tangent's growth)"
               : "maximal Lyapunov exponent of the orbit (t\u2080\u207b\u00b9)";
    if (!colour_values.empty()) note += "; 2\u201398 % of orbits";
  } else {
    note = "one colour per orbit (" + std::to_string(section.orbits.size()) + " orbits)";
  }
  double note_size = options.tick_pt;
  while (note_size > 5.5 && font->MeasureWidth(note, note_size) > width - 6) note_size -= 0.25;
  d.DrawText(
      font, note, {width / 2, note_y},
      {.size = note_size, .colour = kInk, .h_align = HAlign::kCenter, .v_align = VAlign::kTop});
  return figure;
}

}  // namespace atlas
