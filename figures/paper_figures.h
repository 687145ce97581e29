// The paper's Figure 1 and Table A7, regenerated with the facts of SPEC §2.
//
// Table A7 lists the curvature regimes with their *physical* K_geo
// coefficients (SPEC §1; for I1 = I2 the field is (1 − I3/I1)(ω2ω3, −ω1ω3, 0):
// ½ for Kovalevskaya, ¾ for Goryachev–Chaplygin — not the paper's
// normalised 1 and 2), the Milnor Ricci signature computed by
// ComputeMilnorCurvature at each regime's inertia, and when each regime is
// integrable. The paper's separate "(2,2,1)" row is the Kovalevskaya body
// itself (SPEC §2.1) and is merged into it.
//
// Figure 1 is the paper's schematic atlas drawn over a computed MLE layer:
// the Lagrange line, the spherical point, the dotted lines I₃ = I₁/2 and
// I₃ = I₁/4 (the paper labels them Kovalevskaya and Goryachev–Chaplygin;
// only their points on x = 1 are integrable, and those are marked), the
// non-physical region shaded, and the "generic anisotropic" region.
//
//   std::string markdown = atlas::TableA7Markdown();
//   atlas::RenderedPanel figure = atlas::RenderFigure1(*gl, font, &mle, "μ = (1, 0, 0)");
#ifndef ATLAS_FIGURES_PAPER_FIGURES_H_
#define ATLAS_FIGURES_PAPER_FIGURES_H_

#include <string>
#include <vector>

#include "core/model.h"
#include "figures/panel.h"

namespace atlas {

struct RegimeRow {
  std::string regime{};              // "Kovalevskaya = (2,2,1)"
  std::string pattern_text{};        // "I₁ = I₂ = 2I₃"
  std::string pattern_latex{};       // "$I_1=I_2=2I_3$"
  std::string ratios{};              // (I₂/I₁, I₃/I₁), e.g. "(1, 1/2)"
  Vec3 inertia = Vec3::Ones();                    // the representative body the numbers come from
  std::string kgeo_text{}, kgeo_latex{};
  std::string signature{};           // Milnor Ricci signature (from ComputeMilnorCurvature)
  std::string integrable{};          // when the heavy top of this regime is integrable
};

// The rows of Table A7, in the paper's order (generic anisotropic last).
std::vector<RegimeRow> TableA7();
std::string TableA7Markdown();
std::string TableA7Latex();  // a complete tabular environment

// c as "1/2", "3/4", "0", "−1/3": the simplest fraction within 1e-12 with a
// denominator up to 64, else "%.6g".
std::string FormatFraction(double c);

// Figure 1 over `mle` (null: the schematic alone, without a colour bar).
// `mu_text` names the μ of the MLE layer in the title.
RenderedPanel RenderFigure1(OffscreenContext& context, const Font& font, const ScalarField* mle,
                            const std::string& mu_text, const PanelOptions& options = {});

}  // namespace atlas

#endif  // ATLAS_FIGURES_PAPER_FIGURES_H_
