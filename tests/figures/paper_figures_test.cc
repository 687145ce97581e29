#include "figures/paper_figures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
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

TEST(Figure1, TheDottedLinesAreDrawnUnderTheMarkersTheyPassThrough) {
  // I₃ = I₁/2 passes through Kovalevskaya's (1, ½), I₃ = I₁/4 through
  // Goryachev–Chaplygin's (1, ¼): every stroke of a dotted line comes before
  // the first fill of a marker on it, so the opaque marker covers the line.
  const auto font = std::make_shared<const Font>();
  const ScalarField mle = ScalarField::Filled(30, 20, {0.05, 3.0}, {0.05, 2.0}, 0.05);
  const PanelFigure figure = DrawFigure1(font, &mle, 1.0, Vec3(1, 0, 0));
  const PanelLayout& l = figure.layout;
  for (double y : {0.5, 0.25}) {
    const Point at = l.DataToPoint(1, y);
    std::size_t last_line = 0, first_marker = 0;
    int lines = 0;
    const auto& commands = figure.drawing.commands();
    for (std::size_t k = 0; k < commands.size(); ++k) {
      if (const auto* s = std::get_if<StrokeCommand>(&commands[k])) {
        // The guide: horizontal at the point's height, the plot's full width.
        if (s->points.size() == 2 && s->points[0].y == at.y && s->points[1].y == at.y &&
            s->points[0].x == l.plot.x && s->points[1].x == l.plot.right()) {
          last_line = k;
          ++lines;
        }
      } else if (const auto* f = std::get_if<FillPolygonCommand>(&commands[k])) {
        bool near = true;  // a marker's polygon: every corner within 5 pt of the point
        for (const Point& p : f->corners) near = near && std::hypot(p.x - at.x, p.y - at.y) < 5;
        if (near && first_marker == 0) first_marker = k;
      }
    }
    EXPECT_EQ(lines, 2) << y;  // the light line and the dark dots over it
    ASSERT_GT(first_marker, 0u) << y;
    EXPECT_LT(last_line, first_marker) << y;
  }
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
