#include "figures/atlas_figure.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "draw/render_error.h"

namespace atlas {
namespace {

namespace fs = std::filesystem;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

fs::path FreshDirectory(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("atlas_figure_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Milnor's scalar curvature of I = (1, x, y) (SPEC §2.4), written out here
// independently of core/milnor.
double Scalar(double x, double y) {
  const double root = std::sqrt(x * y);
  const double m1 = (x + y - 1) / (2 * root), m2 = (1 + y - x) / (2 * root),
               m3 = (1 + x - y) / (2 * root);
  return 2 * (m2 * m3 + m1 * m3 + m1 * m2);
}

std::string Number(double v) {
  if (std::isnan(v)) return "nan";
  char text[40];
  std::snprintf(text, sizeof(text), "%.17g", v);
  return text;
}

// The MLE the test CSV gives cell (i, j) of panel p: distinct per cell.
double Mle(int p, int i, int j) { return 0.01 * (i + 6 * j) + 0.1 * p; }

// Two panels of 6 × 4 cells on [0.5, 1.75] × [0.25, 1.0]; cell (2, 1) of
// panel 0 blew up, cell (4, 3) of panel 1 has a NaN MEGNO, and the balance
// layer was not built (its panels must be left out).
void WriteCsv(const fs::path& path) {
  std::ofstream out(path);
  out << "panel,mu_1,mu_2,mu_3,i,j,x,y,physical,regime,ricci_1,ricci_2,ricci_3,scalar_curvature,"
         "n_staude,n_staude_stable,mle_mean,chaotic_fraction,megno_mean,fli_mean,rqa_det,rqa_lam,"
         "energy_drift_max,status\n";
  for (int p = 0; p < 2; ++p) {
    for (int j = 0; j < 4; ++j) {
      for (int i = 0; i < 6; ++i) {
        const double x = 0.5 + 0.25 * i, y = 0.25 + 0.25 * j;
        const bool blown = p == 0 && i == 2 && j == 1;
        const double megno = (p == 1 && i == 4 && j == 3) ? kNaN : 2.0 + 0.1 * i;
        out << p << "," << (p == 0 ? "1,0,0" : "0,0,1") << "," << i << "," << j << ","
            << Number(x) << "," << Number(y) << ",1,generic,0,0,0," << Number(Scalar(x, y))
            << ",-1,-1," << Number(Mle(p, i, j)) << ",0.25," << Number(megno) << ",1,0.9,0.8,1e-9,"
            << (blown ? "balance:not_built;blowup:1/4" : "balance:not_built") << "\n";
      }
    }
  }
}

TEST(AtlasCsv, ReadsPanelsLayersValuesAndFailures) {
  const fs::path dir = FreshDirectory("read");
  WriteCsv(dir / "atlas.csv");
  const std::vector<AtlasPanelData> panels = ReadAtlasCsv(dir / "atlas.csv");
  ASSERT_EQ(panels.size(), 2u);
  EXPECT_EQ(panels[1].mu, Vec3(0, 0, 1));
  // The balance layer was not built: no n_staude_stable field.
  EXPECT_FALSE(panels[0].layers.contains("n_staude_stable"));
  for (const char* layer : {"mle_mean", "chaotic_fraction", "megno_mean", "rqa_det", "scalar_curvature"}) {
    EXPECT_TRUE(panels[0].layers.contains(layer)) << layer;
  }
  const ScalarField& mle = panels[0].layers.at("mle_mean");
  EXPECT_EQ(mle.nx, 6);
  EXPECT_EQ(mle.ny, 4);
  EXPECT_DOUBLE_EQ(mle.x_min, 0.5);
  EXPECT_DOUBLE_EQ(mle.x_max, 1.75);
  EXPECT_DOUBLE_EQ(mle.value(5, 3), Mle(0, 5, 3));  // %.17g reads back exactly
  // The blown-up cell is failed in the dynamical layers only; the Milnor
  // layer is analytic and keeps its value.
  EXPECT_TRUE(mle.is_failed(2, 1));
  EXPECT_EQ(mle.FailedCount(), 1);
  const ScalarField& s = panels[0].layers.at("scalar_curvature");
  EXPECT_FALSE(s.is_failed(2, 1));
  EXPECT_DOUBLE_EQ(s.value(2, 1), Scalar(1.0, 0.5));
  // A NaN in a computed layer is a failure too.
  EXPECT_TRUE(panels[1].layers.at("megno_mean").is_failed(4, 3));
  EXPECT_EQ(panels[1].layers.at("megno_mean").FailedCount(), 1);
  fs::remove_all(dir);
}

TEST(AtlasCsv, MissingColumnOrBadNumberNamesFileLineAndColumn) {
  const fs::path dir = FreshDirectory("bad");
  std::ofstream(dir / "atlas.csv") << "panel,mu_1\n0,1\n";
  try {
    ReadAtlasCsv(dir / "atlas.csv");
    FAIL() << "expected a RenderError";
  } catch (const RenderError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("atlas.csv:1:"), std::string::npos) << message;
    EXPECT_NE(message.find("'mu_2'"), std::string::npos) << message;
  }
  WriteCsv(dir / "atlas.csv");
  {
    std::ifstream in(dir / "atlas.csv");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // The chaotic fraction (0.25, followed by the MEGNO 2.1) of line 3.
    const std::size_t at = text.find(",0.25,2", text.find('\n', text.find('\n') + 1));
    text.replace(at, 6, ",zero,");
    std::ofstream(dir / "atlas.csv") << text;
  }
  try {
    ReadAtlasCsv(dir / "atlas.csv");
    FAIL() << "expected a RenderError";
  } catch (const RenderError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("atlas.csv:3:"), std::string::npos) << message;
    EXPECT_NE(message.find("chaotic_fraction"), std::string::npos) << message;
  }
  fs::remove_all(dir);
}

TEST(AtlasFigure, RendersEveryComputedLayerAndTheGridWithProvenance) {
  const fs::path dir = FreshDirectory("render");
  WriteCsv(dir / "atlas.csv");
  AtlasRenderOptions options;
  options.metadata = {{"Software", "atlas test"}, {"Config digest", "abc123"}};
  const AtlasRenderSummary summary = RenderAtlasDirectory(dir, options);
  // 2 panels × 5 computed layers, then atlas.png.
  ASSERT_EQ(summary.written.size(), 11u);
  EXPECT_EQ(summary.skipped_layers, std::vector<std::string>{"n_staude_stable"});
  EXPECT_TRUE(fs::exists(dir / "panels" / "mle_mean_0.png"));
  EXPECT_TRUE(fs::exists(dir / "panels" / "scalar_curvature_1.png"));
  EXPECT_EQ(summary.written.back(), dir / "atlas.png");

  // The panel file is exactly what RenderPanel draws for the CSV's field.
  const PngFile panel = ReadPng(dir / "panels" / "mle_mean_0.png");
  const std::vector<AtlasPanelData> data = ReadAtlasCsv(dir / "atlas.csv");
  auto gl = CreateOffscreenContext();
  const Font font;
  PanelSpec spec;
  spec.title = "Maximal Lyapunov exponent, \u03bc = (1, 0, 0)";
  spec.colourbar_label = std::string(AtlasLayers()[0].colourbar_label);
  spec.value_min = 0.0;
  const RenderedPanel direct = RenderPanel(*gl, font, data[0].layers.at("mle_mean"), spec);
  EXPECT_EQ(panel.image.bytes(), direct.image.bytes());
  EXPECT_EQ(panel.text.size(), 3u);  // the two given, and the title
  EXPECT_EQ(panel.text[1], (PngText{"Config digest", "abc123"}));
  EXPECT_EQ(panel.text[2].value, spec.title);

  // atlas.png: 3 columns of panels, ⌈10/3⌉ = 4 rows under a title strip.
  const int w = PanelOptions{}.width, h = PanelOptions{}.height;
  const PngFile grid = ReadPng(dir / "atlas.png");
  EXPECT_EQ(grid.image.width(), 3 * w);
  EXPECT_GT(grid.image.height(), 4 * h);
  EXPECT_LT(grid.image.height(), 4 * h + 80);
  const int strip = grid.image.height() - 4 * h;
  // The first panel sits unchanged in the grid's top-left corner.
  for (int y : {0, 100, 300, h - 1}) {
    for (int x : {0, 150, 400, w - 1}) {
      EXPECT_EQ(grid.image.At(x, strip + y), panel.image.At(x, y)) << x << "," << y;
    }
  }
  fs::remove_all(dir);
}

TEST(AtlasFigure, MissingCsvIsAClearErrorAndWritesNothing) {
  const fs::path dir = FreshDirectory("missing");
  EXPECT_THROW(RenderAtlasDirectory(dir), RenderError);
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

TEST(AtlasFigure, FormatsMu) {
  EXPECT_EQ(FormatMu(Vec3(1, 0, 0)), "\u03bc = (1, 0, 0)");
  EXPECT_EQ(FormatMu(Vec3(-0.5, 0, 2)), "\u03bc = (\u22120.5, 0, 2)");
}

}  // namespace
}  // namespace atlas
