#include "figures/control_chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "draw/render_error.h"
#include "figures/panel.h"

namespace atlas {
namespace {

const Colour kInk{0.08f, 0.08f, 0.08f, 1};
const Colour kGrid{0.88f, 0.88f, 0.88f, 1};
// Okabe–Ito: blue, black, orange — told apart in print and by colour-blind readers.
const Colour kMethodColours[] = {{0.0f, 0.45f, 0.70f}, {0.1f, 0.1f, 0.1f}, {0.90f, 0.62f, 0.0f}};
const float kMethodDash[3][2] = {{0, 0}, {2.5f, 1.2f}, {0.8f, 1.0f}};

// Titles and axis labels, "_{…}" a subscript (Drawing::DrawSubscriptedText):
// the kinetic energy is T_kin, as in docs/model.md, apart from the horizon T
// of the title.
struct Quantity {
  const char* title;
  const char* axis;  // the y axis label, with units
};
const Quantity kRows[] = {
    {"control torque |u|", "|u(t)| (units of |\u03bc|)"},
    {"kinetic energy T_{kin}", "T_{kin}(t) \u2212 T_{kin}(0) (units of |\u03bc|)"},
    {"balance residual |K_{geo} + K_{ext}|", "residual (t\u2080\u207b\u00b2)"},
};

}  // namespace

Drawing DrawControlChart(const std::shared_ptr<const Font>& font,
                         const std::vector<ControlChartCase>& cases, double width_pt) {
  if (cases.empty() || cases.front().methods.empty()) {
    throw RenderError("control chart: no manoeuvre to draw");
  }
  for (const ControlChartCase& c : cases) {
    if (c.methods.size() != cases.front().methods.size()) {
      throw RenderError("control chart: every manoeuvre must have the same methods");
    }
  }
  const double tick_pt = 7, label_pt = 7.5, title_pt = 8.5;
  const float tick_h = static_cast<float>(font->Layout("Ag", tick_pt).height());
  const float label_h = static_cast<float>(font->Layout("Ag", label_pt).height());
  const float title_h = static_cast<float>(font->Layout("Ag", title_pt).height());
  const float width = static_cast<float>(width_pt);
  const int columns = static_cast<int>(cases.size());
  const float top = 4 + title_h + 4 + tick_h + 6;  // title, legend
  const float cell_w = (width - 6) / columns;
  const float left = 4 + label_h + 2 + 24;  // y label and tick labels (up to "0.025")
  const float plot_w = cell_w - left - 6;
  const float plot_h = plot_w * 0.55f;
  const float cell_h = label_h + 3 + plot_h + 2.5f + 2 + tick_h + 2 + label_h + 6;
  const float height = top + 3 * cell_h + 2;
  Drawing d(width, height);
  d.FillRect({0, 0, width, height}, kWhite);
  d.DrawText(
      font, "GCCT benchmark: I = (2, 2, 1), \u03bc = (1, 0, 0), \u03b8\u2080 = 20\u00b0, T = 20",
      {width / 2, 4},
      {.size = title_pt, .colour = kInk, .h_align = HAlign::kCenter, .v_align = VAlign::kTop});
  // Legend: one line sample per method.
  const std::size_t methods = std::min<std::size_t>(3, cases.front().methods.size());
  float legend_w = 0;
  for (std::size_t k = 0; k < methods; ++k) {
    legend_w += 18 + 3 +
                static_cast<float>(font->MeasureWidth(cases.front().methods[k].name, tick_pt)) + 10;
  }
  float x = (width - legend_w) / 2;
  const float legend_y = 4 + title_h + 4 + tick_h / 2;
  for (std::size_t k = 0; k < methods; ++k) {
    const std::span<const float> dash = kMethodDash[k][0] > 0
                                            ? std::span<const float>(kMethodDash[k], 2)
                                            : std::span<const float>();
    d.StrokeLine({x, legend_y}, {x + 18, legend_y}, 1.2f, kMethodColours[k], dash);
    const Rect box = d.DrawText(font, cases.front().methods[k].name, {x + 21, legend_y},
                                {.size = tick_pt, .colour = kInk, .v_align = VAlign::kMiddle});
    x = box.right() + 10;
  }
  for (int col = 0; col < columns; ++col) {
    const ControlChartCase& c = cases[col];
    for (int row = 0; row < 3; ++row) {
      const float cx = 3 + cell_w * col, cy = top + cell_h * row;
      const Rect plot{cx + left, cy + label_h + 3, plot_w, plot_h};
      auto value = [&](const ControlChartMethod& m, std::size_t n) {
        if (row == 0) return m.run.u[n].norm();
        if (row == 1) {
          return KineticEnergy(c.manoeuvre.body, m.run.x[n].head<3>()) -
                 KineticEnergy(c.manoeuvre.body, m.run.x[0].head<3>());
        }
        return BalanceResidual(c.manoeuvre.body, m.run.x[n]).norm();
      };
      double lo = 0, hi = 0;
      for (const ControlChartMethod& m : c.methods) {
        for (std::size_t n = 0; n < m.run.t.size(); ++n) {
          lo = std::min(lo, value(m, n));
          hi = std::max(hi, value(m, n));
        }
      }
      if (!(hi > lo)) hi = lo + 1;
      {
        // The axis spans whole ticks, so the top and bottom are labelled.
        const std::vector<double> first = NiceTicks(lo, hi, 4);
        const double step = first.size() > 1 ? first[1] - first[0] : hi - lo;
        lo = std::floor(lo / step + 1e-9) * step;
        hi = std::ceil(hi / step - 1e-9) * step;
      }
      const AxisTicks v_ticks = MakeAxisTicks(lo, hi, 4);
      const double t_end = c.manoeuvre.duration;
      auto to_point = [&](double t, double v) {
        return Point{plot.x + static_cast<float>(t / t_end) * plot.width,
                     plot.bottom() - static_cast<float>((v - lo) / (hi - lo)) * plot.height};
      };
      for (std::size_t k = 0; k < v_ticks.values.size(); ++k) {
        const Point p = to_point(0, v_ticks.values[k]);
        d.StrokeLine({plot.x, p.y}, {plot.right(), p.y}, 0.4f, kGrid);
        d.StrokeLine({plot.x - 2.5f, p.y}, {plot.x, p.y}, 0.5f, kInk);
        d.DrawText(font, v_ticks.labels[k], {plot.x - 4.5f, p.y},
                   {.size = tick_pt,
                    .colour = kInk,
                    .h_align = HAlign::kRight,
                    .v_align = VAlign::kMiddle});
      }
      const std::vector<double> t_ticks = NiceTicks(0, t_end, 4);
      for (double tick : t_ticks) {
        const Point p = to_point(tick, lo);
        d.StrokeLine({p.x, plot.bottom()}, {p.x, plot.bottom() + 2.5f}, 0.5f, kInk);
        d.DrawText(
            font, FormatTick(tick, t_ticks.size() > 1 ? t_ticks[1] - t_ticks[0] : 1),
            {p.x, plot.bottom() + 4.5f},
            {.size = tick_pt, .colour = kInk, .h_align = HAlign::kCenter, .v_align = VAlign::kTop});
      }
      for (std::size_t k = 0; k < methods; ++k) {
        std::vector<Point> line;
        for (std::size_t n = 0; n < c.methods[k].run.t.size(); ++n) {
          line.push_back(to_point(c.methods[k].run.t[n], value(c.methods[k], n)));
        }
        const std::span<const float> dash = kMethodDash[k][0] > 0
                                                ? std::span<const float>(kMethodDash[k], 2)
                                                : std::span<const float>();
        d.StrokePolyline(line, 1.0f, kMethodColours[k], dash);
      }
      d.StrokeRect(plot, 0.5f, kInk);
      char title[160];
      std::snprintf(title, sizeof title, "\u03b4 = %g\u00b0: %s", c.manoeuvre.delta_deg,
                    kRows[row].title);
      double title_size = label_pt;  // within its column
      while (title_size > 7 &&
             Drawing::SubscriptedTextBox(*font, title, {0, 0}, {.size = title_size}).width >
                 cell_w - 4)
        title_size -= 0.25;
      d.DrawSubscriptedText(font, title, {cx + cell_w / 2, plot.y - 2},
                            {.size = title_size,
                             .colour = kInk,
                             .h_align = HAlign::kCenter,
                             .v_align = VAlign::kBottom});
      d.DrawText(
          font, "time t", {plot.x + plot.width / 2, plot.bottom() + 4.5f + tick_h + 1},
          {.size = label_pt, .colour = kInk, .h_align = HAlign::kCenter, .v_align = VAlign::kTop});
      const std::string axis = v_ticks.factor.empty()
                                   ? std::string(kRows[row].axis)
                                   : std::string(kRows[row].axis) + " " + v_ticks.factor;
      d.DrawSubscriptedText(font, axis, {cx + 3, plot.y + plot.height / 2},
                            {.size = tick_pt,
                             .colour = kInk,
                             .h_align = HAlign::kCenter,
                             .v_align = VAlign::kTop,
                             .vertical = true});
    }
  }
  return d;
}

}  // namespace atlas
