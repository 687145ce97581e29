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

bool ScalarField::is_physical(int i, int j) const {
  // The triangle inequality with the cell-centre rounding forgiven: the
  // boundary cells x + y = 1 belong to the physical region.
  const double cx = x(i), cy = y(j), slack = 1e-9;
  return cx + cy >= 1 - slack && std::abs(cx - cy) <= 1 + slack;
}

bool ScalarField::IsHatched(int i, int j) const {
  return straddles_threshold(i, j) && is_physical(i, j) && std::isfinite(value(i, j)) &&
         !is_failed(i, j);
}

int ScalarField::StraddlingCount() const {
  int count = 0;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) count += IsHatched(i, j);
  }
  return count;
}

bool ScalarField::IsBlowupHatched(int i, int j) const {
  return !blowups.empty() && blowups[static_cast<std::size_t>(j) * nx + i] != 0 &&
         is_physical(i, j);
}

int ScalarField::BlowupCount() const {
  int count = 0;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) count += IsBlowupHatched(i, j);
  }
  return count;
}

std::vector<double> ScalarField::PhysicalValues() const {
  std::vector<double> out;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      if (is_physical(i, j) && std::isfinite(value(i, j)) && !is_failed(i, j)) {
        out.push_back(value(i, j));
      }
    }
  }
  return out;
}

bool ScalarField::IsValid(std::string* error) const {
  if (nx < 1 || ny < 1) {
    *error = "field: needs at least one cell per axis, got " + std::to_string(nx) + "×" +
             std::to_string(ny);
    return false;
  }
  const std::size_t cells = static_cast<std::size_t>(nx) * ny;
  if (!straddles.empty() && (straddles.size() != cells || !threshold)) {
    *error = "field: " + std::to_string(straddles.size()) + " interval flags for " +
             std::to_string(cells) + " cells" + (threshold ? "" : " and no threshold");
    return false;
  }
  if (!blowups.empty() && blowups.size() != cells) {
    *error = "field: " + std::to_string(blowups.size()) + " blow-up flags for " +
             std::to_string(cells) + " cells";
    return false;
  }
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

namespace {

// `value` with at most two decimals and no trailing zeros: 118.4, 3.3, 4.
std::string TwoDecimals(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", value);
  std::string s = text;
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s;
}

}  // namespace

std::string FormatPoints(double pt) { return TwoDecimals(pt) + " pt"; }
std::string FormatInches(double pt) { return TwoDecimals(pt / 72) + " in"; }

bool PanelOptions::IsValid(std::string* error) const {
  // Narrower panels are refused by their text (PanelTooNarrow), not here.
  if (!(width > 0 && width <= 2000)) {
    *error = "panel: " + FormatPoints(width) +
             " is not a usable width (up to 2000 pt; 168 pt is a third of 7 in)";
    return false;
  }
  if (title_lines < 1 || title_lines > 2) {
    *error = "panel: a title takes 1 or 2 lines";
    return false;
  }
  for (double size : {title_pt, label_pt, tick_pt, annotation_pt}) {
    if (!(size >= 5 && size <= 48)) {
      *error = "panel: text sizes must lie in 5…48 pt";
      return false;
    }
  }
  if (!(hatch_spacing >= 0)) {
    *error = "panel: the hatch spacing must not be negative";
    return false;
  }
  return true;
}

Point PanelLayout::DataToPoint(double x, double y) const {
  const double u = (x - axis_x_min) / (axis_x_max - axis_x_min);
  const double v = (y - axis_y_min) / (axis_y_max - axis_y_min);
  return {static_cast<float>(plot.x + u * plot.width),
          static_cast<float>(plot.bottom() - v * plot.height)};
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

std::string WithTrueMinus(std::string number) {
  if (!number.empty() && number[0] == '-') number.replace(0, 1, "\u2212");
  return number;
}

std::string FormatTick(double value, double step) {
  const int decimals =
      step > 0 ? std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9))) : 2;
  char text[64];
  std::snprintf(text, sizeof(text), "%.*f", decimals, std::abs(value));
  const bool negative = value < 0 && std::string(text).find_first_not_of("0.") != std::string::npos;
  return negative ? std::string("\u2212") + text : std::string(text);
}

AxisTicks MakeAxisTicks(double lo, double hi, int target) {
  AxisTicks ticks;
  ticks.values = NiceTicks(lo, hi, target);
  double largest = 0;
  for (double v : ticks.values) largest = std::max(largest, std::abs(v));
  const int exponent = largest > 0 ? static_cast<int>(std::floor(std::log10(largest))) : 0;
  const bool scaled = largest > 0 && (exponent < -3 || exponent >= 4);
  const double unit = scaled ? std::pow(10.0, exponent) : 1.0;
  const double step = ticks.values.size() > 1 ? (ticks.values[1] - ticks.values[0]) / unit : 1;
  for (double v : ticks.values) ticks.labels.push_back(FormatTick(v / unit, step));
  if (scaled) {
    const char* digits[] = {"\u2070", "\u00b9", "\u00b2", "\u00b3", "\u2074",
                            "\u2075", "\u2076", "\u2077", "\u2078", "\u2079"};
    std::string power;
    for (char c : std::to_string(std::abs(exponent))) power += digits[c - '0'];
    ticks.factor = "\u00d710" + std::string(exponent < 0 ? "\u207b" : "") + power;
  }
  return ticks;
}

namespace {

const Colour kInk{0.08f, 0.08f, 0.08f, 1};
const Colour kLabelBackground{1, 1, 1, 0.85f};
const Colour kHatch{0.25f, 0.25f, 0.25f, 0.6f};
const Colour kBoundary{0.2f, 0.2f, 0.2f, 0.9f};
// The non-physical region: no data, this opaque neutral grey under the hatch.
const Rgb kNonPhysicalFill{0.9f, 0.9f, 0.9f};
constexpr float kTick = 2.5f;  // tick length, pt
constexpr float kThin = 0.5f;  // frame and tick width, pt
constexpr float kGap = 2.0f;   // between a tick and its label, pt

double Step(const std::vector<double>& ticks) { return ticks.size() > 1 ? ticks[1] - ticks[0] : 1; }

// The ticks of a continuous colour bar `width` points long; values below
// 10⁻³ or from 10⁴ up are labelled over 10ⁿ, and the bar's label says so.
AxisTicks ColourBarTicks(const ColourScale& scale, float width) {
  return MakeAxisTicks(scale.lo, scale.hi, std::max(2, static_cast<int>(width / 22)));
}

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

// The part of the line a·x + b·y = c inside [x0, x1] × [y0, y1], if any.
std::optional<std::pair<DataPoint, DataPoint>> ClipLineToBox(double a, double b, double c,
                                                             double x0, double x1, double y0,
                                                             double y1) {
  // A point on the line and its direction (−b, a); Liang–Barsky in t.
  const double norm2 = a * a + b * b;
  if (!(norm2 > 0)) return std::nullopt;
  const DataPoint p{a * c / norm2, b * c / norm2};
  const double dx = -b, dy = a;
  double t0 = -std::numeric_limits<double>::infinity(), t1 = -t0;
  auto clip = [&](double d, double lo, double hi, double start) {
    if (d == 0) return start >= lo && start <= hi;
    double ta = (lo - start) / d, tb = (hi - start) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    return t0 <= t1;
  };
  if (!clip(dx, x0, x1, p.x) || !clip(dy, y0, y1, p.y) || !(t1 > t0)) return std::nullopt;
  return std::make_pair(DataPoint{p.x + t0 * dx, p.y + t0 * dy},
                        DataPoint{p.x + t1 * dx, p.y + t1 * dy});
}

// The part of the line p0 + t·d inside a convex polygon (Cyrus–Beck), as
// parameters [t0, t1]; empty if it misses.
std::optional<std::pair<float, float>> ClipLineToConvex(Point p0, Point d,
                                                        const std::vector<Point>& polygon, float t0,
                                                        float t1) {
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

// Hatch lines x + y = c ("/" on the page) through a convex polygon, or with
// `backslash` x − y = c (a backslash on the page); c a multiple of `spacing`, so that the
// hatches of neighbouring polygons join.
void Hatch(Drawing& drawing, const std::vector<Point>& polygon, float spacing, float width,
           const Colour& colour = kHatch, bool backslash = false) {
  const float sign = backslash ? -1.0f : 1.0f;
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  for (const Point& p : polygon) {
    lo = std::min(lo, p.x + sign * p.y);
    hi = std::max(hi, p.x + sign * p.y);
  }
  for (float c = std::ceil(lo / spacing) * spacing; c <= hi; c += spacing) {
    const Point p0{c, 0}, d{1, -sign};
    const auto span = ClipLineToConvex(p0, d, polygon, -1e6f, 1e6f);
    if (!span) continue;
    drawing.StrokeLine({p0.x + span->first * d.x, p0.y + span->first * d.y},
                       {p0.x + span->second * d.x, p0.y + span->second * d.y}, width, colour);
  }
}

// The hatch of cells whose interval spans the threshold: backslash lines, dark
// on a light halo, so that they read on both ends of a colour map.
constexpr float kIntervalHatchSpacing = 2.2f;  // pt
void IntervalHatch(Drawing& drawing, const std::vector<Point>& polygon) {
  Hatch(drawing, polygon, kIntervalHatchSpacing, 0.9f, {1, 1, 1, 0.6f}, /*backslash=*/true);
  Hatch(drawing, polygon, kIntervalHatchSpacing, 0.4f, kInk, /*backslash=*/true);
}

// The hatch of cells resting on a slice where a sample blew up: red slash
// lines on a light halo, across the interval hatch's backslashes and unlike
// the non-physical region's grey ones.
const Colour kBlowupInk{0.80f, 0.10f, 0.10f, 1};
void BlowupHatch(Drawing& drawing, const std::vector<Point>& polygon) {
  Hatch(drawing, polygon, kIntervalHatchSpacing, 1.1f, {1, 1, 1, 0.7f});
  Hatch(drawing, polygon, kIntervalHatchSpacing, 0.5f, kBlowupInk);
}

void HatchedSwatch(Drawing& drawing, const Rect& s) {
  drawing.FillRect(s, kNonPhysicalFill);
  Hatch(drawing, {{s.x, s.y}, {s.right(), s.y}, {s.right(), s.bottom()}, {s.x, s.bottom()}},
        std::max(1.6f, s.width / 3), 0.35f);
}

const float kDash[] = {3.0f, 1.6f};

// An overlay line: one stroke of alternating light and dark dashes (a solid
// white line with `dash` in ink over it, the same width), so that it reads
// as one line on both ends of a colour map and has no casing beside it.
constexpr float kOverlayLineWidth = 1.1f;
const Colour kOverlayLight{1, 1, 1, 0.9f};
void OverlayLine(Drawing& drawing, Point a, Point b, std::span<const float> dash) {
  drawing.StrokeLine(a, b, kOverlayLineWidth, kOverlayLight);
  drawing.StrokeLine(a, b, kOverlayLineWidth, kInk, dash);
}

// A marker's outline and its white rim (the outline grown about its
// centroid); a circle for "spherical".
struct MarkerShape {
  bool circle = false;
  float r = 0, rim = 0;
  std::vector<Point> shape, grown;
};

MarkerShape ShapeOfMarker(const std::string& name, Point at, float size) {
  MarkerShape m;
  m.r = size / 2;
  m.rim = 0.6f;
  const float r = m.r;
  if (name == "spherical") {
    m.circle = true;
    return m;
  }
  if (name == "kovalevskaya") {
    const float d = r * 1.25f;  // a diamond looks smaller than a square of its width
    m.shape = {{at.x, at.y - d}, {at.x + d, at.y}, {at.x, at.y + d}, {at.x - d, at.y}};
  } else if (name == "goryachev_chaplygin") {
    const float s = r * 0.9f;
    m.shape = {
        {at.x - s, at.y - s}, {at.x + s, at.y - s}, {at.x + s, at.y + s}, {at.x - s, at.y + s}};
  } else {
    const float s = r * 1.15f;
    m.shape = {{at.x, at.y - s}, {at.x + s, at.y + 0.8f * s}, {at.x - s, at.y + 0.8f * s}};
  }
  Point centroid{0, 0};
  for (const Point& p : m.shape) {
    centroid.x += p.x / m.shape.size();
    centroid.y += p.y / m.shape.size();
  }
  for (const Point& p : m.shape) {
    const float dx = p.x - centroid.x, dy = p.y - centroid.y, l = std::hypot(dx, dy);
    const float k = l > 0 ? (l + 1.6f * m.rim) / l : 1;
    m.grown.push_back({centroid.x + k * dx, centroid.y + k * dy});
  }
  return m;
}

}  // namespace

void DrawMarker(Drawing& drawing, const std::string& name, Point at, float size) {
  const MarkerShape m = ShapeOfMarker(name, at, size);
  if (m.circle) {
    drawing.FillCircle(at, m.r + m.rim, kWhite);
    drawing.FillCircle(at, m.r, kInk);
    drawing.FillCircle(at, m.r * 0.45f, kWhite);
    return;
  }
  drawing.FillConvexPolygon(m.grown, kWhite);
  drawing.FillConvexPolygon(m.shape, kInk);
}

Rect MarkerBox(const std::string& name, Point at, float size) {
  const MarkerShape m = ShapeOfMarker(name, at, size);
  if (m.circle) {
    const float r = m.r + m.rim;
    return {at.x - r, at.y - r, 2 * r, 2 * r};
  }
  float x0 = m.grown.front().x, x1 = x0, y0 = m.grown.front().y, y1 = y0;
  for (const Point& p : m.grown) {
    x0 = std::min(x0, p.x);
    x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y);
    y1 = std::max(y1, p.y);
  }
  return {x0, y0, x1 - x0, y1 - y0};
}

namespace {

constexpr float kSwatch = 6.0f;     // legend symbol box, pt
constexpr float kSymbolGap = 2.5f;  // symbol to its text
constexpr float kEntryGap = 7.0f;   // between entries

float SymbolWidth(const LegendEntry& e) {
  return e.kind == LegendEntry::Kind::kLine ? 2.2f * kSwatch : kSwatch;
}

// An entry as laid out in a legend `width` wide: its label in one line, or
// in as many as it needs where it is too long for a row of its own.
struct LegendItem {
  std::vector<std::string> lines;
  float width = 0;  // symbol, gap and the longest line
};

LegendItem LayOutEntry(const Font& font, const LegendEntry& e, double width, double size) {
  const float symbol = SymbolWidth(e) + kSymbolGap;
  LegendItem item;
  const float one_line = static_cast<float>(font.MeasureWidth(e.label, size));
  item.lines = {e.label};
  if (symbol + one_line > width) item.lines = WrapText(font, e.label, size, width - symbol);
  float longest = 0;
  for (const std::string& line : item.lines) {
    const float w = static_cast<float>(font.MeasureWidth(line, size));
    if (symbol + w > width) {
      throw PanelTooNarrow("legend: '" + line + "' does not fit in " + FormatPoints(width) +
                           "; widen the figure");
    }
    longest = std::max(longest, w);
  }
  item.width = symbol + longest;
  return item;
}

// Entries in rows that fit `width`: their indices per row, and each entry's lines.
struct LegendRows {
  std::vector<LegendItem> items;
  std::vector<std::vector<std::size_t>> rows;
  std::vector<int> lines;  // per row: its tallest entry's
};

LegendRows FlowRows(const Font& font, const std::vector<LegendEntry>& entries, double width,
                    double size) {
  LegendRows out;
  float used = 0;
  for (std::size_t k = 0; k < entries.size(); ++k) {
    out.items.push_back(LayOutEntry(font, entries[k], width, size));
    const float w = out.items.back().width;
    if (out.rows.empty() || used + kEntryGap + w > width) {
      out.rows.push_back({});
      out.lines.push_back(1);
      used = w;
    } else {
      used += kEntryGap + w;
    }
    out.rows.back().push_back(k);
    out.lines.back() = std::max(out.lines.back(), static_cast<int>(out.items.back().lines.size()));
  }
  return out;
}

}  // namespace

double LegendHeight(const Font& font, const std::vector<LegendEntry>& entries, double width,
                    double size) {
  if (entries.empty()) return 0;
  const double line = font.Layout("Ag", size).height() + 1.5;
  const LegendRows flow = FlowRows(font, entries, width, size);
  int lines = 0;
  for (int n : flow.lines) lines += n;
  return lines * line;
}

std::vector<PlacedText> DrawLegend(Drawing& drawing, const std::shared_ptr<const Font>& font,
                                   const std::vector<LegendEntry>& entries, const Rect& area,
                                   double size) {
  std::vector<PlacedText> texts;
  const double line = font->Layout("Ag", size).height() + 1.5;
  const LegendRows flow = FlowRows(*font, entries, area.width, size);
  const auto& rows = flow.rows;
  int lines_above = 0;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    float total = 0;
    for (std::size_t k : rows[r]) total += flow.items[k].width + kEntryGap;
    total -= kEntryGap;
    float x = area.x + (area.width - total) / 2;
    // The symbol on the middle of the entry's first line.
    const float mid = static_cast<float>(area.y + lines_above * line + line / 2);
    lines_above += flow.lines[r];
    for (std::size_t k : rows[r]) {
      const LegendEntry& e = entries[k];
      const Rect swatch{x, mid - kSwatch / 2, kSwatch, kSwatch};
      float symbol = kSwatch;
      switch (e.kind) {
        case LegendEntry::Kind::kSwatch:
          drawing.FillRect(swatch, e.colour);
          drawing.StrokeRect(swatch, 0.4f, kInk);
          break;
        case LegendEntry::Kind::kHatchedSwatch:
          HatchedSwatch(drawing, swatch);
          drawing.StrokeRect(swatch, 0.4f, kInk);
          break;
        case LegendEntry::Kind::kIntervalHatch:
        case LegendEntry::Kind::kBlowupHatch:
          drawing.FillRect(swatch, e.colour);
          (e.kind == LegendEntry::Kind::kIntervalHatch ? IntervalHatch : BlowupHatch)(
              drawing, {{swatch.x, swatch.y},
                        {swatch.right(), swatch.y},
                        {swatch.right(), swatch.bottom()},
                        {swatch.x, swatch.bottom()}});
          drawing.StrokeRect(swatch, 0.4f, kInk);
          break;
        case LegendEntry::Kind::kMarker:
          DrawMarker(drawing, e.marker, {x + kSwatch / 2, mid}, 4.2f);
          break;
        case LegendEntry::Kind::kLine:
          symbol = 2.2f * kSwatch;
          OverlayLine(drawing, {x, mid}, {x + symbol, mid}, kDash);
          break;
      }
      const TextStyle style{.size = size, .colour = kInk, .v_align = VAlign::kMiddle};
      const std::vector<std::string>& label = flow.items[k].lines;
      float right = x;
      for (std::size_t l = 0; l < label.size(); ++l) {
        const Point at{x + symbol + kSymbolGap, mid + static_cast<float>(l * line)};
        texts.push_back({label[l], drawing.DrawText(font, label[l], at, style), size});
        right = std::max(right, texts.back().box.right());
      }
      x = right + kEntryGap;
    }
  }
  return texts;
}

namespace {

std::string FormatLevel(double v, double step) {
  if (step >= 1 - 1e-12) return FormatTick(v, 1);
  // k/n as the shortest decimal that reads back to it, at most 3 places.
  for (int decimals = 0; decimals <= 3; ++decimals) {
    char text[32];
    std::snprintf(text, sizeof text, "%.*f", decimals, v);
    if (std::abs(std::atof(text) - v) < 1e-9) return WithTrueMinus(text);
  }
  return FormatTick(v, 0.001);
}

}  // namespace

std::vector<PlacedText> DrawColourBar(Drawing& drawing, const std::shared_ptr<const Font>& font,
                                      const ColourScale& scale, const Rect& bar, double tick_pt) {
  std::vector<PlacedText> texts;
  const TextStyle tick{
      .size = tick_pt, .colour = kInk, .h_align = HAlign::kCenter, .v_align = VAlign::kTop};
  const float label_y = bar.bottom() + kTick + kGap;
  if (scale.discrete) {
    const int n = static_cast<int>(scale.levels.size());
    auto image = std::make_shared<Image>(n, 1);
    for (int k = 0; k < n; ++k) image->Set(k, 0, ToRgba8(scale.ColourOf(scale.levels[k])));
    drawing.DrawImage(image, bar);
    const float block = bar.width / n;
    // Label every level, or where they would crowd every d-th, d the
    // smallest spacing that fits and divides the levels' span, so that the
    // first and the last level are labelled and the rest fall on round
    // values (k/16: 0, 0.25, 0.5, 0.75, 1; not 0, 0.188, 0.375, …).
    float widest = 0;
    std::vector<std::string> labels;
    const double step = scale.levels.size() > 1 ? scale.levels[1] - scale.levels[0] : 1;
    for (double v : scale.levels) {
      labels.push_back(FormatLevel(v, step));
      widest = std::max(widest, static_cast<float>(font->MeasureWidth(labels.back(), tick.size)));
    }
    const int fits = std::max(1, static_cast<int>(std::ceil((widest + 3) / block)));
    int every = std::max(1, n - 1);
    for (int d = fits; d < n - 1; ++d) {
      if ((n - 1) % d == 0) {
        every = d;
        break;
      }
    }
    for (int k = 0; k < n; k += every) {
      const float px = bar.x + (k + 0.5f) * block;
      drawing.StrokeLine({px, bar.bottom()}, {px, bar.bottom() + kTick}, kThin, kInk);
      texts.push_back(
          {labels[k], drawing.DrawText(font, labels[k], {px, label_y}, tick), tick.size});
    }
    // White rules between blocks, where a block is wide enough to keep its
    // colour beside them (many levels: the blocks alone).
    for (int k = 1; k < n && block >= 1; ++k) {
      drawing.StrokeLine({bar.x + k * block, bar.y}, {bar.x + k * block, bar.bottom()}, 0.3f,
                         kWhite);
    }
  } else {
    constexpr int kSteps = 256;
    auto image = std::make_shared<Image>(kSteps, 1);
    for (int k = 0; k < kSteps; ++k) {
      image->Set(k, 0, ToRgba8(scale.map->Map((k + 0.5) / kSteps)));
    }
    drawing.DrawImage(image, bar);
    // Pointed tips where physical cells lie beyond the limits.
    const float tip = 3.5f;
    if (scale.clipped_low) {
      const Point t[] = {
          {bar.x, bar.y}, {bar.x, bar.bottom()}, {bar.x - tip, bar.y + bar.height / 2}};
      drawing.FillConvexPolygon(t, Colour(scale.map->Map(0)));
    }
    if (scale.clipped_high) {
      const Point t[] = {{bar.right(), bar.y},
                         {bar.right() + tip, bar.y + bar.height / 2},
                         {bar.right(), bar.bottom()}};
      drawing.FillConvexPolygon(t, Colour(scale.map->Map(1)));
    }
    const AxisTicks ticks = ColourBarTicks(scale, bar.width);
    float last_right = -1e9f;
    for (std::size_t k = 0; k < ticks.values.size(); ++k) {
      const float px = static_cast<float>(bar.x + scale.Position(ticks.values[k]) * bar.width);
      const std::string& text = ticks.labels[k];
      const Rect box = Drawing::TextBox(*font, text, {px, label_y}, tick);
      if (box.x < last_right + 2) continue;  // thinned where they would touch
      drawing.StrokeLine({px, bar.bottom()}, {px, bar.bottom() + kTick}, kThin, kInk);
      texts.push_back({text, drawing.DrawText(font, text, {px, label_y}, tick), tick.size});
      last_right = texts.back().box.right();
    }
  }
  drawing.StrokeRect(bar, 0.4f, kInk);
  return texts;
}

namespace {

// The heat map's narrowest: a 30 × 40 grid still shows cells of 1.5 pt.
constexpr float kMinPlotWidth = 60;

// WrapText's lines made as even as they go in as many lines ("fraction of /
// chaotic samples", not "fraction of chaotic / samples"): the narrowest room
// that needs no more lines than `width` does.
std::vector<std::string> WrapEvenly(const Font& font, const std::string& text, double size,
                                    double width) {
  const std::vector<std::string> lines = WrapText(font, text, size, width);
  if (lines.size() < 2) return lines;
  double lo = 0, hi = width;
  for (int k = 0; k < 24; ++k) {  // to width/2²⁴: far below a glyph's width
    const double mid = (lo + hi) / 2;
    (WrapText(font, text, size, mid).size() <= lines.size() ? hi : lo) = mid;
  }
  return WrapText(font, text, size, hi);
}

class PanelPainter {
 public:
  PanelPainter(const std::shared_ptr<const Font>& font, const ScalarField& field,
               const PanelSpec& spec, const PanelOptions& options)
      : font_(font), field_(field), spec_(spec), options_(options), drawing_(options.width, 1) {}

  PanelFigure Paint() {
    ComputeLayout();
    drawing_ = Drawing(layout_.width, layout_.height);
    drawing_.FillRect({0, 0, static_cast<float>(layout_.width), static_cast<float>(layout_.height)},
                      kWhite);
    DrawCells();
    HatchCells([this](int i, int j) { return field_.IsHatched(i, j); }, IntervalHatch);
    HatchCells([this](int i, int j) { return field_.IsBlowupHatched(i, j); }, BlowupHatch);
    if (options_.shade_nonphysical) DrawNonPhysical();
    DrawGuideLines();
    DrawOverlays();
    DrawGuidesAndRegion();
    DrawAxes();
    if (has_values_) DrawColourbar();
    if (options_.legend && !layout_.legend.empty()) {
      for (PlacedText& t :
           DrawLegend(drawing_, font_, layout_.legend, legend_area_, options_.annotation_pt)) {
        layout_.texts.push_back(std::move(t));
      }
    }
    DrawTitle();
    return {std::move(drawing_), std::move(layout_)};
  }

 private:
  Rect Text(const std::string& text, Point anchor, const TextStyle& style, bool overlay = false) {
    const Rect box = drawing_.DrawText(font_, text, anchor, style);
    layout_.texts.push_back({text, box, style.size});
    if (overlay) layout_.overlay_labels.push_back({text, box, style.size});
    return box;
  }

  double LineHeight(double size) const { return font_->Layout("Ag", size).height(); }

  bool InAxes(double x, double y) const {
    return x >= layout_.axis_x_min && x <= layout_.axis_x_max && y >= layout_.axis_y_min &&
           y <= layout_.axis_y_max;
  }

  void ComputeLayout() {
    const double dx = field_.dx(), dy = field_.dy();
    layout_.axis_x_min = field_.x_min - dx / 2;
    layout_.axis_x_max = field_.x_max + dx / 2;
    layout_.axis_y_min = field_.y_min - dy / 2;
    layout_.axis_y_max = field_.y_max + dy / 2;
    layout_.failed_cells = field_.FailedCount();
    layout_.failed_label = field_.failed_label;
    layout_.straddling_cells = field_.StraddlingCount();
    layout_.straddling_label =
        "95 % interval spans " + field_.threshold_label + ", marked on the colour bar";
    layout_.straddling_short_label = "95 % interval spans the mark at " + field_.threshold_text;
    layout_.blowup_cells = field_.BlowupCount();
    layout_.blowup_label = field_.blowup_label;
    const std::vector<double> physical = field_.PhysicalValues();
    has_values_ = std::any_of(field_.values.begin(), field_.values.end(),
                              [](double v) { return std::isfinite(v); });
    layout_.scale = ChooseColourScale(physical, spec_.scale);

    const float width = static_cast<float>(options_.width);
    const float pad = 3;
    const float title_h = static_cast<float>(LineHeight(options_.title_pt));
    const float tick_h = static_cast<float>(LineHeight(options_.tick_pt));
    const float label_h = static_cast<float>(LineHeight(options_.label_pt));
    x_ticks_ = NiceTicks(layout_.axis_x_min, layout_.axis_x_max,
                         std::max(2, static_cast<int>(width / 24)));
    // The y ticks' widest label sets the left margin.
    float y_tick_w = 0;
    std::vector<double> y_try = NiceTicks(layout_.axis_y_min, layout_.axis_y_max, 6);
    for (double t : y_try) {
      y_tick_w = std::max(y_tick_w, static_cast<float>(font_->MeasureWidth(
                                        FormatTick(t, Step(y_try)), options_.tick_pt)));
    }
    const float left = pad + label_h + kGap + y_tick_w + kGap + kTick;
    // Half the widest x tick label may stick out right of the plot.
    float x_tick_half = 0;
    for (double t : x_ticks_) {
      x_tick_half =
          std::max(x_tick_half, 0.5f * static_cast<float>(font_->MeasureWidth(
                                           FormatTick(t, Step(x_ticks_)), options_.tick_pt)));
    }
    const float right = std::max(pad + 1, x_tick_half + 1);
    const float plot_w = width - left - right;
    if (plot_w < kMinPlotWidth) {
      throw PanelTooNarrow("panel: " + FormatPoints(options_.width) +
                           " leaves no room for the plot at these text sizes; widen the figure "
                           "or use fewer columns");
    }
    title_lines_ = PanelTitleLines(*font_, spec_.title, options_);
    // Equal scales on both axes (the triangle's edges at 45°), within
    // limits that keep a tall or flat grid readable.
    const double aspect = std::clamp(
        (layout_.axis_y_max - layout_.axis_y_min) / (layout_.axis_x_max - layout_.axis_x_min), 0.45,
        1.3);
    const float plot_h = static_cast<float>(plot_w * aspect);
    const int title_rows = std::max(options_.title_lines, static_cast<int>(title_lines_.size()));
    const float top = pad + title_rows * title_h + 2.5f;
    // A title shorter than its room sits on the plot.
    title_y_ = pad + (title_rows - static_cast<int>(title_lines_.size())) * title_h;
    layout_.plot = {left, top, plot_w, plot_h};
    y_ticks_ = NiceTicks(layout_.axis_y_min, layout_.axis_y_max,
                         std::max(2, static_cast<int>(plot_h / 16)));

    float y = top + plot_h + kTick + kGap + tick_h + 1.5f + label_h;  // below the x label
    if (has_values_) {
      y += 4;
      layout_.colourbar = {left + 4, y, plot_w - 8, 4.5f};
      y += 4.5f + kTick + kGap + tick_h + 1.5f;
      colourbar_quantity_ = spec_.colourbar_label;
      if (!layout_.scale.discrete) {
        const std::string factor = ColourBarTicks(layout_.scale, layout_.colourbar.width).factor;
        if (!factor.empty()) colourbar_quantity_ += " " + factor;
      }
      std::string label = colourbar_quantity_;
      const std::string note = layout_.scale.note.empty() ? "" : "(" + layout_.scale.note + ")";
      if (!note.empty()) label += " " + note;
      const double size = options_.annotation_pt;
      colourbar_lines_ = {label};
      if (font_->MeasureWidth(label, size) > plot_w) {
        // The note on a line of its own (a label without one has no "()"),
        // and either broken where it is longer than the plot is wide.
        colourbar_lines_ = WrapEvenly(*font_, colourbar_quantity_, size, plot_w);
        if (!note.empty()) {
          for (std::string& line : WrapEvenly(*font_, note, size, plot_w))
            colourbar_lines_.push_back(std::move(line));
        }
      }
      // Each line under the plot's middle, moved in where it would leave the
      // panel; one that the panel cannot hold is refused.
      for (const std::string& line : colourbar_lines_) {
        if (font_->MeasureWidth(line, size) > width - 2 * pad) {
          throw PanelTooNarrow("panel: " + FormatPoints(options_.width) + " is too narrow for '" +
                               line + "' at " + FormatPoints(size) +
                               "; widen the figure or use fewer columns");
        }
      }
      colourbar_label_y_ = y;
      y += static_cast<float>(colourbar_lines_.size() * LineHeight(size));
    }
    BuildLegend();
    if (options_.legend && !layout_.legend.empty()) {
      y += 3;
      const float h = static_cast<float>(
          LegendHeight(*font_, layout_.legend, width - 2 * pad, options_.annotation_pt));
      legend_area_ = {pad, y, width - 2 * pad, h};
      y += h;
    }
    layout_.width = options_.width;
    layout_.height = y + pad;
  }

  // The polygons where a triangle inequality fails, clipped to the axes:
  // x + y < 1 (I1 > I2 + I3), y − x > 1 (I3 > I1 + I2), x − y > 1 (I2 > I1 + I3).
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
      std::vector<Point> points;
      for (const DataPoint& p : clipped) points.push_back(layout_.DataToPoint(p.x, p.y));
      polygons.push_back(std::move(points));
    }
    return polygons;
  }

  void BuildLegend() {
    // Overlays first, one entry per name, in the order given.
    for (const PlaneOverlay& o : spec_.overlays) {
      if (!OverlayVisible(o)) continue;
      LegendEntry e;
      e.label = o.label;
      e.marker = o.name;
      e.kind = o.kind == PlaneOverlay::Kind::kLine ? LegendEntry::Kind::kLine
                                                   : LegendEntry::Kind::kMarker;
      if (o.kind == PlaneOverlay::Kind::kPlane) continue;  // written in the plot instead
      if (std::find(layout_.legend.begin(), layout_.legend.end(), e) == layout_.legend.end()) {
        layout_.legend.push_back(e);
      }
    }
    layout_.nonphysical_visible = options_.shade_nonphysical && !NonPhysicalPolygons().empty();
    if (layout_.nonphysical_visible) {
      layout_.legend.push_back(
          {LegendEntry::Kind::kHatchedSwatch, spec_.nonphysical_legend, kNonPhysicalFill, ""});
    }
    if (layout_.straddling_cells > 0) {
      layout_.legend.push_back(
          {LegendEntry::Kind::kIntervalHatch,
           layout_.straddling_short_label + " (" + std::to_string(layout_.straddling_cells) + ")",
           Colour(layout_.scale.map->Map(0.5)), ""});
    }
    if (layout_.blowup_cells > 0) {
      layout_.legend.push_back(
          {LegendEntry::Kind::kBlowupHatch,
           layout_.blowup_label + " (" + std::to_string(layout_.blowup_cells) + ")", kWhite, ""});
    }
    if (layout_.failed_cells > 0) {
      layout_.legend.push_back(
          {LegendEntry::Kind::kSwatch,
           layout_.failed_label + " (" + std::to_string(layout_.failed_cells) + ")",
           Colour(layout_.scale.map->failed_colour()), ""});
    }
  }

  bool OverlayVisible(const PlaneOverlay& o) const {
    switch (o.kind) {
      case PlaneOverlay::Kind::kPoint:
        return InAxes(o.x, o.y);
      case PlaneOverlay::Kind::kLine:
        return ClipLineToBox(o.a, o.b, o.c, layout_.axis_x_min, layout_.axis_x_max,
                             layout_.axis_y_min, layout_.axis_y_max)
            .has_value();
      case PlaneOverlay::Kind::kPlane:
        return true;
    }
    return false;
  }

  void DrawCells() {
    // One pixel per cell, row 0 the top (j = ny − 1); NaN cells transparent.
    auto image = std::make_shared<Image>(field_.nx, field_.ny, Rgba8{255, 255, 255, 0});
    for (int j = 0; j < field_.ny; ++j) {
      for (int i = 0; i < field_.nx; ++i) {
        const double v = field_.value(i, j);
        const int row = field_.ny - 1 - j;
        if (field_.is_failed(i, j)) {
          image->Set(i, row, ToRgba8(layout_.scale.map->failed_colour()));
        } else if (std::isfinite(v)) {
          image->Set(i, row, ToRgba8(layout_.scale.ColourOf(v)));
        }
      }
    }
    drawing_.DrawImage(image, layout_.plot);
  }

  // The cells `marked` picks, hatched cell by cell with `hatch` (the lines of
  // neighbours join into one hatch): those whose interval spans the
  // threshold, and those resting on a blown-up slice; the non-physical
  // region has its own hatch.
  template <typename Marked>
  void HatchCells(Marked marked, void (*hatch)(Drawing&, const std::vector<Point>&)) {
    const double dx = field_.dx(), dy = field_.dy();
    for (int j = 0; j < field_.ny; ++j) {
      for (int i = 0; i < field_.nx; ++i) {
        if (!marked(i, j)) continue;
        const Point a = layout_.DataToPoint(field_.x(i) - dx / 2, field_.y(j) + dy / 2);
        const Point b = layout_.DataToPoint(field_.x(i) + dx / 2, field_.y(j) - dy / 2);
        hatch(drawing_, {{a.x, a.y}, {b.x, a.y}, {b.x, b.y}, {a.x, b.y}});
      }
    }
  }

  // The region where no body lives, exactly (not cell by cell): opaque
  // neutral grey over whatever its cells hold, hatched, and its boundary.
  void DrawNonPhysical() {
    for (const std::vector<Point>& polygon : NonPhysicalPolygons()) {
      drawing_.FillConvexPolygon(polygon, kNonPhysicalFill);
      if (options_.hatch_spacing > 0) {
        Hatch(drawing_, polygon, static_cast<float>(options_.hatch_spacing), 0.35f);
      }
    }
    // The boundary lines themselves: x + y = 1 and |x − y| = 1.
    const struct { double a, b, c; } boundaries[] = {{1, 1, 1}, {1, -1, 1}, {1, -1, -1}};
    for (const auto& line : boundaries) {
      const auto segment =
          ClipLineToBox(line.a, line.b, line.c, layout_.axis_x_min, layout_.axis_x_max,
                        layout_.axis_y_min, layout_.axis_y_max);
      if (!segment) continue;
      drawing_.StrokeLine(layout_.DataToPoint(segment->first.x, segment->first.y),
                          layout_.DataToPoint(segment->second.x, segment->second.y), 0.6f,
                          kBoundary);
    }
  }

  // Where a marker of `name` meant for `p` is drawn: at p, or, where it
  // would cross the frame, moved in just far enough to lie whole inside it
  // (at most the marker's half size), so that the frame never cuts it and
  // the axes stay exact.
  Point InsidePlot(const std::string& name, Point p, float size) const {
    const Rect inside = layout_.plot.Inflated(-kThin / 2);
    const Rect box = MarkerBox(name, p, size);
    auto shift = [](float lo, float hi, float inner_lo, float inner_hi) {
      if (lo < inner_lo) return inner_lo - lo;
      if (hi > inner_hi) return inner_hi - hi;
      return 0.0f;
    };
    return {p.x + shift(box.x, box.right(), inside.x, inside.right()),
            p.y + shift(box.y, box.bottom(), inside.y, inside.bottom())};
  }

  void DrawOverlays() {
    const float marker = 4.2f;  // pt across
    // Lines under points.
    for (const PlaneOverlay& o : spec_.overlays) {
      if (o.kind != PlaneOverlay::Kind::kLine) continue;
      const auto segment = ClipLineToBox(o.a, o.b, o.c, layout_.axis_x_min, layout_.axis_x_max,
                                         layout_.axis_y_min, layout_.axis_y_max);
      if (!segment) continue;
      OverlayLine(drawing_, layout_.DataToPoint(segment->first.x, segment->first.y),
                  layout_.DataToPoint(segment->second.x, segment->second.y), kDash);
      layout_.overlays.push_back(
          {o, segment->first.x, segment->first.y, segment->second.x, segment->second.y});
    }
    for (const PlaneOverlay& o : spec_.overlays) {
      if (o.kind != PlaneOverlay::Kind::kPoint || !InAxes(o.x, o.y)) continue;
      const Point p = InsidePlot(o.name, layout_.DataToPoint(o.x, o.y), marker);
      DrawMarker(drawing_, o.name, p, marker);
      taken_.push_back({p.x - marker, p.y - marker, 2 * marker, 2 * marker});
      layout_.overlays.push_back({o, o.x, o.y, o.x, o.y});
    }
    for (const PlaneOverlay& o : spec_.overlays) {
      if (o.kind != PlaneOverlay::Kind::kPlane) continue;
      // The whole plane: said in the plot's top-left corner.
      const Rect& plot = layout_.plot;
      PlaceLabel(o.label,
                 {{{plot.x + 3, plot.y + 3},
                   {.size = options_.annotation_pt, .colour = kInk, .v_align = VAlign::kTop}}});
      layout_.overlays.push_back(
          {o, layout_.axis_x_min, layout_.axis_y_min, layout_.axis_x_max, layout_.axis_y_max});
    }
  }

  // Places `text` at the first candidate anchor whose box stays inside the
  // plot and clear of every label and marker placed so far. If none fits at
  // the annotation size, sizes down to 6 pt are tried before giving up.
  void PlaceLabel(const std::string& text,
                  const std::vector<std::pair<Point, TextStyle>>& candidates) {
    for (double size = options_.annotation_pt; size >= 6 - 1e-9; size -= 0.5) {
      for (auto [anchor, style] : candidates) {
        style.size = size;
        const Rect box = Drawing::TextBox(*font_, text, anchor, style).Inflated(0.8f);
        if (!layout_.plot.Inflated(-0.5f).Encloses(box)) continue;
        bool clear = true;
        for (const Rect& taken : taken_) clear = clear && !taken.Intersects(box);
        if (!clear) continue;
        drawing_.FillRect(box, kLabelBackground);
        Text(text, anchor, style, /*overlay=*/true);
        taken_.push_back(box);
        return;
      }
    }
    throw RenderError("panel: no room for the label '" + text + "'; widen the figure");
  }

  std::vector<const GuideLine*> ShownGuides() const {
    std::vector<const GuideLine*> shown;
    for (const GuideLine& g : spec_.guides) {
      if (InAxes(layout_.axis_x_min, g.y)) shown.push_back(&g);
    }
    return shown;
  }

  // The guide lines, under the overlays: a marker on a guide stays whole.
  void DrawGuideLines() {
    const float dotted[] = {0.8f, 1.6f};
    const Rect& plot = layout_.plot;
    for (const GuideLine* g : ShownGuides()) {
      const float py = layout_.DataToPoint(0, g->y).y;
      OverlayLine(drawing_, {plot.x, py}, {plot.right(), py}, dotted);
    }
  }

  // The guides' labels (placed clear of the markers) and the region's name.
  void DrawGuidesAndRegion() {
    const Rect& plot = layout_.plot;
    auto style = [&](HAlign h, VAlign v) {
      return TextStyle{.size = options_.annotation_pt, .colour = kInk, .h_align = h, .v_align = v};
    };
    for (const GuideLine* g : ShownGuides()) {
      const float py = layout_.DataToPoint(0, g->y).y;
      PlaceLabel(g->label, {{{plot.right() - 2, py - 1.5f}, style(HAlign::kRight, VAlign::kBottom)},
                            {{plot.right() - 2, py + 1.5f}, style(HAlign::kRight, VAlign::kTop)},
                            {{plot.x + 2, py - 1.5f}, style(HAlign::kLeft, VAlign::kBottom)},
                            {{plot.x + 2, py + 1.5f}, style(HAlign::kLeft, VAlign::kTop)}});
    }
    if (!spec_.region_label.empty() && InAxes(spec_.region_x, spec_.region_y)) {
      const Point p = layout_.DataToPoint(spec_.region_x, spec_.region_y);
      PlaceLabel(spec_.region_label, {{p, style(HAlign::kCenter, VAlign::kMiddle)}});
    }
  }

  void DrawAxes() {
    const Rect& plot = layout_.plot;
    drawing_.StrokeRect(plot, kThin, kInk);
    const TextStyle tick{.size = options_.tick_pt, .colour = kInk};
    for (double t : x_ticks_) {
      const float px = layout_.DataToPoint(t, 0).x;
      drawing_.StrokeLine({px, plot.bottom()}, {px, plot.bottom() + kTick}, kThin, kInk);
      TextStyle s = tick;
      s.h_align = HAlign::kCenter;
      s.v_align = VAlign::kTop;
      Text(FormatTick(t, Step(x_ticks_)), {px, plot.bottom() + kTick + kGap}, s);
    }
    for (double t : y_ticks_) {
      const float py = layout_.DataToPoint(0, t).y;
      drawing_.StrokeLine({plot.x - kTick, py}, {plot.x, py}, kThin, kInk);
      TextStyle s = tick;
      s.h_align = HAlign::kRight;
      s.v_align = VAlign::kMiddle;
      Text(FormatTick(t, Step(y_ticks_)), {plot.x - kTick - kGap, py}, s);
    }
    const float tick_h = static_cast<float>(LineHeight(options_.tick_pt));
    const TextStyle label{.size = options_.label_pt,
                          .colour = kInk,
                          .h_align = HAlign::kCenter,
                          .v_align = VAlign::kTop};
    // Ratios of moments of inertia: dimensionless.
    Text("I\u2082/I\u2081", {plot.x + plot.width / 2, plot.bottom() + kTick + kGap + tick_h + 1.5f},
         label);
    TextStyle y_label = label;
    y_label.vertical = true;
    Text("I\u2083/I\u2081", {3, plot.y + plot.height / 2}, y_label);
  }

  void DrawColourbar() {
    const Rect& bar = layout_.colourbar;
    const ColourScale& scale = layout_.scale;
    for (PlacedText& t : DrawColourBar(drawing_, font_, scale, bar, options_.tick_pt)) {
      layout_.texts.push_back(std::move(t));
    }
    DrawThresholdMark();
    const double size = options_.annotation_pt;
    const TextStyle label{
        .size = size, .colour = kInk, .h_align = HAlign::kCenter, .v_align = VAlign::kTop};
    const float cx = layout_.plot.x + layout_.plot.width / 2;
    const float line = static_cast<float>(LineHeight(size));
    const float pad = 3, width = static_cast<float>(layout_.width);
    for (std::size_t k = 0; k < colourbar_lines_.size(); ++k) {
      const float half = static_cast<float>(font_->MeasureWidth(colourbar_lines_[k], size)) / 2;
      const float x = std::clamp(cx, pad + half, width - pad - half);
      Text(colourbar_lines_[k], {x, colourbar_label_y_ + k * line}, label);
    }
  }

  // The threshold as a bar across the colour bar, a little taller than it,
  // where it lies within the bar's range.
  void DrawThresholdMark() {
    if (!field_.threshold) return;
    const ColourScale& scale = layout_.scale;
    const double t = *field_.threshold;
    const bool inside = scale.discrete ? !scale.levels.empty() && t >= scale.levels.front() &&
                                             t <= scale.levels.back()
                                       : t >= scale.lo && t <= scale.hi;
    if (!inside) return;
    const Rect& bar = layout_.colourbar;
    const float x = static_cast<float>(bar.x + scale.Position(t) * bar.width);
    drawing_.StrokeLine({x, bar.y - 1.5f}, {x, bar.bottom() + 1.5f}, 1.8f, kWhite);
    drawing_.StrokeLine({x, bar.y - 1.5f}, {x, bar.bottom() + 1.5f}, 0.8f, kInk);
    layout_.threshold_mark = x;
  }

  void DrawTitle() {
    const float width = static_cast<float>(layout_.width);
    const TextStyle style{.size = options_.title_pt,
                          .colour = kInk,
                          .h_align = HAlign::kCenter,
                          .v_align = VAlign::kTop};
    const float line = static_cast<float>(LineHeight(options_.title_pt));
    for (std::size_t k = 0; k < title_lines_.size(); ++k)
      Text(title_lines_[k], {width / 2, title_y_ + k * line}, style);
  }

  std::shared_ptr<const Font> font_;
  const ScalarField& field_;
  const PanelSpec& spec_;
  const PanelOptions& options_;
  Drawing drawing_;
  PanelLayout layout_;
  bool has_values_ = false;
  std::string colourbar_quantity_;            // the spec's label and the ticks' factor (×10ⁿ)
  std::vector<std::string> colourbar_lines_;  // with the note, as drawn
  float colourbar_label_y_ = 0;               // the first line's top
  std::vector<std::string> title_lines_;
  float title_y_ = 3;  // the first line's top
  Rect legend_area_;
  std::vector<double> x_ticks_, y_ticks_;
  std::vector<Rect> taken_;  // overlay labels and markers placed so far
};

}  // namespace

std::vector<std::string> PanelTitleLines(const Font& font, const std::string& title,
                                         const PanelOptions& options) {
  // 3 pt clear of either side.
  const double room = options.width - 6;
  std::vector<std::string> lines = {title};
  if (font.MeasureWidth(title, options.title_pt) > room)
    lines = WrapText(font, title, options.title_pt, room);
  bool fits = lines.size() <= 2;
  for (const std::string& line : lines)
    fits = fits && font.MeasureWidth(line, options.title_pt) <= room;
  if (!fits) {
    throw PanelTooNarrow("panel: " + FormatPoints(options.width) +
                         " is too narrow for the title '" + title + "' in two lines at " +
                         FormatPoints(options.title_pt) +
                         "; widen the figure or use fewer columns");
  }
  return lines;
}

PanelFigure DrawPanel(const std::shared_ptr<const Font>& font, const ScalarField& field,
                      const PanelSpec& spec, const PanelOptions& options) {
  std::string error;
  if (!field.IsValid(&error) || !options.IsValid(&error)) throw RenderError(error);
  if (!font) throw RenderError("panel: no font");
  return PanelPainter(font, field, spec, options).Paint();
}

float WidestLabel(const Font& font, const std::vector<std::string>& labels, double size) {
  float widest = 0;
  for (const std::string& label : labels) {
    widest = std::max(widest, static_cast<float>(font.MeasureWidth(label, size)));
  }
  return widest;
}

}  // namespace atlas
