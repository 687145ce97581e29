// Orbits of Γ on the Poisson sphere |Γ| = 1, seen from outside with depth:
// the sphere is drawn in orthographic projection from a viewing direction
// given by azimuth and elevation; the part of the orbit on the far
// hemisphere is drawn first, faded, and veiled by the translucent sphere,
// the near part on top in colours running along time (viridis). The Staude
// axes of the body (the directions ±e on which Γ can rest, SPEC §2.2) are
// marked as points, filled on the near side and hollow on the far side; the
// body axes e₁, e₂, e₃ are drawn and labelled.
//
//   atlas::SpherePlotData data;
//   data.gamma = trajectory;                 // unit vectors Γ(t_k)
//   data.staude_axes = {e, -e};
//   data.title = "Γ(t), I = (2, 2, 1), μ = (1, 0, 0)";
//   atlas::Image image = atlas::RenderPoissonSphere(*gl, font, data);
#ifndef ATLAS_FIGURES_SPHERE_PLOT_H_
#define ATLAS_FIGURES_SPHERE_PLOT_H_

#include <string>
#include <vector>

#include "core/model.h"
#include "draw/canvas.h"

namespace atlas {

struct SpherePlotData {
  std::vector<Vec3> gamma;        // the orbit, in time order (normalised when drawn)
  std::vector<Vec3> staude_axes;  // points on the sphere to mark
  std::string title;
};

struct SpherePlotOptions {
  int size = 640;               // the image is size × size pixels
  double azimuth_deg = 35;      // of the viewing direction about e₃
  double elevation_deg = 25;    // above the e₁e₂ plane
  int title_px = 20, label_px = 16;
  int samples = 4;

  bool IsValid(std::string* error) const;
};

// Where a point of the sphere lands: pixel position and whether it faces
// the viewer (depth > 0).
struct SphereProjection {
  Point pixel;
  double depth;  // in [−1, 1]; > 0 on the near hemisphere
};

SphereProjection ProjectOnSphere(const Vec3& point, const SpherePlotOptions& options);

// Throws RenderError for invalid options or an orbit with a non-finite point.
Image RenderPoissonSphere(OffscreenContext& context, const Font& font, const SpherePlotData& data,
                          const SpherePlotOptions& options = {});

}  // namespace atlas

#endif  // ATLAS_FIGURES_SPHERE_PLOT_H_
