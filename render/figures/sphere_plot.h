// The orbit plot: Γ(t) on the Poisson sphere |Γ| = 1, seen from outside
// with depth. The sphere is drawn in orthographic projection from a viewing
// direction given by azimuth and elevation; the part of the orbit on the far
// hemisphere is drawn first, faded, and veiled by the translucent sphere,
// the near part on top in colours running along time (viridis), read off a
// time colour bar under the sphere. The Staude axes of the body (the
// directions ±e on which Γ can rest in a permanent rotation) are marked,
// filled on the near side and hollow on the far side; the body axes e₁, e₂,
// e₃ are drawn and labelled. Sizes in points.
//
//   atlas::SpherePlotData data;
//   const atlas::Vec3 e(0, 0, 1);            // a Staude rotation's axis
//   data.gamma = {e, atlas::Vec3(0.6, 0, 0.8)};  // unit vectors Γ(t_k), t from 0 to T
//   data.duration = 200;                     // T
//   data.staude_axes = {e, -e};
//   data.title = "Γ(t), I = (2, 2, 1), μ = (1, 0, 0)";
//   atlas::Drawing d = atlas::DrawPoissonSphere(font, data);
//   atlas::WriteFigure("orbit.pdf", d);
#ifndef ATLAS_FIGURES_SPHERE_PLOT_H_
#define ATLAS_FIGURES_SPHERE_PLOT_H_

#include <memory>
#include <string>
#include <vector>

#include "core/model.h"
#include "draw/drawing.h"
#include "draw/font.h"

namespace atlas {

struct SpherePlotData {
  std::vector<Vec3> gamma{};        // the orbit, in time order, evenly spaced in t
  double duration = 0;              // its time span T (the colour bar runs 0…T)
  std::vector<Vec3> staude_axes{};  // points on the sphere to mark
  std::string title{};
};

struct SpherePlotOptions {
  double size = 252;          // width in points (3.5 in)
  double azimuth_deg = 35;    // of the viewing direction about e₃
  double elevation_deg = 25;  // above the e₁e₂ plane
  double title_pt = 8, label_pt = 7.5, tick_pt = 7;

  bool IsValid(std::string* error) const;
};

// Where a point of the sphere lands: position in points and whether it
// faces the viewer (depth > 0).
struct SphereProjection {
  Point pixel;
  double depth;  // in [−1, 1]; > 0 on the near hemisphere
};

SphereProjection ProjectOnSphere(const Vec3& point, const SpherePlotOptions& options);

// The colour of the orbit at the fraction s ∈ [0, 1] of its time span: the
// middle 80 % of viridis, away from its darkest and lightest ends.
Rgb OrbitTimeColour(double s);

// Throws RenderError for invalid options or an orbit with a non-finite point.
Drawing DrawPoissonSphere(const std::shared_ptr<const Font>& font, const SpherePlotData& data,
                          const SpherePlotOptions& options = {});

}  // namespace atlas

#endif  // ATLAS_FIGURES_SPHERE_PLOT_H_
