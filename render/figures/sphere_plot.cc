#include "figures/sphere_plot.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "draw/colormap.h"
#include "draw/render_error.h"
#include "figures/panel.h"

namespace atlas {
namespace {

const Colour kInk{0.08f, 0.08f, 0.08f, 1};
const Colour kStaude{0.86f, 0.08f, 0.24f, 1};
constexpr std::size_t kMaxSegments = 6000;  // enough for a smooth curve, light in a PDF

float TitleSpace(const SpherePlotOptions& o) { return static_cast<float>(o.title_pt * 2.2); }

// The sphere's centre and radius in points.
void Frame(const SpherePlotOptions& o, Point* centre, float* radius) {
  const float size = static_cast<float>(o.size);
  *radius = 0.40f * size;
  *centre = {size / 2, TitleSpace(o) + 0.5f * size};
}

}  // namespace

bool SpherePlotOptions::IsValid(std::string* error) const {
  if (!(size >= 144 && size <= 2000)) {
    *error = "sphere plot: size must lie in 144…2000 pt (2…28 in)";
    return false;
  }
  if (!std::isfinite(azimuth_deg) || !std::isfinite(elevation_deg) ||
      std::abs(elevation_deg) > 90) {
    *error = "sphere plot: azimuth must be finite and elevation within ±90°";
    return false;
  }
  return true;
}

SphereProjection ProjectOnSphere(const Vec3& p, const SpherePlotOptions& o) {
  // Camera frame: the viewer looks from v = (cos el cos az, cos el sin az,
  // sin el); screen right r = e₃ × v / |…|, screen up u = v × r.
  const double az = o.azimuth_deg * std::numbers::pi / 180;
  const double el = o.elevation_deg * std::numbers::pi / 180;
  const Vec3 view(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  const Vec3 right = Vec3(-std::sin(az), std::cos(az), 0);
  const Vec3 up = view.cross(right);
  Point centre;
  float radius;
  Frame(o, &centre, &radius);
  return {{centre.x + radius * static_cast<float>(p.dot(right)),
           centre.y - radius * static_cast<float>(p.dot(up))},
          p.dot(view)};
}

Rgb OrbitTimeColour(double s) { return Viridis().Map(0.1 + 0.8 * std::clamp(s, 0.0, 1.0)); }

Drawing DrawPoissonSphere(const std::shared_ptr<const Font>& font, const SpherePlotData& data,
                          const SpherePlotOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw RenderError(error);
  if (!(data.duration >= 0) || !std::isfinite(data.duration)) {
    throw RenderError("sphere plot: the orbit's time span must be finite and >= 0");
  }
  std::vector<Vec3> orbit;
  const std::size_t stride = std::max<std::size_t>(1, data.gamma.size() / kMaxSegments);
  for (std::size_t k = 0; k < data.gamma.size(); ++k) {
    const Vec3& g = data.gamma[k];
    if (!g.allFinite() || g.norm() == 0)
      throw RenderError("sphere plot: an orbit point is not finite");
    if (k % stride == 0 || k + 1 == data.gamma.size()) orbit.push_back(g.normalized());
  }
  const float size = static_cast<float>(options.size);
  const float tick_h = static_cast<float>(font->Layout("Ag", options.tick_pt).height());
  const float label_h = static_cast<float>(font->Layout("Ag", options.label_pt).height());
  const float bar_y = TitleSpace(options) + 0.95f * size;
  const float height = bar_y + 4.5f + 2.5f + 2 + tick_h + 1.5f + label_h + 4;
  Drawing d(size, height);
  d.FillRect({0, 0, size, height}, kWhite);
  Point centre;
  float radius;
  Frame(options, &centre, &radius);

  auto circle = [](int axis, double angle) {
    Vec3 p = Vec3::Zero();
    p[(axis + 1) % 3] = std::cos(angle);
    p[(axis + 2) % 3] = std::sin(angle);
    return p;
  };
  // Consecutive segments on one side become one polyline where they share a
  // colour (the body's circles), or stay single (the orbit's time colours).
  auto draw_path = [&](const std::vector<Vec3>& path, bool near, float width, auto colour_of) {
    for (std::size_t k = 0; k + 1 < path.size(); ++k) {
      const SphereProjection a = ProjectOnSphere(path[k], options);
      const SphereProjection b = ProjectOnSphere(path[k + 1], options);
      if ((a.depth + b.depth > 0) != near) continue;
      d.StrokeLine(a.pixel, b.pixel, width, colour_of(k));
    }
  };
  const auto time_colour = [&](std::size_t k, float alpha) {
    const double s = orbit.size() > 1 ? static_cast<double>(k) / (orbit.size() - 1) : 0.0;
    return Colour(OrbitTimeColour(s), alpha);
  };
  std::vector<std::vector<Vec3>> circles(3);
  for (int axis = 0; axis < 3; ++axis) {
    for (int k = 0; k <= 180; ++k)
      circles[axis].push_back(circle(axis, 2 * std::numbers::pi * k / 180));
  }
  // Far side first: faded orbit and circles, then the veil of the sphere.
  for (const auto& c : circles) {
    draw_path(c, false, 0.4f, [](std::size_t) { return Colour(0.5f, 0.5f, 0.5f, 0.5f); });
  }
  draw_path(orbit, false, 0.7f, [&](std::size_t k) { return time_colour(k, 0.45f); });
  d.FillCircle(centre, radius, {0.93f, 0.95f, 0.99f, 0.72f});
  d.StrokeCircle(centre, radius, 0.7f, kInk);
  // Near side on top.
  for (const auto& c : circles) {
    draw_path(c, true, 0.5f, [](std::size_t) { return Colour(0.35f, 0.35f, 0.35f, 0.8f); });
  }
  draw_path(orbit, true, 0.9f, [&](std::size_t k) { return time_colour(k, 1.0f); });

  // Staude axes: filled in front, hollow behind.
  for (const Vec3& e : data.staude_axes) {
    const SphereProjection p = ProjectOnSphere(e.normalized(), options);
    if (p.depth >= 0) {
      d.FillCircle(p.pixel, 2.8f, kWhite);
      d.FillCircle(p.pixel, 2.1f, kStaude);
    } else {
      d.StrokeCircle(p.pixel, 2.1f, 0.7f, Colour(kStaude.r, kStaude.g, kStaude.b, 0.8f));
    }
  }
  // Body axes e₁, e₂, e₃ with their labels just outside the tips.
  const char* names[] = {"e\u2081", "e\u2082", "e\u2083"};
  for (int axis = 0; axis < 3; ++axis) {
    Vec3 e = Vec3::Zero();
    e[axis] = 1;
    const SphereProjection tip = ProjectOnSphere(e, options);
    const SphereProjection out = ProjectOnSphere(1.16 * e, options);
    d.StrokeLine(centre, tip.pixel, 0.5f, Colour(0.2f, 0.2f, 0.2f, tip.depth >= 0 ? 0.9f : 0.35f));
    d.DrawText(font, names[axis], out.pixel,
               {.size = options.label_pt,
                .colour = kInk,
                .h_align = HAlign::kCenter,
                .v_align = VAlign::kMiddle});
  }
  double title_size = options.title_pt;
  while (title_size > 6 && font->MeasureWidth(data.title, title_size) > size - 8)
    title_size -= 0.25;
  d.DrawText(
      font, data.title, {size / 2, 4},
      {.size = title_size, .colour = kInk, .h_align = HAlign::kCenter, .v_align = VAlign::kTop});
  // Key, top left under the title: the far side and the Staude axes.
  const TextStyle key{.size = options.tick_pt, .colour = kInk, .v_align = VAlign::kMiddle};
  float key_y = TitleSpace(options) + 2;
  d.StrokeLine({6, key_y}, {16, key_y}, 0.7f, time_colour(orbit.size() / 2, 0.45f));
  d.DrawText(font, "far side (faded)", {19, key_y}, key);
  if (!data.staude_axes.empty()) {
    key_y += tick_h + 1;
    d.FillCircle({11, key_y}, 2.1f, kStaude);
    d.DrawText(font, "Staude axes (hollow: far side)", {19, key_y}, key);
  }
  // The time colour bar.
  const Rect bar{size * 0.2f, bar_y, size * 0.6f, 4.5f};
  constexpr int kSteps = 256;
  auto ramp = std::make_shared<Image>(kSteps, 1);
  for (int k = 0; k < kSteps; ++k) ramp->Set(k, 0, ToRgba8(OrbitTimeColour((k + 0.5) / kSteps)));
  d.DrawImage(ramp, bar);
  d.StrokeRect(bar, 0.4f, kInk);
  const double t_end = data.duration > 0 ? data.duration : 1;
  const std::vector<double> ticks = NiceTicks(0, t_end, 4);
  const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : t_end;
  for (double t : ticks) {
    const float x = bar.x + static_cast<float>(t / t_end) * bar.width;
    d.StrokeLine({x, bar.bottom()}, {x, bar.bottom() + 2.5f}, 0.5f, kInk);
    d.DrawText(font, FormatTick(t, step), {x, bar.bottom() + 4.5f},
               {.size = options.tick_pt,
                .colour = kInk,
                .h_align = HAlign::kCenter,
                .v_align = VAlign::kTop});
  }
  d.DrawText(font, "time t of \u0393(t)",
             {bar.x + bar.width / 2, bar.bottom() + 4.5f + tick_h + 1.5f},
             {.size = options.label_pt,
              .colour = kInk,
              .h_align = HAlign::kCenter,
              .v_align = VAlign::kTop});
  return d;
}

}  // namespace atlas
