#include "figures/sphere_plot.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "draw/colormap.h"
#include "draw/render_error.h"

namespace atlas {
namespace {

constexpr float kTitleSpace = 44;  // pixels above the sphere for the title
const Colour kInk{0.08f, 0.08f, 0.08f, 1};

// The sphere's centre and radius in pixels.
void Frame(const SpherePlotOptions& o, Point* centre, float* radius) {
  const float size = static_cast<float>(o.size);
  *radius = 0.40f * (size - kTitleSpace);
  *centre = {size / 2, kTitleSpace + (size - kTitleSpace) / 2};
}

}  // namespace

bool SpherePlotOptions::IsValid(std::string* error) const {
  if (size < 200 || size > 4096) {
    *error = "sphere plot: size must lie in 200…4096 pixels";
    return false;
  }
  if (!std::isfinite(azimuth_deg) || !std::isfinite(elevation_deg) || std::abs(elevation_deg) > 90) {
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

Image RenderPoissonSphere(OffscreenContext& context, const Font& font, const SpherePlotData& data,
                          const SpherePlotOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw RenderError(error);
  std::vector<Vec3> orbit;
  for (const Vec3& g : data.gamma) {
    if (!g.allFinite() || g.norm() == 0) throw RenderError("sphere plot: an orbit point is not finite");
    orbit.push_back(g.normalized());
  }
  Canvas canvas(context, options.size, options.size, options.samples);
  canvas.Clear(kWhite);
  Point centre;
  float radius;
  Frame(options, &centre, &radius);

  // Great circles of the body frame, sampled finely.
  auto circle = [](int axis, double angle) {
    Vec3 p = Vec3::Zero();
    p[(axis + 1) % 3] = std::cos(angle);
    p[(axis + 2) % 3] = std::sin(angle);
    return p;
  };
  auto draw_path = [&](const std::vector<Vec3>& path, bool near, float width,
                       auto colour_of) {
    for (std::size_t k = 0; k + 1 < path.size(); ++k) {
      const SphereProjection a = ProjectOnSphere(path[k], options);
      const SphereProjection b = ProjectOnSphere(path[k + 1], options);
      if ((a.depth + b.depth > 0) != near) continue;
      canvas.StrokeLine(a.pixel, b.pixel, width, colour_of(k));
    }
  };
  const Colormap& map = Viridis();
  const auto time_colour = [&](std::size_t k, float alpha) {
    const double t = orbit.size() > 1 ? static_cast<double>(k) / (orbit.size() - 1) : 0.0;
    return Colour(map.Map(0.1 + 0.8 * t), alpha);  // away from the darkest and lightest ends
  };
  std::vector<std::vector<Vec3>> circles(3);
  for (int axis = 0; axis < 3; ++axis) {
    for (int k = 0; k <= 180; ++k) circles[axis].push_back(circle(axis, 2 * std::numbers::pi * k / 180));
  }

  // Far side first: faded orbit and circles, then the veil of the sphere.
  for (const auto& c : circles) draw_path(c, false, 1.0f, [](std::size_t) { return Colour(0.5f, 0.5f, 0.5f, 0.5f); });
  draw_path(orbit, false, 1.6f, [&](std::size_t k) { return time_colour(k, 0.45f); });
  canvas.FillCircle(centre, radius, {0.93f, 0.95f, 0.99f, 0.72f});
  canvas.StrokeCircle(centre, radius, 1.5f, kInk);
  // Near side on top.
  for (const auto& c : circles) draw_path(c, true, 1.2f, [](std::size_t) { return Colour(0.35f, 0.35f, 0.35f, 0.8f); });
  draw_path(orbit, true, 2.2f, [&](std::size_t k) { return time_colour(k, 1.0f); });

  // Staude axes: filled in front, hollow behind.
  for (const Vec3& e : data.staude_axes) {
    const SphereProjection p = ProjectOnSphere(e.normalized(), options);
    if (p.depth >= 0) {
      canvas.FillCircle(p.pixel, 6.5f, kWhite);
      canvas.FillCircle(p.pixel, 5.0f, {0.86f, 0.08f, 0.24f, 1});
    } else {
      canvas.StrokeCircle(p.pixel, 5.0f, 1.8f, {0.86f, 0.08f, 0.24f, 0.8f});
    }
  }
  // Body axes e₁, e₂, e₃ with their labels just outside the tips.
  const char* names[] = {"e\u2081", "e\u2082", "e\u2083"};
  for (int axis = 0; axis < 3; ++axis) {
    Vec3 e = Vec3::Zero();
    e[axis] = 1;
    const SphereProjection tip = ProjectOnSphere(e, options);
    const SphereProjection out = ProjectOnSphere(1.18 * e, options);
    canvas.StrokeLine(centre, tip.pixel, 1.2f, Colour(0.2f, 0.2f, 0.2f, tip.depth >= 0 ? 0.9f : 0.35f));
    canvas.DrawText(font, names[axis], out.pixel,
                    {.pixel_size = options.label_px, .colour = kInk, .h_align = HAlign::kCenter,
                     .v_align = VAlign::kMiddle});
  }
  const int title_px = [&] {
    int px = options.title_px;
    while (px > 8 && font.MeasureWidth(data.title, px) > options.size - 20) --px;
    return px;
  }();
  canvas.DrawText(font, data.title, {options.size / 2.0f, 10},
                  {.pixel_size = title_px, .colour = kInk, .h_align = HAlign::kCenter,
                   .v_align = VAlign::kTop});
  // Legend in the bottom-left corner.
  const float y = static_cast<float>(options.size) - 14;
  canvas.FillRect({14, y - 12, 22, 4}, time_colour(0, 1));
  canvas.FillRect({36, y - 12, 22, 4}, time_colour(orbit.size(), 1));
  canvas.DrawText(font, "\u0393(t), early \u2192 late; faded: far side", {66, y - 10},
                  {.pixel_size = options.label_px - 2, .colour = kInk, .v_align = VAlign::kMiddle});
  if (!data.staude_axes.empty()) {
    const float ly = y - 34;
    canvas.FillCircle({36, ly}, 5.0f, {0.86f, 0.08f, 0.24f, 1});
    canvas.DrawText(font, "Staude axes (hollow: far side)", {66, ly},
                    {.pixel_size = options.label_px - 2, .colour = kInk, .v_align = VAlign::kMiddle});
  }
  return canvas.ReadImage();
}

}  // namespace atlas
