#include "figures/atlas_figure.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "draw/render_error.h"
#include "sweep/result.h"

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

// The MLE the test result gives cell (i, j) of panel p: distinct per cell.
double Mle(int p, int i, int j) { return 0.01 * (i + 6 * j) + 0.1 * p; }

// Two panels of 6 × 4 cells on [0.5, 1.75] × [0.25, 1.0], written through
// the sweep's result writer; cell (2, 1) of panel 0 blew up, cell (4, 3) of
// panel 1 has a NaN MEGNO, and the balance layer was off (its panels must be
// left out).
void WriteResult(const fs::path& dir) {
  SweepConfig config;
  config.x = {0.5, 1.75};
  config.y = {0.25, 1.0};
  config.nx = 6;
  config.ny = 4;
  config.mu = {Vec3(1, 0, 0), Vec3(0, 0, 1)};
  config.balance_layer = false;
  ResultWriter writer(dir.string(), config);
  const int balance_off = FlagBit(Col("status"), "balance_off");
  for (int p = 0; p < 2; ++p) {
    for (int j = 0; j < 4; ++j) {
      for (int i = 0; i < 6; ++i) {
        const double x = 0.5 + 0.25 * i, y = 0.25 + 0.25 * j;
        const bool blown = p == 0 && i == 2 && j == 1;
        CellResult cell(config.samples);
        cell.Set(Col("panel"), p);
        for (int k = 0; k < 3; ++k) cell.Set(Col("mu"), k, config.mu[p][k]);
        cell.Set(Col("i"), i);
        cell.Set(Col("j"), j);
        cell.Set(Col("x"), x);
        cell.Set(Col("y"), y);
        cell.Set(Col("physical"), 1);
        cell.Set(Col("regime"), 0);
        cell.Set(Col("scalar_curvature"), Scalar(x, y));
        cell.Set(Col("mle_mean"), Mle(p, i, j));
        cell.Set(Col("chaotic_fraction"), 0.25);
        cell.Set(Col("megno_mean"), (p == 1 && i == 4 && j == 3) ? kNaN : 2.0 + 0.1 * i);
        cell.Set(Col("rqa_rte"), 2.0);
        cell.Set(Col("n_ok"), blown ? 3 : 4);
        cell.Set(Col("n_blowup"), blown ? 1 : 0);
        cell.Set(Col("n_off_surface"), 0);
        cell.Set(Col("status"), balance_off | (blown ? FlagBit(Col("status"), "blowup") : 0));
        writer.Append(cell);
      }
    }
  }
  writer.Commit({{"version", "test"}});
}

TEST(AtlasResult, ReadsPanelsLayersValuesAndFailures) {
  const fs::path dir = FreshDirectory("read");
  WriteResult(dir);
  const std::vector<AtlasPanelData> panels = ReadAtlasResult(dir);
  ASSERT_EQ(panels.size(), 2u);
  EXPECT_EQ(panels[1].mu, Vec3(0, 0, 1));
  // The balance layer was off: no n_staude_stable field.
  EXPECT_FALSE(panels[0].layers.contains("n_staude_stable"));
  for (const char* layer : {"mle_mean", "chaotic_fraction", "megno_mean", "rqa_rte", "scalar_curvature"}) {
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

// One byte of atlas.csv changed after the run: the figure is not drawn from
// it, and the error names the file.
TEST(AtlasResult, AnAlteredResultIsRefusedNamingTheFile) {
  const fs::path dir = FreshDirectory("altered");
  WriteResult(dir);
  {
    std::fstream file(dir / "atlas.csv", std::ios::in | std::ios::out | std::ios::binary);
    file.seekp(400);
    file.put('7');
  }
  try {
    RenderAtlasDirectory(dir);
    FAIL() << "expected a RenderError";
  } catch (const RenderError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("atlas.csv"), std::string::npos) << message;
    EXPECT_NE(message.find("digest"), std::string::npos) << message;
  }
  EXPECT_FALSE(fs::exists(dir / "atlas.png"));
  fs::remove_all(dir);
}

TEST(AtlasFigure, RendersEveryComputedLayerAndTheGridWithProvenance) {
  const fs::path dir = FreshDirectory("render");
  WriteResult(dir);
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
  const std::vector<AtlasPanelData> data = ReadAtlasResult(dir);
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

TEST(AtlasFigure, MissingResultIsAClearErrorAndWritesNothing) {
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
