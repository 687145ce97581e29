#include "figures/integrable_overlays.h"

#include "core/integrable_cases.h"

namespace atlas {

std::string IntegrableCaseLabel(const std::string& name) {
  if (name == "spherical") return "spherical";
  if (name == "euler") return "Euler top: every body (\u03bc = 0)";
  if (name == "lagrange") return "Lagrange";
  if (name == "kovalevskaya") return "Kovalevskaya";
  // Its fourth integral holds on the orbits of area ⟨IΩ, Γ⟩ = 0 only.
  if (name == "goryachev_chaplygin") return "Goryachev\u2013Chaplygin (area 0)";
  return name;
}

std::vector<PlaneOverlay> IntegrableOverlays(double I1, const Vec3& mu) {
  std::vector<PlaneOverlay> overlays;
  for (const IntegrableLocus& locus : IntegrableLoci(I1, mu)) {
    PlaneOverlay o;
    o.name = locus.name;
    o.label = IntegrableCaseLabel(locus.name);
    switch (locus.kind) {
      case IntegrableLocus::Kind::kPoint:
        o.kind = PlaneOverlay::Kind::kPoint;
        o.x = locus.x;
        o.y = locus.y;
        break;
      case IntegrableLocus::Kind::kLine:
        o.kind = PlaneOverlay::Kind::kLine;
        o.a = locus.a;
        o.b = locus.b;
        o.c = locus.c;
        break;
      case IntegrableLocus::Kind::kPlane:
        o.kind = PlaneOverlay::Kind::kPlane;
        break;
    }
    overlays.push_back(o);
  }
  return overlays;
}

std::string IntegrableTopTitle(std::string_view regime) {
  if (regime == "kovalevskaya") return "Kovalevskaya top";
  if (regime == "lagrange") return "Lagrange top";
  if (regime == "goryachev_chaplygin") return "Goryachev\u2013Chaplygin top";
  if (regime == "euler") return "Euler top (\u03bc = 0)";
  if (regime == "spherical") return "spherical top";
  return std::string(regime);
}

}  // namespace atlas
