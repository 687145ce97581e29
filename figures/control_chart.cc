#include "figures/control_chart.h"

#include <algorithm>
#include <cstdio>

#include "draw/canvas.h"
#include "draw/font.h"
#include "draw/offscreen_context.h"
#include "draw/render_error.h"
#include "figures/panel.h"

namespace atlas {

void WriteControlChart(const std::filesystem::path& path,
                       const std::vector<ControlChartCase>& cases,
                       const std::vector<PngText>& metadata) {
  if (cases.empty() || cases.front().methods.empty()) {
    throw RenderError("control chart: no manoeuvre to draw");
  }
  for (const ControlChartCase& c : cases) {
    if (c.methods.size() != cases.front().methods.size()) {
      throw RenderError("control chart: every manoeuvre must have the same methods");
    }
  }
  const Colour colours[3] = {{0.12f, 0.35f, 0.75f}, {0.1f, 0.1f, 0.1f}, {0.85f, 0.4f, 0.05f}};
  const char* rows[3] = {"|u| (torque)", "T_kin(t) \u2212 T_kin(0)",
                         "|K_geo(\u03a9) + K_ext(\u0393)|"};
  const int cell_w = 460, cell_h = 250, margin_l = 80, margin_t = 70;
  const int width = margin_l + cell_w * static_cast<int>(cases.size()) + 20;
  const int height = margin_t + 3 * cell_h + 30;
  auto gl = CreateOffscreenContext();
  Font font;
  Canvas canvas(*gl, width, height);
  canvas.Clear(kWhite);
  canvas.DrawText(
      font, "GCCT benchmark: I = (2, 2, 1), \u03bc = (1, 0, 0), \u03b8\u2080 = 20\u00b0, T = 20",
      {width / 2.0f, 24}, {.pixel_size = 18, .h_align = HAlign::kCenter});
  float legend_x = width / 2.0f - 170;
  const std::size_t methods = std::min<std::size_t>(3, cases.front().methods.size());
  for (std::size_t k = 0; k < methods; ++k) {
    canvas.StrokeLine({legend_x, 44}, {legend_x + 30, 44}, 3, colours[k]);
    canvas.DrawText(font, cases.front().methods[k].name, {legend_x + 36, 49}, {.pixel_size = 14});
    legend_x += 120;
  }
  for (std::size_t col = 0; col < cases.size(); ++col) {
    const ControlChartCase& c = cases[col];
    for (int row = 0; row < 3; ++row) {
      const Rect plot{static_cast<float>(margin_l + cell_w * col) + 10,
                      static_cast<float>(margin_t + cell_h * row) + 24,
                      static_cast<float>(cell_w) - 40, static_cast<float>(cell_h) - 60};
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
      const double t_end = c.manoeuvre.duration;
      auto to_pixel = [&](double t, double v) {
        return Point{plot.x + static_cast<float>(t / t_end) * plot.width,
                     plot.bottom() - static_cast<float>((v - lo) / (hi - lo)) * plot.height};
      };
      const std::vector<double> v_ticks = NiceTicks(lo, hi, 5);
      for (double tick : v_ticks) {
        const Point p = to_pixel(0, tick);
        canvas.StrokeLine({plot.x, p.y}, {plot.right(), p.y}, 1, {0.88f, 0.88f, 0.88f});
        canvas.DrawText(font, FormatTick(tick, v_ticks.size() > 1 ? v_ticks[1] - v_ticks[0] : 0),
                        {plot.x - 4, p.y},
                        {.pixel_size = 11, .h_align = HAlign::kRight, .v_align = VAlign::kMiddle});
      }
      const std::vector<double> t_ticks = NiceTicks(0, t_end, 5);
      for (double tick : t_ticks) {
        const Point p = to_pixel(tick, lo);
        canvas.DrawText(font, FormatTick(tick, t_ticks.size() > 1 ? t_ticks[1] - t_ticks[0] : 0),
                        {p.x, plot.bottom() + 4},
                        {.pixel_size = 11, .h_align = HAlign::kCenter, .v_align = VAlign::kTop});
      }
      canvas.StrokeRect(plot, 1, kBlack);
      for (std::size_t k = 0; k < methods; ++k) {
        std::vector<Point> line;
        for (std::size_t n = 0; n < c.methods[k].run.t.size(); ++n) {
          line.push_back(to_pixel(c.methods[k].run.t[n], value(c.methods[k], n)));
        }
        canvas.StrokePolyline(line, 2, colours[k]);
      }
      char title[128];
      std::snprintf(title, sizeof title, "\u03b4 = %g\u00b0: %s", c.manoeuvre.delta_deg, rows[row]);
      canvas.DrawText(font, title, {plot.x + plot.width / 2, plot.y - 6},
                      {.pixel_size = 13, .h_align = HAlign::kCenter});
      if (row == 2) {
        canvas.DrawText(font, "t", {plot.x + plot.width / 2, plot.bottom() + 20},
                        {.pixel_size = 12, .h_align = HAlign::kCenter, .v_align = VAlign::kTop});
      }
    }
  }
  WritePngAtomically(path, canvas.ReadImage(), metadata);
}

}  // namespace atlas
