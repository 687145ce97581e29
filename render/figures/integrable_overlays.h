// The overlays of an atlas panel: the integrable loci of its body family
// I = I1·(1, x, y) with its μ, exactly as core/integrable_cases.h's
// IntegrableLoci returns them (in every assignment of the body axes), named
// for the legend. The figures draw these and nothing else as integrable.
//
//   std::vector<atlas::PlaneOverlay> o = atlas::IntegrableOverlays(1.0, atlas::Vec3(1, 0, 0));
//   // lagrange: line y = x; kovalevskaya: (1, ½), (½, 1); goryachev_chaplygin: (1, ¼), (¼, 1);
//   // spherical: (1, 1)
#ifndef ATLAS_FIGURES_INTEGRABLE_OVERLAYS_H_
#define ATLAS_FIGURES_INTEGRABLE_OVERLAYS_H_

#include <string>
#include <string_view>
#include <vector>

#include "core/model.h"
#include "figures/panel.h"

namespace atlas {

std::vector<PlaneOverlay> IntegrableOverlays(double I1, const Vec3& mu);

// The legend's name of a case ("Goryachev–Chaplygin (area 0)").
std::string IntegrableCaseLabel(const std::string& name);

// The name of a body's top in a figure's title, by its regime
// (core/invariants.h Regime): "Kovalevskaya top", "Lagrange top", …, "Euler
// top (μ = 0)"; any other regime ("generic") as it is.
std::string IntegrableTopTitle(std::string_view regime);

}  // namespace atlas

#endif  // ATLAS_FIGURES_INTEGRABLE_OVERLAYS_H_
