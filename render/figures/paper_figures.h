// The paper's Figure 1 and Table A7, regenerated with the facts the paper
// gets wrong put right.
//
// Table A7 lists the curvature regimes with their *physical* K_geo
// coefficients (for I1 = I2 the field is (1 − I3/I1)(ω2ω3, −ω1ω3, 0):
// ½ for Kovalevskaya, ¾ for Goryachev–Chaplygin — not the paper's
// normalised 1 and 2), the Milnor Ricci signature computed by
// ComputeMilnorCurvature at each regime's inertia, and when each regime is
// integrable. The paper's separate "(2,2,1)" row is the Kovalevskaya body
// itself (I1:I2:I3 = 2:2:1) and is merged into it.
//
// Figure 1 is the paper's schematic atlas drawn over a computed MLE layer:
// the integrable loci of its μ from core/integrable_cases.h (for μ = e₁ the
// Lagrange line y = x, Kovalevskaya (1, ½) and (½, 1), Goryachev–Chaplygin
// (1, ¼) and (¼, 1), the spherical point), the paper's dotted lines y = ½
// and y = ¼ labelled for what they are (I₃ = I₁/2, I₃ = I₁/4: the paper
// calls them Kovalevskaya and Goryachev–Chaplygin, but only their points on
// x = 1 are integrable, and those are marked), the non-physical region
// shaded, and the "generic anisotropic" region.
//
//   std::string markdown = atlas::TableA7Markdown();
//   atlas::Figure1Options options{.out_dir = "out/figures", .from = "out/figure1_sweep"};
//   atlas::Figure1Result figure = atlas::RegenerateFigure1(options);
#ifndef ATLAS_FIGURES_PAPER_FIGURES_H_
#define ATLAS_FIGURES_PAPER_FIGURES_H_

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/model.h"
#include "draw/figure_file.h"
#include "draw/png_io.h"
#include "figures/panel.h"

namespace atlas {

struct RegimeRow {
  std::string regime{};         // "Kovalevskaya = (2,2,1)"
  std::string pattern_text{};   // "I₁ = I₂ = 2I₃"
  std::string pattern_latex{};  // "$I_1=I_2=2I_3$"
  std::string ratios{};         // (I₂/I₁, I₃/I₁), e.g. "(1, 1/2)"
  Vec3 inertia = Vec3::Ones();  // the representative body the numbers come from
  std::string kgeo_text{}, kgeo_latex{};
  std::string signature{};   // Milnor Ricci signature (from ComputeMilnorCurvature)
  std::string integrable{};  // when the heavy top of this regime is integrable
};

// The rows of Table A7, in the paper's order (generic anisotropic last).
std::vector<RegimeRow> TableA7();
std::string TableA7Markdown();
std::string TableA7Latex();  // a complete tabular environment

// c as "1/2", "3/4", "0", "−1/3": the simplest fraction within 1e-12 with a
// denominator up to 64, else "%.6g".
std::string FormatFraction(double c);

// Writes DIR/table_a7.md and DIR/table_a7.tex (atomically).
void WriteTableA7(const std::filesystem::path& dir);

// Figure 1 over `mle` (null: the schematic alone) of the bodies I1·(1, x, y)
// with moment arm `mu`, `width_pt` wide.
PanelFigure DrawFigure1(const std::shared_ptr<const Font>& font, const ScalarField* mle, double I1,
                        const Vec3& mu, double width_pt = 252);

struct Figure1Options {
  std::filesystem::path out_dir = "out/figures";  // figure1.<format>
  // The finished result whose first μ panel's MLE layer to draw: any
  // atlas, or the sweep of Figure1SweepConfig, which `atlas figures` runs.
  std::filesystem::path from;
  double width_pt = 252;  // 3.5 in: one column
  double dpi = 300;
  std::vector<FigureFormat> formats{FigureFormat::kPng, FigureFormat::kPdf, FigureFormat::kSvg};
  std::vector<PngText> metadata;  // Software, …; the result's config digest is added
};

struct Figure1Result {
  PanelFigure figure;
  std::filesystem::path source;  // the result directory drawn from
  Vec3 mu = Vec3::Zero();
  std::vector<std::filesystem::path> written;
};

// The config (TOML) of the small sweep Figure 1 is drawn over by default:
// μ = e₁, 36 × 24 cells, 3 samples of T = 60, about 15 s of CPU.
std::string_view Figure1SweepConfig();

// Throws RenderError (a result without atlas.csv or MLE layer, a file that
// cannot be written).
Figure1Result RegenerateFigure1(const Figure1Options& options);

}  // namespace atlas

#endif  // ATLAS_FIGURES_PAPER_FIGURES_H_
