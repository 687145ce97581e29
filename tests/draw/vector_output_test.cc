#include "draw/vector_output.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "draw/figure_file.h"
#include "draw/raster.h"
#include "draw/render_error.h"
#include "tests/draw/page_compare.h"

namespace atlas {
namespace {

namespace fs = std::filesystem;

// The test process's scratch directory, removed when the process ends.
fs::path Scratch(const std::string& name) {
  struct Dir {
    Dir() { fs::create_directories(path); }
    ~Dir() {
      std::error_code ignored;
      fs::remove_all(path, ignored);
    }
    fs::path path = fs::temp_directory_path() / ("atlas-vector-" + std::to_string(::getpid()));
  };
  static const Dir dir;
  return dir.path / name;
}

std::string Slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A page with every kind of primitive a figure uses: a heat map (image),
// washed and hatched polygons, dashed lines, circles, markers, horizontal
// and vertical text with Greek letters, subscripts and a minus sign.
Drawing TestPage(const std::shared_ptr<const Font>& font) {
  Drawing d(200, 140);
  d.FillRect({0, 0, 200, 140}, kWhite);
  auto cells = std::make_shared<Image>(4, 3);
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 4; ++x) cells->Set(x, y, ToRgba8(Viridis().Map((x + 4 * y) / 11.0)));
  }
  d.DrawImage(cells, {30, 20, 120, 72});  // 30 × 24 pt cells
  const Point wash[] = {{30, 92}, {90, 92}, {30, 52}};
  d.FillConvexPolygon(wash, {1, 1, 1, 0.6f});
  for (float c = 60; c < 150; c += 4)
    d.StrokeLine({c - 40, 92}, {c, 52}, 0.35f, {0.2f, 0.2f, 0.2f, 0.6f});
  const float dash[] = {3, 1.6f};
  d.StrokeLine({30, 56}, {150, 56}, 0.9f, kBlack, dash);
  d.StrokeRect({30, 20, 120, 72}, 0.5f, kBlack);
  d.FillCircle({120, 40}, 3, kWhite);
  d.FillCircle({120, 40}, 2.2f, kBlack);
  d.StrokeCircle({100, 40}, 4, 0.6f, {0.86f, 0.08f, 0.24f, 1});
  d.DrawText(font, "I\u2082/I\u2081 = \u22120.5, \u27e8\u03bb\u27e9", {90, 104},
             {.size = 8, .h_align = HAlign::kCenter, .v_align = VAlign::kTop});
  d.DrawText(font, "I\u2083/I\u2081", {6, 56},
             {.size = 7.5, .h_align = HAlign::kCenter, .v_align = VAlign::kTop, .vertical = true});
  d.DrawText(font, "Kovalevskaya (1, \u00bd)", {124, 36}, {.size = 7, .v_align = VAlign::kBottom});
  return d;
}

void ExpectSameAsPng(const Image& png, const Image& page, const std::string& what) {
  const testing::PageDifference d = testing::ComparePages(png, page);
  ASSERT_TRUE(d.same_size) << what << ": " << page.width() << "×" << page.height() << " vs "
                           << png.width() << "×" << png.height();
  // Tolerances and their reasons: tests/draw/page_compare.h.
  EXPECT_TRUE(testing::WithinPageTolerance(d)) << what;
  std::printf("%s vs PNG: mean |d| %.3f, %.4f of pixels off by > 64, worst 8x8 block %.1f\n",
              what.c_str(), d.mean_abs, d.fraction_over, d.worst_block);
}

class VectorOutputTest : public ::testing::Test {
 protected:
  std::shared_ptr<const Font> font_ = std::make_shared<const Font>();
  std::unique_ptr<OffscreenContext> gl_ = CreateOffscreenContext();
};

TEST_F(VectorOutputTest, PdfAndSvgPagesMatchThePng) {
  const Drawing page = TestPage(font_);
  const Image png = RasterizeDrawing(*gl_, page, 150);
  WritePdf(Scratch("page.pdf"), page);
  WriteSvg(Scratch("page.svg"), page);
  const Image pdf = testing::RasterisePage(Scratch("page.pdf"), 150);
  const Image svg = testing::RasterisePage(Scratch("page.svg"), 150);
  ExpectSameAsPng(png, pdf, "PDF (pdftoppm)");
  ExpectSameAsPng(png, svg, "SVG (rsvg-convert)");
  // The heat map's cells are images drawn sharp in all three: a point 8 pt
  // right of and 6 pt below each cell's corner (clear of the lines, markers
  // and text drawn over it) has its colour to within a byte (8-bit colour
  // conversion). Row 2 lies under the hatching.
  for (int y = 0; y < 2; ++y) {
    for (int x = 0; x < 4; ++x) {
      const int px = static_cast<int>((30 + 30 * x + 8) * 150 / 72.0);
      const int py = static_cast<int>((20 + 24 * y + 6) * 150 / 72.0);
      for (const Image* image : {&png, &pdf, &svg}) {
        const Rgba8 got = image->At(px, py), want = ToRgba8(Viridis().Map((x + 4 * y) / 11.0));
        EXPECT_LE(std::abs(got.r - want.r), 1) << x << "," << y;
        EXPECT_LE(std::abs(got.g - want.g), 1) << x << "," << y;
        EXPECT_LE(std::abs(got.b - want.b), 1) << x << "," << y;
      }
    }
  }
}

TEST_F(VectorOutputTest, WritingVectorsLeavesTheRasterTextAlone) {
  // cairo sets the size and transform of the FreeType faces it draws with;
  // the PNG drawn after a PDF and an SVG must be the PNG drawn before.
  const Drawing page = TestPage(font_);
  const Image before = RasterizeDrawing(*gl_, page, 150);
  WritePdf(Scratch("order.pdf"), page);
  WriteSvg(Scratch("order.svg"), page);
  EXPECT_EQ(RasterizeDrawing(*gl_, page, 150).bytes(), before.bytes());
}

TEST_F(VectorOutputTest, TextAndLinesStayVectorsAndTheHeatMapIsAnImage) {
  const Drawing page = TestPage(font_);
  WriteSvg(Scratch("v.svg"), page);
  const std::string svg = Slurp(Scratch("v.svg"));
  // Glyphs as outlines (<symbol> paths used by <use>), one embedded image.
  EXPECT_NE(svg.find("<symbol"), std::string::npos);
  EXPECT_NE(svg.find("<use xlink:href=\"#glyph"), std::string::npos);
  EXPECT_NE(svg.find("<image"), std::string::npos);
  EXPECT_NE(svg.find("stroke-dasharray"), std::string::npos);
  // The page is 200 × 140 pt.
  EXPECT_NE(svg.find("width=\"200pt\" height=\"140pt\""), std::string::npos);
  WritePdf(Scratch("v.pdf"), page);
  const std::string pdf = Slurp(Scratch("v.pdf"));
  EXPECT_EQ(pdf.rfind("%PDF-", 0), 0u);
  EXPECT_NE(pdf.find("/FontFile"), std::string::npos);  // the font embedded (subset)
  EXPECT_NE(pdf.find("/Subtype /Image"), std::string::npos);
  EXPECT_NE(pdf.find("/MediaBox [ 0 0 200 140 ]"), std::string::npos);
}

TEST_F(VectorOutputTest, MetadataGoesIntoThePdfInfoAndTheSvgTitle) {
  const Drawing page = TestPage(font_);
  const std::vector<PngText> meta = {{"Title", "MEGNO, \u03bc = (1, 0, 0)"},
                                     {"Software", "atlas 0.1.0"},
                                     {"Config digest", "9f86d081884c7d65"}};
  WriteSvg(Scratch("m.svg"), page, meta);
  const std::string svg = Slurp(Scratch("m.svg"));
  EXPECT_NE(svg.find("<title>MEGNO, \u03bc = (1, 0, 0)</title>"), std::string::npos);
  EXPECT_NE(svg.find("Config digest: 9f86d081884c7d65"), std::string::npos);
  WritePdf(Scratch("m.pdf"), page, meta);
  const std::string info = Scratch("m.pdf.info").string();
  ASSERT_EQ(std::system(("pdfinfo '" + Scratch("m.pdf").string() + "' > '" + info + "'").c_str()),
            0);
  const std::string text = Slurp(info);
  EXPECT_NE(text.find("MEGNO, \u03bc = (1, 0, 0)"), std::string::npos) << text;
  EXPECT_NE(text.find("atlas 0.1.0"), std::string::npos) << text;
  EXPECT_NE(text.find("Config digest: 9f86d081884c7d65"), std::string::npos) << text;
}

TEST_F(VectorOutputTest, ExtensionChoosesTheFormatAndAnUnknownOneIsAnError) {
  const Drawing page = TestPage(font_);
  FigureFileOptions options{.dpi = 72, .metadata = {}, .context = gl_.get()};
  WriteFigure(Scratch("e.PNG"), page, options);
  EXPECT_EQ(Slurp(Scratch("e.PNG")).substr(1, 3), "PNG");
  WriteFigure(Scratch("e.pdf"), page, options);
  EXPECT_EQ(Slurp(Scratch("e.pdf")).substr(0, 5), "%PDF-");
  WriteFigure(Scratch("e.svg"), page, options);
  EXPECT_NE(Slurp(Scratch("e.svg")).find("<svg"), std::string::npos);
  try {
    WriteFigure(Scratch("e.jpg"), page, options);
    FAIL() << "expected a RenderError";
  } catch (const RenderError& e) {
    // The formats it lists are figure_spec/figure_formats.h's, in its order.
    EXPECT_NE(std::string(e.what()).find(
                  "unknown figure format '.jpg' (the extension chooses it: .png, .pdf or .svg)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(Scratch("e.jpg")));  // nothing written
  EXPECT_THROW(WriteFigure(Scratch("noextension"), page, options), RenderError);
}

TEST_F(VectorOutputTest, PngCarriesItsResolution) {
  const Drawing page = TestPage(font_);
  WriteFigure(Scratch("r.png"), page, {.dpi = 300, .metadata = {}, .context = gl_.get()});
  const PngFile png = ReadPng(Scratch("r.png"));
  EXPECT_EQ(png.image.width(), 834);   // ⌈200 pt × 300/72⌉ = ⌈833.3⌉
  EXPECT_EQ(png.image.height(), 584);  // ⌈140 × 300/72⌉ = ⌈583.3⌉
  EXPECT_NEAR(png.dpi, 300, 1e-3);
}

// EGL and OSMesa run the same llvmpipe rasteriser of one Mesa build: the
// same drawing gives the same bytes.
TEST(RasterBackends, EglAndOsMesaDrawTheSamePixels) {
  const auto font = std::make_shared<const Font>();
  const Drawing page = TestPage(font);
  std::vector<Image> images;
  for (GlBackend backend : BuiltGlBackends()) {
    auto gl = CreateOffscreenContext({.backend = backend});
    images.push_back(RasterizeDrawing(*gl, page, 300));
  }
  ASSERT_EQ(images.size(), 2u);
  EXPECT_EQ(images[0].bytes(), images[1].bytes());
}

}  // namespace
}  // namespace atlas
