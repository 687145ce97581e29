#include "figures/paper_figures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <stdexcept>

#include "draw/render_error.h"

namespace atlas {
namespace {

const RegimeRow& Row(const std::vector<RegimeRow>& rows, const std::string& name) {
  for (const RegimeRow& r : rows) {
    if (r.regime == name) return r;
  }
  throw std::runtime_error("no row " + name);
}

TEST(TableA7, PhysicalKGeoCoefficients) {
  const std::vector<RegimeRow> rows = TableA7();
  ASSERT_EQ(rows.size(), 5u);  // the paper's five rows, (2,2,1) merged into Kovalevskaya, + generic
  // (1 − I3/I1) with I3/I1 = ½ and ¼ (docs/model.md, Curvature form): ½ and ¾, not the paper's
  // normalised 1 and 2.
  EXPECT_EQ(Row(rows, "Kovalevskaya = (2,2,1)").kgeo_text.rfind("1/2\u00b7", 0), 0u);
  EXPECT_EQ(Row(rows, "Goryachev\u2013Chaplygin").kgeo_text.rfind("3/4\u00b7", 0), 0u);
  EXPECT_EQ(Row(rows, "Spherical").kgeo_text.rfind("0 ", 0), 0u);
  EXPECT_EQ(Row(rows, "Kovalevskaya = (2,2,1)").ratios, "(1, 1/2)");
  EXPECT_EQ(Row(rows, "Goryachev\u2013Chaplygin").ratios, "(1, 1/4)");
}

TEST(TableA7, MilnorSignatures) {
  const std::vector<RegimeRow> rows = TableA7();
  // All three special bodies obey the triangle inequality: (+,+,+).
  EXPECT_EQ(Row(rows, "Spherical").signature, "(+,+,+)");
  EXPECT_EQ(Row(rows, "Kovalevskaya = (2,2,1)").signature, "(+,+,+)");
  EXPECT_EQ(Row(rows, "Goryachev\u2013Chaplygin").signature, "(+,+,+)");
  // Along the Lagrange family the signature changes at I3 = 2I1 (= I1 + I2).
  const std::string lagrange = Row(rows, "Lagrange").signature;
  EXPECT_NE(lagrange.find("(+,+,+) for"), std::string::npos) << lagrange;
  EXPECT_NE(lagrange.find("(+,0,0) at"), std::string::npos) << lagrange;
  EXPECT_NE(lagrange.find("(+,-,-) for"), std::string::npos) << lagrange;
}

TEST(TableA7, MarkdownAndLatexHoldEveryRow) {
  const std::string md = TableA7Markdown();
  const std::string tex = TableA7Latex();
  for (const RegimeRow& r : TableA7())
    EXPECT_NE(md.find("| " + r.regime + " |"), std::string::npos);
  EXPECT_EQ(tex.rfind("\\begin{tabular}{llllll}", 0), 0u);
  EXPECT_NE(tex.find("\\tfrac{1}{2}"), std::string::npos);
  EXPECT_NE(tex.find("\\tfrac{3}{4}"), std::string::npos);
  EXPECT_NE(tex.find("\\end{tabular}"), std::string::npos);
  // Five data rows and the header, each ending in \\.
  std::size_t rows = 0;
  for (std::size_t at = tex.find("\\\\"); at != std::string::npos; at = tex.find("\\\\", at + 2))
    ++rows;
  EXPECT_EQ(rows, 6u);
  // No raw Unicode minus or Greek left for LaTeX to choke on.
  EXPECT_EQ(tex.find("\u2212"), std::string::npos);
  EXPECT_EQ(tex.find("\u03bc"), std::string::npos);
  EXPECT_EQ(tex.find("\u03c9"), std::string::npos);
  EXPECT_EQ(tex.find("\u00a7"), std::string::npos);
}

TEST(FormatFraction, SimplestFractions) {
  EXPECT_EQ(FormatFraction(0.5), "1/2");
  EXPECT_EQ(FormatFraction(0.75), "3/4");
  EXPECT_EQ(FormatFraction(-1.0 / 3.0), "\u22121/3");
  EXPECT_EQ(FormatFraction(2.0), "2");
  EXPECT_EQ(FormatFraction(0.0), "0");
}

TEST(Figure1, MarksTheIntegrableLociOfItsMuAndLabelsThePapersLinesForWhatTheyAre) {
  const auto font = std::make_shared<const Font>();
  const ScalarField mle = ScalarField::Filled(30, 20, {0.05, 3.0}, {0.05, 2.0}, 0.05);
  const PanelFigure figure = DrawFigure1(font, &mle, 1.0, Vec3(1, 0, 0));
  std::vector<std::string> labels;
  for (const PlacedText& t : figure.layout.overlay_labels) labels.push_back(t.text);
  // The paper's dotted lines, labelled as the ratios they are, and its region.
  EXPECT_EQ(labels, (std::vector<std::string>{"I\u2083 = I\u2081/2", "I\u2083 = I\u2081/4",
                                              "generic anisotropic"}));
  // The integrable loci of μ = e1 in the plot: the Lagrange line y = x and
  // five points; Kovalevskaya at (1, ½) and (½, 1), not on the whole line y = ½.
  std::multiset<std::string> drawn;
  for (const DrawnOverlay& d : figure.layout.overlays) drawn.insert(d.overlay.name);
  EXPECT_EQ(drawn,
            (std::multiset<std::string>{"lagrange", "spherical", "kovalevskaya", "kovalevskaya",
                                        "goryachev_chaplygin", "goryachev_chaplygin"}));
  EXPECT_FALSE(figure.layout.colourbar.width == 0);  // an MLE layer has its colour bar
  // Without a layer: the schematic alone, no colour bar.
  const PanelFigure schematic = DrawFigure1(font, nullptr, 1.0, Vec3(1, 0, 0));
  EXPECT_EQ(schematic.layout.colourbar.width, 0);
  EXPECT_EQ(schematic.layout.overlay_labels.size(), 3u);
}

TEST(Figure1, RegenerateRefusesAResultWithoutCsvBeforeWritingAnything) {
  Figure1Options options;
  options.out_dir = std::filesystem::temp_directory_path() / "atlas-figure1-none";
  std::filesystem::remove_all(options.out_dir);
  options.from = "/nonexistent/result";
  EXPECT_THROW(RegenerateFigure1(options), RenderError);
  EXPECT_FALSE(std::filesystem::exists(options.out_dir));
}

}  // namespace
}  // namespace atlas
