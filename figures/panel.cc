#include "figures/panel.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "draw/render_error.h"

namespace atlas {

ScalarField ScalarField::Filled(int nx, int ny, std::pair<double, double> x,
                                std::pair<double, double> y, double value) {
  ScalarField field;
  field.nx = nx;
  field.ny = ny;
  field.x_min = x.first;
  field.x_max = x.second;
  field.y_min = y.first;
  field.y_max = y.second;
  const std::size_t cells = static_cast<std::size_t>(std::max(nx, 0)) * std::max(ny, 0);
  field.values.assign(cells, value);
  field.failed.assign(cells, 0);
  return field;
}

int ScalarField::FailedCount() const {
  return static_cast<int>(std::count(failed.begin(), failed.end(), std::uint8_t{1}));
}

bool ScalarField::IsValid(std::string* error) const {
  if (nx < 1 || ny < 1) {
    *error = "field: needs at least one cell per axis, got " + std::to_string(nx) + "×" +
             std::to_string(ny);
    return false;
  }
  const std::size_t cells = static_cast<std::size_t>(nx) * ny;
  if (values.size() != cells || failed.size() != cells) {
    *error = "field: " + std::to_string(nx) + "×" + std::to_string(ny) + " cells but " +
             std::to_string(values.size()) + " values and " + std::to_string(failed.size()) +
             " failure flags";
    return false;
  }
  if (!std::isfinite(x_min) || !std::isfinite(x_max) || !std::isfinite(y_min) ||
      !std::isfinite(y_max) || (nx > 1 && !(x_max > x_min)) || (ny > 1 && !(y_max > y_min))) {
    *error = "field: cell centres must span finite, increasing ranges";
    return false;
  }
  return true;
}

bool PanelOptions::IsValid(std::string* error) const {
  if (width < 320 || height < 260) {
    *error = "panel: " + std::to_string(width) + "×" + std::to_string(height) +
             " is too small to hold axes, colour bar and legend (at least 320×260)";
    return false;
  }
  for (int size : {title_px, label_px, tick_px, annotation_px}) {
    if (size < 6 || size > 96) {
      *error = "panel: text sizes must lie in 6…96 pixels";
      return false;
    }
  }
  if (hatch_spacing_px < 0 || samples < 0) {
    *error = "panel: hatch spacing and samples must not be negative";
    return false;
  }
  return true;
}

PanelOptions PanelOptionsForSize(int width, int height) {
  PanelOptions options;
  const double scale = std::min(static_cast<double>(width) / options.width,
                                static_cast<double>(height) / options.height);
  for (int* size : {&options.title_px, &options.label_px, &options.tick_px, &options.annotation_px}) {
    *size = std::max(8, static_cast<int>(std::lround(*size * scale)));
  }
  options.hatch_spacing_px = std::max(5, static_cast<int>(std::lround(options.hatch_spacing_px * scale)));
  options.width = width;
  options.height = height;
  return options;
}

Point PanelLayout::DataToPixel(double x, double y) const {
  const double u = (x - axis_x_min) / (axis_x_max - axis_x_min);
  const double v = (y - axis_y_min) / (axis_y_max - axis_y_min);
  return {static_cast<float>(plot.x + u * plot.width),
          static_cast<float>(plot.bottom() - v * plot.height)};
}

double PanelLayout::Normalise(double value) const {
  if (!(value_max > value_min)) return 0.5;
  if (asinh_scale > 0) {
    const double lo = std::asinh(value_min / asinh_scale), hi = std::asinh(value_max / asinh_scale);
    return std::clamp((std::asinh(value / asinh_scale) - lo) / (hi - lo), 0.0, 1.0);
  }
  return std::clamp((value - value_min) / (value_max - value_min), 0.0, 1.0);
}

std::vector<double> NiceTicks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!(hi > lo) || target < 1) return ticks;
  const double raw = (hi - lo) / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (double factor : {1.0, 2.0, 5.0, 10.0}) {
    step = factor * magnitude;
    if (step >= raw) break;
  }
  const double tolerance = 1e-9 * step;
  for (double k = std::ceil((lo - tolerance) / step); k * step <= hi + tolerance; k += 1) {
    ticks.push_back(k * step == 0 ? 0.0 : k * step);
  }
  return ticks;
}

std::string FormatTick(double value, double step) {
  const int decimals = step > 0 ? std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9))) : 2;
  char text[64];
  std::snprintf(text, sizeof(text), "%.*f", decimals, std::abs(value));
  const bool negative = value < 0 && std::string(text).find_first_not_of("0.") != std::string::npos;
  return negative ? std::string("\u2212") + text : std::string(text);
}

namespace {

constexpr float kPad = 10;
constexpr float kTickLength = 5;
const Colour kInk{0.08f, 0.08f, 0.08f, 1};
const Colour kLabelBackground{1, 1, 1, 0.82f};
const Colour kHatch{0.2f, 0.2f, 0.2f, 0.55f};
const Colour kBoundary{0.2f, 0.2f, 0.2f, 0.9f};

// A half-plane a·x + b·y ≤ c.
struct HalfPlane {
  double a, b, c;
};

struct DataPoint {
  double x, y;
};

// Sutherland–Hodgman against one half-plane (convex in, convex out).
std::vector<DataPoint> ClipToHalfPlane(const std::vector<DataPoint>& polygon, const HalfPlane& h) {
  std::vector<DataPoint> out;
  auto side = [&](const DataPoint& p) { return h.a * p.x + h.b * p.y - h.c; };
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const DataPoint& p = polygon[k];
    const DataPoint& q = polygon[(k + 1) % polygon.size()];
    const double sp = side(p), sq = side(q);
    if (sp <= 0) out.push_back(p);
    if ((sp < 0 && sq > 0) || (sp > 0 && sq < 0)) {
      const double t = sp / (sp - sq);
      out.push_back({p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)});
    }
  }
  return out;
}

// The part of the line p0 + t·d inside a convex polygon (Cyrus–Beck), as
// parameters [t0, t1]; empty if it misses.
std::optional<std::pair<float, float>> ClipLineToConvex(Point p0, Point d,
                                                        const std::vector<Point>& polygon,
                                                        float t0, float t1) {
  Point centroid{0, 0};
  for (const Point& p : polygon) {
    centroid.x += p.x / polygon.size();
    centroid.y += p.y / polygon.size();
  }
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const Point& a = polygon[k];
    const Point& b = polygon[(k + 1) % polygon.size()];
    Point n{-(b.y - a.y), b.x - a.x};
    if (n.x * (centroid.x - a.x) + n.y * (centroid.y - a.y) < 0) n = {-n.x, -n.y};
    const float num = n.x * (p0.x - a.x) + n.y * (p0.y - a.y);  // ≥ 0 inside
    const float den = n.x * d.x + n.y * d.y;
    if (den == 0) {
      if (num < 0) return std::nullopt;
      continue;
    }
    const float t = -num / den;
    if (den > 0) {
      t0 = std::max(t0, t);
    } else {
      t1 = std::min(t1, t);
    }
    if (t0 >= t1) return std::nullopt;
  }
  return std::make_pair(t0, t1);
}

int TextHeight(const Font& font, int pixel_size) { return font.Rasterize("Ag", pixel_size).height; }

// Largest size ≤ `pixel_size` at which `text` fits in `width` pixels.
int FitSize(const Font& font, const std::string& text, int pixel_size, float width) {
  int size = pixel_size;
  while (size > 8 && font.MeasureWidth(text, size) > width) --size;
  return size;
}

class PanelPainter {
 public:
  PanelPainter(Canvas& canvas, const Font& font, const ScalarField& field, const PanelSpec& spec,
               const PanelOptions& options)
      : canvas_(canvas), font_(font), field_(field), spec_(spec), options_(options) {}

  PanelLayout Paint() {
    ComputeLayout();
    canvas_.Clear(kWhite);
    DrawCells();
    if (options_.shade_nonphysical) DrawNonPhysical();
    if (options_.paper_overlays) DrawOverlays();
    DrawAxes();
    if (has_values_) DrawColourbar();
    DrawLegend();
    DrawTitle();
    return layout_;
  }

 private:
  Rect Text(const std::string& text, Point anchor, const TextStyle& style, bool overlay = false) {
    const Rect box = canvas_.DrawText(font_, text, anchor, style);
    layout_.texts.push_back({text, box});
    if (overlay) layout_.overlay_labels.push_back({text, box});
    return box;
  }

  void ComputeLayout() {
    const double dx = field_.dx(), dy = field_.dy();
    layout_.axis_x_min = field_.x_min - dx / 2;
    layout_.axis_x_max = field_.x_max + dx / 2;
    layout_.axis_y_min = field_.y_min - dy / 2;
    layout_.axis_y_max = field_.y_max + dy / 2;

    // The colour scale from the finite values (or the spec's limits).
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (double v : field_.values) {
      if (std::isfinite(v)) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
    has_values_ = std::isfinite(lo);
    if (!has_values_) lo = hi = 0;
    if (spec_.scale == ColourScale::kDiverging) {
      const double limit = std::max(std::abs(lo), std::abs(hi));
      lo = -limit;
      hi = limit;
    }
    if (spec_.value_min) lo = *spec_.value_min;
    if (spec_.value_max) hi = *spec_.value_max;
    if (!(hi > lo)) {  // a constant field: centre it in a unit range
      const double centre = lo;
      lo = centre - 0.5;
      hi = centre + 0.5;
    }
    layout_.value_min = lo;
    layout_.value_max = hi;
    layout_.asinh_scale = spec_.asinh_scale;
    colourbar_ticks_ = spec_.asinh_scale > 0 ? AsinhTickCandidates(lo, hi) : NiceTicks(lo, hi, 6);
    if (spec_.integer_values) {
      std::erase_if(colourbar_ticks_, [](double t) { return t != std::round(t); });
    }

    const float width = static_cast<float>(options_.width);
    const float height = static_cast<float>(options_.height);
    title_px_ = FitSize(font_, spec_.title, options_.title_px, width - 2 * kPad);
    const float title_h = static_cast<float>(TextHeight(font_, title_px_));
    const float label_h = static_cast<float>(TextHeight(font_, options_.label_px));
    const float tick_h = static_cast<float>(TextHeight(font_, options_.tick_px));
    const float legend_h = static_cast<float>(TextHeight(font_, options_.annotation_px));

    x_ticks_ = NiceTicks(layout_.axis_x_min, layout_.axis_x_max, 6);
    y_ticks_ = NiceTicks(layout_.axis_y_min, layout_.axis_y_max, 5);
    float y_tick_w = 0;
    for (double t : y_ticks_) {
      y_tick_w = std::max(y_tick_w, static_cast<float>(font_.MeasureWidth(
                                        FormatTick(t, Step(y_ticks_)), options_.tick_px)));
    }
    float cb_tick_w = 0;
    if (has_values_) {
      for (double t : colourbar_ticks_) {
        cb_tick_w = std::max(cb_tick_w, static_cast<float>(font_.MeasureWidth(
                                            ColourbarTickLabel(t), options_.tick_px)));
      }
    }

    colourbar_width_ = static_cast<float>(std::max(12, options_.tick_px));
    const float left = kPad + label_h + 8 + y_tick_w + kTickLength + 4;
    const float right = has_values_
                            ? width - (kPad + label_h + 8 + cb_tick_w + kTickLength + 4 + colourbar_width_ + 18)
                            : width - kPad - 12;
    const float top = kPad + title_h + 12;
    const float bottom = height - (kPad + legend_h + 10 + label_h + 6 + tick_h + kTickLength + 4);
    layout_.plot = {std::round(left), std::round(top), std::round(right - left),
                    std::round(bottom - top)};
    if (has_values_) {
      layout_.colourbar = {layout_.plot.right() + 18, layout_.plot.y, colourbar_width_,
                           layout_.plot.height};
    }
    tick_h_ = tick_h;
    label_h_ = label_h;
  }

  static double Step(const std::vector<double>& ticks) {
    if (ticks.size() < 2) return 1.0;
    double step = std::numeric_limits<double>::infinity();
    for (std::size_t k = 1; k < ticks.size(); ++k) step = std::min(step, ticks[k] - ticks[k - 1]);
    return step;
  }

  // Linear ticks share one step's decimals; asinh ticks each show their own.
  std::string ColourbarTickLabel(double t) const {
    if (spec_.asinh_scale > 0) return FormatTick(t, t == 0 ? 1.0 : std::abs(t));
    return FormatTick(t, Step(colourbar_ticks_));
  }

  // 0 and ±{1, 2, 5}·10^k within [lo, hi]: the candidates of an asinh scale.
  static std::vector<double> AsinhTickCandidates(double lo, double hi) {
    std::vector<double> ticks;
    if (lo <= 0 && hi >= 0) ticks.push_back(0);
    const double top = std::max(std::abs(lo), std::abs(hi));
    for (double decade = 1e-3; decade <= top; decade *= 10) {
      for (double m : {1.0, 2.0, 5.0}) {
        for (double v : {m * decade, -m * decade}) {
          if (v >= lo && v <= hi) ticks.push_back(v);
        }
      }
    }
    std::sort(ticks.begin(), ticks.end());
    return ticks;
  }

  // Keeps the ticks nearest zero first, dropping any closer than a label's
  // height plus 4 px to one already kept, so that no two labels touch.
  void ThinAsinhTicks(const Rect& bar) {
    std::vector<double> by_size = colourbar_ticks_;
    std::stable_sort(by_size.begin(), by_size.end(),
                     [](double a, double b) { return std::abs(a) < std::abs(b); });
    std::vector<double> kept;
    for (double t : by_size) {
      const double py = layout_.Normalise(t) * bar.height;
      bool clear = true;
      for (double k : kept) clear = clear && std::abs(layout_.Normalise(k) * bar.height - py) >= tick_h_ + 4;
      if (clear) kept.push_back(t);
    }
    std::sort(kept.begin(), kept.end());
    colourbar_ticks_ = kept;
  }

  Colour CellColour(int i, int j) const {
    const Colormap& map = spec_.scale == ColourScale::kDiverging ? CoolWarm() : Viridis();
    if (field_.is_failed(i, j)) return Colour(map.failed_colour());
    return Colour(map.Map(layout_.Normalise(field_.value(i, j))));
  }

  void DrawCells() {
    // Shared edges, computed once, so that neighbouring cells meet exactly.
    std::vector<float> xs(field_.nx + 1), ys(field_.ny + 1);
    for (int i = 0; i <= field_.nx; ++i) {
      xs[i] = layout_.DataToPixel(layout_.axis_x_min + i * field_.dx(), 0).x;
    }
    for (int j = 0; j <= field_.ny; ++j) {
      ys[j] = layout_.DataToPixel(0, layout_.axis_y_min + j * field_.dy()).y;
    }
    std::vector<Point> vertices;
    std::vector<Colour> colours;
    for (int j = 0; j < field_.ny; ++j) {
      for (int i = 0; i < field_.nx; ++i) {
        if (!field_.is_failed(i, j) && !std::isfinite(field_.value(i, j))) continue;
        const Colour c = CellColour(i, j);
        const Point a{xs[i], ys[j + 1]}, b{xs[i + 1], ys[j + 1]}, d{xs[i + 1], ys[j]}, e{xs[i], ys[j]};
        vertices.insert(vertices.end(), {a, b, d, a, d, e});
        colours.insert(colours.end(), 6, c);
      }
    }
    canvas_.FillTriangles(vertices, colours);
  }

  // The three half-planes where a triangle inequality fails, clipped to the
  // plot: x + y < 1 (I1 > I2 + I3), y − x > 1 (I3 > I1 + I2), x − y > 1
  // (I2 > I1 + I3).
  std::vector<std::vector<Point>> NonPhysicalPolygons() const {
    const std::vector<DataPoint> plot = {{layout_.axis_x_min, layout_.axis_y_min},
                                         {layout_.axis_x_max, layout_.axis_y_min},
                                         {layout_.axis_x_max, layout_.axis_y_max},
                                         {layout_.axis_x_min, layout_.axis_y_max}};
    const HalfPlane regions[] = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}};
    std::vector<std::vector<Point>> polygons;
    for (const HalfPlane& h : regions) {
      const std::vector<DataPoint> clipped = ClipToHalfPlane(plot, h);
      if (clipped.size() < 3) continue;
      std::vector<Point> pixels;
      for (const DataPoint& p : clipped) pixels.push_back(layout_.DataToPixel(p.x, p.y));
      polygons.push_back(std::move(pixels));
    }
    return polygons;
  }

  void Hatch(const std::vector<Point>& polygon, float spacing) {
    // Lines x + y = c ("/" on screen), every `spacing` pixels of c.
    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
    for (const Point& p : polygon) {
      lo = std::min(lo, p.x + p.y);
      hi = std::max(hi, p.x + p.y);
    }
    for (float c = std::ceil(lo / spacing) * spacing; c <= hi; c += spacing) {
      const Point p0{c, 0}, d{1, -1};
      const auto span = ClipLineToConvex(p0, d, polygon, -1e6f, 1e6f);
      if (!span) continue;
      canvas_.StrokeLine({p0.x + span->first * d.x, p0.y + span->first * d.y},
                         {p0.x + span->second * d.x, p0.y + span->second * d.y}, 1.0f, kHatch);
    }
  }

  void DrawNonPhysical() {
    for (const std::vector<Point>& polygon : NonPhysicalPolygons()) {
      canvas_.FillConvexPolygon(polygon, {1, 1, 1, kNonPhysicalWashAlpha});
      if (options_.hatch_spacing_px > 0) Hatch(polygon, static_cast<float>(options_.hatch_spacing_px));
    }
    // The boundary lines themselves: x + y = 1 and |x − y| = 1.
    const double x0 = layout_.axis_x_min, x1 = layout_.axis_x_max;
    const struct {
      double slope, intercept;
    } boundaries[] = {{-1, 1}, {1, 1}, {1, -1}};
    for (const auto& line : boundaries) {
      const Point a = layout_.DataToPixel(x0, line.slope * x0 + line.intercept);
      const Point b = layout_.DataToPixel(x1, line.slope * x1 + line.intercept);
      const std::vector<Point> plot = {{layout_.plot.x, layout_.plot.y},
                                       {layout_.plot.right(), layout_.plot.y},
                                       {layout_.plot.right(), layout_.plot.bottom()},
                                       {layout_.plot.x, layout_.plot.bottom()}};
      const Point d{b.x - a.x, b.y - a.y};
      const auto span = ClipLineToConvex(a, d, plot, 0, 1);
      if (!span) continue;
      canvas_.StrokeLine({a.x + span->first * d.x, a.y + span->first * d.y},
                         {a.x + span->second * d.x, a.y + span->second * d.y}, 1.3f, kBoundary);
    }
  }

  bool InPlot(double x, double y) const {
    return x >= layout_.axis_x_min && x <= layout_.axis_x_max && y >= layout_.axis_y_min &&
           y <= layout_.axis_y_max;
  }

  // A line drawn twice: a light halo for dark backgrounds, then the ink.
  void OverlayLine(Point a, Point b, std::span<const float> dash) {
    canvas_.StrokeLine(a, b, 3.6f, {1, 1, 1, 0.75f}, dash);
    canvas_.StrokeLine(a, b, 1.6f, kInk, dash);
  }

  // Places `text` at the first candidate anchor whose box stays inside the
  // plot and clear of every label and marker placed so far.
  // If none fits at the annotation size, smaller sizes are tried down to 60 %
  // of it (and 8 px) before giving up.
  void PlaceLabel(const std::string& text, const std::vector<std::pair<Point, TextStyle>>& candidates) {
    const int smallest = std::max(8, static_cast<int>(0.6 * options_.annotation_px));
    for (int size = options_.annotation_px; size >= smallest; --size) {
      for (auto [anchor, style] : candidates) {
        style.pixel_size = size;
        const Rect box = canvas_.TextBox(font_, text, anchor, style).Inflated(2);
        if (!layout_.plot.Inflated(-1).Encloses(box)) continue;
        bool clear = true;
        for (const Rect& taken : taken_) clear = clear && !taken.Intersects(box);
        if (!clear) continue;
        canvas_.FillRect(box, kLabelBackground);
        Text(text, anchor, style, /*overlay=*/true);
        taken_.push_back(box);
        return;
      }
    }
    throw RenderError("panel: no room for the label '" + text + "'; enlarge the panel");
  }

  void DrawOverlays() {
    const float dotted[] = {1.6f, 3.2f};
    const float dashed[] = {8.0f, 4.0f};
    const Rect& plot = layout_.plot;
    const int size = options_.annotation_px;
    // The paper's dotted lines (Figure 1) where only x = 1 is integrable.
    struct Ratio {
      double y;
      const char* label;
    };
    const Ratio ratios[] = {{0.5, "I\u2083 = I\u2081/2"}, {0.25, "I\u2083 = I\u2081/4"}};
    for (const Ratio& r : ratios) {
      if (!InPlot(layout_.axis_x_min, r.y)) continue;
      const float py = layout_.DataToPixel(0, r.y).y;
      OverlayLine({plot.x, py}, {plot.right(), py}, dotted);
    }
    const bool lagrange = InPlot(1.0, layout_.axis_y_min);
    const float px1 = layout_.DataToPixel(1.0, 0).x;
    if (lagrange) OverlayLine({px1, plot.y}, {px1, plot.bottom()}, dashed);

    struct Marker {
      double x, y;
      const char* label;
    };
    const Marker markers[] = {{1.0, 1.0, "spherical (1,1,1)"},
                              {1.0, 0.5, "Kovalevskaya (2,2,1)"},
                              {1.0, 0.25, "Goryachev\u2013Chaplygin (4,4,1)"}};
    std::vector<const Marker*> shown;
    for (const Marker& m : markers) {
      if (!InPlot(m.x, m.y)) continue;
      const Point p = layout_.DataToPixel(m.x, m.y);
      // Marker radii follow the annotation size: 6 and 4.2 px at 15 px.
      const float outer = 0.4f * size, inner = 0.28f * size;
      canvas_.FillCircle(p, outer, kWhite);
      canvas_.FillCircle(p, inner, kInk);
      taken_.push_back({p.x - outer, p.y - outer, 2 * outer, 2 * outer});
      shown.push_back(&m);
    }
    auto style = [size](HAlign h, VAlign v) {
      return TextStyle{.pixel_size = size, .colour = kInk, .h_align = h, .v_align = v};
    };
    for (const Marker* m : shown) {
      const Point p = layout_.DataToPixel(m->x, m->y);
      const float d = 0.4f * size + 4;  // clear of the marker and its backing
      PlaceLabel(m->label, {{{p.x + d, p.y - 4}, style(HAlign::kLeft, VAlign::kBottom)},
                            {{p.x + d, p.y + 4}, style(HAlign::kLeft, VAlign::kTop)},
                            {{p.x - d, p.y - 4}, style(HAlign::kRight, VAlign::kBottom)},
                            {{p.x - d, p.y + 4}, style(HAlign::kRight, VAlign::kTop)}});
    }
    for (const Ratio& r : ratios) {
      if (!InPlot(layout_.axis_x_min, r.y)) continue;
      const float py = layout_.DataToPixel(0, r.y).y;
      PlaceLabel(r.label, {{{plot.right() - 6, py - 4}, style(HAlign::kRight, VAlign::kBottom)},
                           {{plot.right() - 6, py + 4}, style(HAlign::kRight, VAlign::kTop)},
                           {{plot.x + 6, py - 4}, style(HAlign::kLeft, VAlign::kBottom)},
                           {{plot.x + 6, py + 4}, style(HAlign::kLeft, VAlign::kTop)}});
    }
    if (lagrange) {
      const std::string label = "Lagrange (I\u2082 = I\u2081)";
      PlaceLabel(label, {{{px1 + 6, plot.y + 6}, style(HAlign::kLeft, VAlign::kTop)},
                         {{px1 - 6, plot.y + 6}, style(HAlign::kRight, VAlign::kTop)},
                         {{px1 + 6, plot.bottom() - 6}, style(HAlign::kLeft, VAlign::kBottom)}});
    }
    if (options_.region_label && InPlot(2.0, 1.6)) {
      const Point p = layout_.DataToPixel(2.0, 1.6);
      PlaceLabel("generic anisotropic", {{p, style(HAlign::kCenter, VAlign::kMiddle)}});
    }
  }

  void DrawAxes() {
    const Rect& plot = layout_.plot;
    canvas_.StrokeRect(plot, 1.2f, kInk);
    const TextStyle tick_style{.pixel_size = options_.tick_px, .colour = kInk};
    for (double t : x_ticks_) {
      const float px = layout_.DataToPixel(t, 0).x;
      canvas_.StrokeLine({px, plot.bottom()}, {px, plot.bottom() + kTickLength}, 1.2f, kInk);
      TextStyle s = tick_style;
      s.h_align = HAlign::kCenter;
      s.v_align = VAlign::kTop;
      Text(FormatTick(t, Step(x_ticks_)), {px, plot.bottom() + kTickLength + 3}, s);
    }
    for (double t : y_ticks_) {
      const float py = layout_.DataToPixel(0, t).y;
      canvas_.StrokeLine({plot.x - kTickLength, py}, {plot.x, py}, 1.2f, kInk);
      TextStyle s = tick_style;
      s.h_align = HAlign::kRight;
      s.v_align = VAlign::kMiddle;
      Text(FormatTick(t, Step(y_ticks_)), {plot.x - kTickLength - 4, py}, s);
    }
    const TextStyle label{.pixel_size = options_.label_px, .colour = kInk,
                          .h_align = HAlign::kCenter, .v_align = VAlign::kTop};
    Text("I\u2082/I\u2081", {plot.x + plot.width / 2, plot.bottom() + kTickLength + 4 + tick_h_ + 5},
         label);
    TextStyle y_label = label;
    y_label.vertical = true;
    Text("I\u2083/I\u2081", {kPad, plot.y + plot.height / 2}, y_label);
  }

  void DrawColourbar() {
    const Rect& bar = layout_.colourbar;
    const Colormap& map = spec_.scale == ColourScale::kDiverging ? CoolWarm() : Viridis();
    std::vector<Point> vertices;
    std::vector<Colour> colours;
    const int rows = static_cast<int>(bar.height);
    for (int k = 0; k < rows; ++k) {
      // Row k from the bottom shows the colour of its centre's value.
      const double t = (k + 0.5) / rows;
      const Colour c(map.Map(t));
      const float y1 = bar.bottom() - k, y0 = y1 - 1;
      const Point a{bar.x, y1}, b{bar.right(), y1}, d{bar.right(), y0}, e{bar.x, y0};
      vertices.insert(vertices.end(), {a, b, d, a, d, e});
      colours.insert(colours.end(), 6, c);
    }
    canvas_.FillTriangles(vertices, colours);
    canvas_.StrokeRect(bar, 1.0f, kInk);
    float label_x = bar.right() + kTickLength + 4;
    const TextStyle tick{.pixel_size = options_.tick_px, .colour = kInk,
                         .h_align = HAlign::kLeft, .v_align = VAlign::kMiddle};
    if (spec_.asinh_scale > 0) ThinAsinhTicks(bar);
    for (double t : colourbar_ticks_) {
      const float py = static_cast<float>(bar.bottom() - layout_.Normalise(t) * bar.height);
      canvas_.StrokeLine({bar.right(), py}, {bar.right() + kTickLength, py}, 1.0f, kInk);
      const Rect box = Text(ColourbarTickLabel(t), {bar.right() + kTickLength + 3, py}, tick);
      label_x = std::max(label_x, box.right());
    }
    const int size = FitSize(font_, spec_.colourbar_label, options_.label_px, bar.height);
    const TextStyle label{.pixel_size = size, .colour = kInk, .h_align = HAlign::kCenter,
                          .v_align = VAlign::kTop, .vertical = true};
    Text(spec_.colourbar_label, {label_x + 7, bar.y + bar.height / 2}, label);
  }

  void DrawLegend() {
    const Colormap& map = spec_.scale == ColourScale::kDiverging ? CoolWarm() : Viridis();
    const int size = options_.annotation_px;
    const float swatch = static_cast<float>(std::round(size * 0.95));
    const std::string failed = "failed cell (" + std::to_string(field_.FailedCount()) + ")";
    const std::string& nonphysical = spec_.nonphysical_legend;
    const float gap = 8, between = 26;
    float total = swatch + gap + font_.MeasureWidth(failed, size);
    if (options_.shade_nonphysical) total += between + swatch + gap + font_.MeasureWidth(nonphysical, size);
    const float y = static_cast<float>(options_.height) - kPad - TextHeight(font_, size);
    float x = std::round(static_cast<float>(options_.width) / 2 - total / 2);
    const float swatch_y = y + std::round((TextHeight(font_, size) - swatch) / 2);
    const TextStyle style{.pixel_size = size, .colour = kInk, .h_align = HAlign::kLeft,
                          .v_align = VAlign::kTop};
    canvas_.FillRect({x, swatch_y, swatch, swatch}, Colour(map.failed_colour()));
    canvas_.StrokeRect({x, swatch_y, swatch, swatch}, 1.0f, kInk);
    x += swatch + gap;
    x = Text(failed, {x, y}, style).right() + between;
    if (options_.shade_nonphysical) {
      const Rect s{x, swatch_y, swatch, swatch};
      canvas_.FillRect(s, Colour(map.Map(0.5)));
      canvas_.FillRect(s, {1, 1, 1, kNonPhysicalWashAlpha});
      if (options_.hatch_spacing_px > 0) {
        Hatch({{s.x, s.y}, {s.right(), s.y}, {s.right(), s.bottom()}, {s.x, s.bottom()}},
              std::max(4.0f, static_cast<float>(options_.hatch_spacing_px) * 0.6f));
      }
      canvas_.StrokeRect(s, 1.0f, kInk);
      Text(nonphysical, {x + swatch + gap, y}, style);
    }
  }

  void DrawTitle() {
    const TextStyle style{.pixel_size = title_px_, .colour = kInk, .h_align = HAlign::kCenter,
                          .v_align = VAlign::kTop};
    Text(spec_.title, {static_cast<float>(options_.width) / 2, kPad}, style);
  }

  Canvas& canvas_;
  const Font& font_;
  const ScalarField& field_;
  const PanelSpec& spec_;
  const PanelOptions& options_;
  PanelLayout layout_;
  bool has_values_ = false;
  int title_px_ = 0;
  float tick_h_ = 0, label_h_ = 0, colourbar_width_ = 16;
  std::vector<double> x_ticks_, y_ticks_, colourbar_ticks_;
  std::vector<Rect> taken_;  // overlay labels and markers placed so far
};

}  // namespace

PanelLayout DrawPanel(Canvas& canvas, const Font& font, const ScalarField& field,
                      const PanelSpec& spec, const PanelOptions& options) {
  std::string error;
  if (!field.IsValid(&error) || !options.IsValid(&error)) throw RenderError(error);
  if (canvas.width() != options.width || canvas.height() != options.height) {
    throw RenderError("panel: the canvas is not options.width × options.height");
  }
  return PanelPainter(canvas, font, field, spec, options).Paint();
}

RenderedPanel RenderPanel(OffscreenContext& context, const Font& font, const ScalarField& field,
                          const PanelSpec& spec, const PanelOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw RenderError(error);
  Canvas canvas(context, options.width, options.height, options.samples);
  RenderedPanel panel;
  panel.layout = DrawPanel(canvas, font, field, spec, options);
  panel.image = canvas.ReadImage();
  return panel;
}

Image ComposeGrid(OffscreenContext& context, const Font& font, const std::vector<Image>& panels,
                  int columns, const std::string& title) {
  if (panels.empty() || columns < 1) throw RenderError("grid: no panels to compose");
  const int w = panels[0].width(), h = panels[0].height();
  for (const Image& p : panels) {
    if (p.width() != w || p.height() != h) throw RenderError("grid: panels differ in size");
  }
  columns = std::min<int>(columns, static_cast<int>(panels.size()));
  const int rows = (static_cast<int>(panels.size()) + columns - 1) / columns;
  const int title_px = 24;
  const int strip = TextHeight(font, title_px) + 20;
  Image grid(columns * w, strip + rows * h);
  {
    Canvas canvas(context, grid.width(), strip);
    canvas.Clear(kWhite);
    const int size = FitSize(font, title, title_px, grid.width() - 2 * kPad);
    canvas.DrawText(font, title, {grid.width() / 2.0f, 10},
                    {.pixel_size = size, .colour = kInk, .h_align = HAlign::kCenter,
                     .v_align = VAlign::kTop});
    grid.Blit(canvas.ReadImage(), 0, 0);
  }
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const int row = static_cast<int>(k) / columns, column = static_cast<int>(k) % columns;
    grid.Blit(panels[k], column * w, strip + row * h);
  }
  return grid;
}

}  // namespace atlas
