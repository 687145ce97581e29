// The atlas figure's layout at the widths and column counts a user asks
// for, checked from the boxes the layout placed (AtlasFigure::texts, each
// panel's PanelLayout::texts), not from pixels: nothing is rasterised.
#include <gtest/gtest.h>

#include <cstdlib>
#include <regex>
#include <string>
#include <vector>

#include "draw/render_error.h"
#include "figures/atlas_figure.h"
#include "tests/figures/atlas_test_result.h"
#include "tests/figures/drawing_texts.h"

namespace atlas {
namespace {

namespace fs = std::filesystem;

// Every text inside the page and clear of every other; `where` names the
// figure in a failure.
void ExpectTextsClear(const std::vector<PlacedText>& texts, double width, double height,
                      const std::string& where) {
  const Rect page{0, 0, static_cast<float>(width), static_cast<float>(height)};
  for (std::size_t k = 0; k < texts.size(); ++k) {
    EXPECT_TRUE(page.Encloses(texts[k].box)) << where << ": '" << texts[k].text << "' leaves it";
    for (std::size_t m = 0; m < k; ++m) {
      EXPECT_FALSE(texts[k].box.Intersects(texts[m].box))
          << where << ": '" << texts[k].text << "' overlaps '" << texts[m].text << "'";
    }
  }
}

class AtlasLayout : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const fs::path dir = testing::FreshDirectory("layout");
    testing::WriteResult(dir, /*balance=*/true);  // all six default layers
    data_ = new std::vector<AtlasPanelData>(ReadAtlasResult(dir));
    subtitle_ = new std::string(AtlasFigureOptionsFromResult(dir).subtitle);
    font_ = new std::shared_ptr<const Font>(std::make_shared<const Font>());
    fs::remove_all(dir);
  }
  static void TearDownTestSuite() {
    delete data_;
    delete subtitle_;
    delete font_;
  }
  static AtlasFigure Compose(double inches, int columns) {
    AtlasFigureOptions options;
    options.width_pt = inches * 72;
    options.columns = columns;
    options.subtitle = *subtitle_;
    return ComposeAtlasFigure(*data_, options, *font_);
  }
  static std::vector<AtlasPanelData>* data_;
  static std::string* subtitle_;
  static std::shared_ptr<const Font>* font_;
};
std::vector<AtlasPanelData>* AtlasLayout::data_ = nullptr;
std::string* AtlasLayout::subtitle_ = nullptr;
std::shared_ptr<const Font>* AtlasLayout::font_ = nullptr;

TEST_F(AtlasLayout, EveryWidthTakesOneOrTwoColumnsThreeFrom5InAndFourFrom7In) {
  // A panel needs about 100 pt for its text at the fixed sizes (titles 8 pt
  // in two lines, colour-bar labels 7 pt): a column of 3.3 in / 3 or 5 in / 4
  // (76.5, 88 pt after the 4 pt margins) is too narrow, 5 in / 3 and
  // 7 in / 4 (117.3, 124 pt) are not.
  for (double inches : {3.3, 5.0, 7.0, 10.0}) {
    for (int columns = 1; columns <= 4; ++columns) {
      const std::string where =
          std::to_string(columns) + " columns at " + FormatInches(inches * 72);
      const bool fits = columns <= 2 || (columns == 3 && inches >= 5) || inches >= 7;
      if (!fits) {
        try {
          Compose(inches, columns);
          ADD_FAILURE() << where << ": drawn, but too narrow";
        } catch (const RenderError& e) {
          // One line, naming the narrowest width (to 0.1 in) that fits.
          const std::string message = e.what();
          const std::regex rule("render\\.width = ([0-9.]+) in is too narrow for " +
                                std::to_string(columns) +
                                " columns: at least ([0-9]+\\.?[0-9]?) in");
          std::smatch m;
          ASSERT_TRUE(std::regex_match(message, m, rule)) << message;
          EXPECT_EQ(m[1].str(), inches == 3.3 ? "3.3" : "5");  // no six decimals
          const double least = std::strtod(m[2].str().c_str(), nullptr);
          EXPECT_NO_THROW(Compose(least, columns)) << message;
          EXPECT_THROW(Compose(least - 0.1, columns), RenderError) << message;
        }
        continue;
      }
      const AtlasFigure figure = Compose(inches, columns);
      // 5 layers × 2 μ, the scalar curvature (the same for every μ) once.
      ASSERT_EQ(figure.panels.size(), 11u) << where;
      EXPECT_DOUBLE_EQ(figure.drawing.width(), inches * 72) << where;
      // Every text the drawing holds was recorded with its box.
      EXPECT_EQ(figure.texts.size(), testing::TextsOf(figure.drawing).size()) << where;
      ExpectTextsClear(figure.texts, figure.drawing.width(), figure.drawing.height(), where);
      for (const PlacedText& t : figure.texts) {
        // Nothing shrunk: the figure's title 9 pt, the panels' 8, the rest 7 or 7.5.
        EXPECT_GE(t.size, 7.0) << where << ": " << t.text;
      }
      // Each panel's own file, with its legend, holds its text too.
      for (const AtlasPanelFigure& p : figure.panels) {
        const PanelLayout& l = p.figure.layout;
        ExpectTextsClear(l.texts, l.width, l.height, where + ", " + p.layer);
      }
    }
  }
}

TEST_F(AtlasLayout, LongTitlesWrapAtTheirSizeAndTheirRowLinesUp) {
  // At 3.5 in in 2 columns (117 pt a panel) "(a) Largest Lyapunov exponent,
  // μ = (1, 0, 0)" (178 pt at 8 pt) takes two lines, still at 8 pt, and
  // (b)'s shorter title sits on its plot, which is level with (a)'s.
  const AtlasFigure figure = Compose(3.5, 2);
  int title_lines = 0;
  for (const PlacedText& t : figure.panels[0].figure.layout.texts) {
    if (t.size == 8) ++title_lines;
  }
  EXPECT_EQ(title_lines, 2);
  EXPECT_TRUE(
      testing::HasLines(figure.drawing, "(a) Largest Lyapunov exponent, \u03bc = (1, 0, 0)"));
  EXPECT_TRUE(testing::HasLines(figure.drawing, "(b) Chaotic fraction, \u03bc = (1, 0, 0)"));
  // In the grid, the two panels of row 1 have their plots at one height.
  EXPECT_EQ(figure.panels[0].at.y, figure.panels[1].at.y);
  EXPECT_EQ(figure.panels[0].in_grid.layout.plot.y, figure.panels[1].in_grid.layout.plot.y);
}

TEST_F(AtlasLayout, TheSubtitleWrapsAtItsSizeWhereTheFigureIsNarrow) {
  // "h = 1.5, T = 200, 16 samples per cell, lie_poisson4 (dt = 0.02)" is
  // 235 pt at 7.5 pt: one line in the 496 pt of 7 in, two in the
  // 229.6 pt of 3.3 in, broken at a space outside its parentheses.
  auto lines = [](const AtlasFigure& figure) {
    std::vector<std::string> subtitle;
    for (const PlacedText& t : figure.texts) {
      if (t.size == 7.5 && t.box.y < figure.panels.front().at.y) subtitle.push_back(t.text);
    }
    return subtitle;
  };
  EXPECT_EQ(lines(Compose(7, 3)), std::vector<std::string>{*subtitle_});
  const AtlasFigure narrow = Compose(3.3, 1);
  const std::vector<std::string> two = lines(narrow);
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[0] + " " + two[1], *subtitle_);
  EXPECT_TRUE(testing::HasLines(narrow.drawing, *subtitle_));
}

}  // namespace
}  // namespace atlas
