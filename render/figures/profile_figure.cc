#include "figures/profile_figure.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <span>
#include <vector>

#include "core/invariants.h"
#include "draw/render_error.h"
#include "figures/integrable_overlays.h"
#include "figures/panel.h"

namespace atlas {
namespace {

const Colour kInk{0.08f, 0.08f, 0.08f, 1};
const Colour kGrid{0.88f, 0.88f, 0.88f, 1};
// Okabe–Ito blue and orange, told apart in print and by colour-blind readers.
const Colour kBlue{0.0f, 0.45f, 0.70f, 1};
const Colour kBand{0.0f, 0.45f, 0.70f, 0.22f};
const Colour kOrange{0.90f, 0.62f, 0.0f, 1};
const Colour kVermilion{0.84f, 0.37f, 0.0f, 1};
constexpr float kPad = 3, kTick = 2.5f, kGap = 2.0f, kThin = 0.5f;
const float kDash[2] = {2.5f, 1.5f};
const float kDot[2] = {0.8f, 1.2f};

struct Axis {
  double lo = 0, hi = 1;
  std::vector<double> ticks;
  std::vector<std::string> labels;
  std::string factor;  // "×10ⁿ" of the labels, or empty
};

// [lo, hi] widened to whole ticks (so the top and bottom are labelled), as
// the control chart's axes are.
Axis WholeTickAxis(double lo, double hi, int target) {
  if (!(hi > lo)) {
    const double half = std::max(std::abs(lo) * 0.05, 0.05);
    lo -= half;
    hi += half;
  }
  const std::vector<double> first = NiceTicks(lo, hi, target);
  const double step = first.size() > 1 ? first[1] - first[0] : hi - lo;
  Axis a;
  a.lo = std::floor(lo / step + 1e-9) * step;
  a.hi = std::ceil(hi / step - 1e-9) * step;
  const AxisTicks ticks = MakeAxisTicks(a.lo, a.hi, target);
  a.ticks = ticks.values;
  a.labels = ticks.labels;
  a.factor = ticks.factor;
  return a;
}

// The energies' range widened by 4 % on each side, so that the end markers
// stay whole, with nice ticks inside it.
Axis EnergyAxis(double lo, double hi) {
  if (!(hi > lo)) {
    const double half = std::max(std::abs(lo) * 0.05, 0.05);
    lo -= half;
    hi += half;
  }
  const double margin = 0.04 * (hi - lo);
  Axis a;
  a.lo = lo - margin;
  a.hi = hi + margin;
  const AxisTicks ticks = MakeAxisTicks(a.lo, a.hi, 6);
  a.ticks = ticks.values;
  a.labels = ticks.labels;
  a.factor = ticks.factor;
  return a;
}

// A line through the finite points in order, broken where one is missing.
void StrokeBrokenLine(Drawing& d, const std::vector<std::optional<Point>>& points, float width,
                      const Colour& colour) {
  std::vector<Point> run;
  auto flush = [&] {
    if (run.size() > 1) d.StrokePolyline(run, width, colour);
    run.clear();
  };
  for (const std::optional<Point>& p : points) {
    if (p) {
      run.push_back(*p);
    } else {
      flush();
    }
  }
  flush();
}

double Fit(const Font& font, const std::string& text, double size, double width) {
  while (size > 5.5 && font.MeasureWidth(text, size) > width) size -= 0.25;
  return size;
}

}  // namespace

bool ProfileFigureOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (!(width >= 150 && width <= 2000)) {
    return fail("profile figure: the width must be 150 to 2000 pt");
  }
  if (!(marker > 0 && marker <= 10)) {
    return fail("profile figure: the marker must be 0 to 10 pt across");
  }
  return true;
}

Point ProfileFigure::DataToPoint(Plot plot, double h, double value) const {
  const Rect& r = plots[plot];
  return {r.x + static_cast<float>((h - x_min) / (x_max - x_min)) * r.width,
          r.bottom() -
              static_cast<float>((value - y_min[plot]) / (y_max[plot] - y_min[plot])) * r.height};
}

ProfileFigure DrawProfileFigure(const std::shared_ptr<const Font>& font,
                                const ProfileResult& profile, const ProfileFigureOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw RenderError(error);
  if (!font) throw RenderError("profile figure: no font");
  const std::size_t n = profile.energy.size();
  auto value = [&](ColumnId column, std::size_t k) { return profile.Value(column, k); };
  bool any_fraction = false;
  for (std::size_t k = 0; k < n; ++k) {
    any_fraction = any_fraction || std::isfinite(value(Col("chaotic_fraction"), k));
  }
  if (!any_fraction) {
    throw RenderError(
        "profile figure: no energy has a chaotic fraction (layers.indicators off, or no ok "
        "sample at any energy)");
  }
  const SweepConfig& config = profile.options.config;

  // The data's limits: f in [0, 1]; ⟨MLE⟩ and its interval with 0 and the
  // chaos threshold; the counts from 0 to at least 1.
  double mle_lo = std::min(0.0, config.chaos_threshold), mle_hi = config.chaos_threshold;
  double count_hi = 1;
  for (std::size_t k = 0; k < n; ++k) {
    for (ColumnId c : {Col("mle_mean"), Col("mle_mean_lower"), Col("mle_mean_upper")}) {
      if (std::isfinite(value(c, k))) {
        mle_lo = std::min(mle_lo, value(c, k));
        mle_hi = std::max(mle_hi, value(c, k));
      }
    }
    if (std::isfinite(value(Col("n_staude"), k))) {
      count_hi = std::max(count_hi, value(Col("n_staude"), k));
    }
  }
  const Axis x_axis = EnergyAxis(profile.energy.front(), profile.energy.back());
  Axis y_axes[3];
  y_axes[0] = {0, 1, {0, 0.25, 0.5, 0.75, 1}, {"0", "0.25", "0.5", "0.75", "1"}, ""};
  y_axes[1] = WholeTickAxis(mle_lo, mle_hi, 4);
  y_axes[2] = WholeTickAxis(0, count_hi, std::min(4, static_cast<int>(count_hi) + 1));
  if (y_axes[2].ticks.size() > 1 && y_axes[2].ticks[1] - y_axes[2].ticks[0] < 1) {
    // Counts are whole: ticks one apart at least.
    y_axes[2] = {0, std::ceil(count_hi), {}, {}, ""};
    for (int c = 0; c <= static_cast<int>(std::ceil(count_hi)); ++c) {
      y_axes[2].ticks.push_back(c);
      y_axes[2].labels.push_back(std::to_string(c));
    }
  }

  // Layout, top to bottom: title, subtitle, then each plot under its own
  // title line; the energy's ticks and label under the last.
  auto line_height = [&](double size) {
    return static_cast<float>(font->Layout("Ag", size).height());
  };
  const float width = static_cast<float>(options.width);
  const float title_h = line_height(options.title_pt), tick_h = line_height(options.tick_pt),
              label_h = line_height(options.label_pt);
  float y_tick_w = 0;
  for (const Axis& a : y_axes)
    y_tick_w = std::max(y_tick_w, WidestLabel(*font, a.labels, options.tick_pt));
  const float left = kPad + tick_h + kGap + y_tick_w + kGap + kTick;
  const float x_tick_half = 0.5f * WidestLabel(*font, x_axis.labels, options.tick_pt);
  const float right = std::max(kPad + 2, x_tick_half + 1);
  const float plot_w = width - left - right;
  const float plot_h = plot_w * 0.36f;
  float y = kPad + title_h + 1.5f + tick_h + 4;
  ProfileFigure figure;
  for (int p = 0; p < 3; ++p) {
    y += tick_h + 2;  // the plot's title
    figure.plots[p] = {left, y, plot_w, plot_h};
    figure.y_min[p] = y_axes[p].lo;
    figure.y_max[p] = y_axes[p].hi;
    y += plot_h + 5;
  }
  figure.x_min = x_axis.lo;
  figure.x_max = x_axis.hi;
  const float height = y - 5 + kTick + kGap + tick_h + 1.5f + label_h + kPad;
  Drawing& d = figure.drawing = Drawing(width, height);
  d.FillRect({0, 0, width, height}, kWhite);

  // Title: the body; subtitle: the key, the ensemble and the onset.
  const Body& body = profile.options.body;
  char text[320];
  std::snprintf(text, sizeof text, "Energy profile: I = (%g, %g, %g), \u03bc = (%g, %g, %g)",
                body.inertia[0], body.inertia[1], body.inertia[2], body.mu[0], body.mu[1],
                body.mu[2]);
  std::string title = text;
  const std::string regime(Regime(body));
  if (regime != "generic") title += ", " + IntegrableTopTitle(regime);
  d.DrawText(font, title, {width / 2, kPad},
             {.size = Fit(*font, title, options.title_pt, width - 6),
              .colour = kInk,
              .h_align = HAlign::kCenter,
              .v_align = VAlign::kTop});
  std::snprintf(text, sizeof text, "seed %llu, cell (%d, %d), panel %d; %d samples, T = %g",
                static_cast<unsigned long long>(config.seed), profile.options.cell.i,
                profile.options.cell.j, profile.options.cell.panel, config.samples, config.time);
  std::string subtitle = text;
  if (profile.onset) {
    if (std::isfinite(profile.onset->energy)) {
      std::snprintf(text, sizeof text, "; h_c = %.3g", profile.onset->energy);
      subtitle += text;
    } else {
      subtitle += "; no onset (f never established above f\u2080)";
    }
  }
  d.DrawText(font, subtitle, {width / 2, kPad + title_h + 1.5f},
             {.size = Fit(*font, subtitle, options.tick_pt, width - 6),
              .colour = kInk,
              .h_align = HAlign::kCenter,
              .v_align = VAlign::kTop});

  const char* plot_titles[3] = {
      "chaotic fraction f, 95 % Wilson band; f\u2080 dashed",
      "\u27e8MLE\u27e9 (t\u2080\u207b\u00b9), 95 % bootstrap interval; chaos threshold dotted",
      "Staude rotations: all \u25cf, stable \u25cb"};
  const char* y_labels[3] = {"f", "\u27e8\u03bb\u27e9", "count"};
  const TextStyle tick{.size = options.tick_pt, .colour = kInk};
  for (int p = 0; p < 3; ++p) {
    const Rect& plot = figure.plots[p];
    const auto plot_id = static_cast<ProfileFigure::Plot>(p);
    // Grid lines and the y ticks.
    for (std::size_t k = 0; k < y_axes[p].ticks.size(); ++k) {
      const float py = figure.DataToPoint(plot_id, x_axis.lo, y_axes[p].ticks[k]).y;
      d.StrokeLine({plot.x, py}, {plot.right(), py}, 0.4f, kGrid);
      d.StrokeLine({plot.x - kTick, py}, {plot.x, py}, kThin, kInk);
      TextStyle s = tick;
      s.h_align = HAlign::kRight;
      s.v_align = VAlign::kMiddle;
      d.DrawText(font, y_axes[p].labels[k], {plot.x - kTick - kGap, py}, s);
    }
    for (double t : x_axis.ticks) {
      const float px = figure.DataToPoint(plot_id, t, 0).x;
      d.StrokeLine({px, plot.bottom()}, {px, plot.bottom() + kTick}, kThin, kInk);
    }
    std::string label = y_labels[p];
    if (!y_axes[p].factor.empty()) label += " " + y_axes[p].factor;
    TextStyle vertical{.size = options.tick_pt,
                       .colour = kInk,
                       .h_align = HAlign::kCenter,
                       .v_align = VAlign::kTop,
                       .vertical = true};
    d.DrawText(font, label, {kPad, plot.y + plot.height / 2}, vertical);
    const std::string plot_title = plot_titles[p];
    d.DrawText(font, plot_title, {plot.x, plot.y - 1.5f},
               {.size = Fit(*font, plot_title, options.tick_pt, plot.width),
                .colour = kInk,
                .v_align = VAlign::kBottom});
  }

  const float radius = static_cast<float>(options.marker / 2);
  auto point = [&](ProfileFigure::Plot p, std::size_t k, ColumnId column) -> std::optional<Point> {
    const double v = value(column, k);
    if (!std::isfinite(v)) return std::nullopt;
    return figure.DataToPoint(p, profile.energy[k], v);
  };

  // f(h): the band segment by segment (each a trapezoid, so convex), the
  // threshold, the line and the markers; the onset.
  {
    const auto p = ProfileFigure::kFraction;
    for (std::size_t k = 0; k + 1 < n; ++k) {
      const auto a_lo = point(p, k, Col("chaotic_fraction_lower"));
      const auto a_hi = point(p, k, Col("chaotic_fraction_upper"));
      const auto b_lo = point(p, k + 1, Col("chaotic_fraction_lower"));
      const auto b_hi = point(p, k + 1, Col("chaotic_fraction_upper"));
      if (!a_lo || !a_hi || !b_lo || !b_hi) continue;
      const Point corners[4] = {*a_lo, *b_lo, *b_hi, *a_hi};
      d.FillConvexPolygon(corners, kBand);
      ++figure.intervals[p];
    }
    figure.threshold_y = figure.DataToPoint(p, x_axis.lo, config.onset_fraction).y;
    d.StrokeLine({figure.plots[p].x, figure.threshold_y},
                 {figure.plots[p].right(), figure.threshold_y}, 0.7f, kVermilion, kDash);
    std::vector<std::optional<Point>> line;
    for (std::size_t k = 0; k < n; ++k) line.push_back(point(p, k, Col("chaotic_fraction")));
    StrokeBrokenLine(d, line, 0.9f, kBlue);
    for (const std::optional<Point>& m : line) {
      if (!m) continue;
      d.FillCircle(*m, radius, kBlue);
      ++figure.markers[p];
    }
    if (profile.onset && std::isfinite(profile.onset->energy)) {
      const Rect& plot = figure.plots[p];
      const float x = figure.DataToPoint(p, profile.onset->energy, 0).x;
      figure.onset_x = x;
      d.StrokeLine({x, plot.y}, {x, plot.bottom()}, 0.8f, kVermilion);
      d.DrawSubscriptedText(font, "h_{c}", {x + 1.5f, plot.y + 3},
                            {.size = options.tick_pt, .colour = kVermilion});
    }
  }

  // ⟨MLE⟩(h): error bars with caps, the line, the markers, the threshold.
  {
    const auto p = ProfileFigure::kMle;
    const float ty = figure.DataToPoint(p, x_axis.lo, config.chaos_threshold).y;
    d.StrokeLine({figure.plots[p].x, ty}, {figure.plots[p].right(), ty}, 0.7f, kInk, kDot);
    std::vector<std::optional<Point>> line;
    for (std::size_t k = 0; k < n; ++k) {
      const auto lo = point(p, k, Col("mle_mean_lower"));
      const auto hi = point(p, k, Col("mle_mean_upper"));
      if (lo && hi) {
        d.StrokeLine(*lo, *hi, 0.6f, kBlue);
        d.StrokeLine({lo->x - radius, lo->y}, {lo->x + radius, lo->y}, 0.6f, kBlue);
        d.StrokeLine({hi->x - radius, hi->y}, {hi->x + radius, hi->y}, 0.6f, kBlue);
        ++figure.intervals[p];
      }
      line.push_back(point(p, k, Col("mle_mean")));
    }
    StrokeBrokenLine(d, line, 0.9f, kBlue);
    for (const std::optional<Point>& m : line) {
      if (!m) continue;
      d.FillCircle(*m, radius, kBlue);
      ++figure.markers[p];
    }
  }

  // The Staude counts: all as steps through filled markers, the stable ones open.
  {
    const auto p = ProfileFigure::kStaude;
    std::vector<Point> steps;
    for (std::size_t k = 0; k < n; ++k) {
      const auto m = point(p, k, Col("n_staude"));
      if (!m) {
        if (steps.size() > 1) d.StrokePolyline(steps, 0.8f, kInk);
        steps.clear();
        continue;
      }
      if (!steps.empty()) steps.push_back({m->x, steps.back().y});
      steps.push_back(*m);
    }
    if (steps.size() > 1) d.StrokePolyline(steps, 0.8f, kInk);
    for (std::size_t k = 0; k < n; ++k) {
      if (const auto m = point(p, k, Col("n_staude"))) {
        d.FillCircle(*m, radius, kInk);
        ++figure.markers[p];
      }
      if (const auto m = point(p, k, Col("n_staude_stable"))) {
        d.FillCircle(*m, radius + 0.3f, kWhite);
        d.StrokeCircle(*m, radius, 0.7f, kOrange);
        ++figure.markers[p];
      }
    }
  }

  // Frames, and the energy's tick labels and label under the last plot.
  for (const Rect& plot : figure.plots) d.StrokeRect(plot, kThin, kInk);
  const Rect& last = figure.plots[2];
  for (std::size_t k = 0; k < x_axis.ticks.size(); ++k) {
    const float px = figure.DataToPoint(ProfileFigure::kStaude, x_axis.ticks[k], 0).x;
    TextStyle s = tick;
    s.h_align = HAlign::kCenter;
    s.v_align = VAlign::kTop;
    d.DrawText(font, x_axis.labels[k], {px, last.bottom() + kTick + kGap}, s);
  }
  std::string x_label = "energy h (units of |\u03bc|)";
  if (!x_axis.factor.empty()) x_label += " " + x_axis.factor;
  d.DrawText(font, x_label, {last.x + last.width / 2, last.bottom() + kTick + kGap + tick_h + 1.5f},
             {.size = options.label_pt,
              .colour = kInk,
              .h_align = HAlign::kCenter,
              .v_align = VAlign::kTop});
  return figure;
}

}  // namespace atlas
