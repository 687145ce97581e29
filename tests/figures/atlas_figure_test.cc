#include "figures/atlas_figure.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "draw/raster.h"
#include "draw/render_error.h"
#include "figures/figure_list.h"
#include "sweep/config/config.h"
#include "sweep/engine/sweep.h"
#include "sweep/results/manifest_keys.h"
#include "sweep/results/result.h"
#include "tests/draw/page_compare.h"
#include "tests/figures/atlas_test_result.h"
#include "tests/figures/drawing_texts.h"

namespace atlas {
namespace {

namespace fs = std::filesystem;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using testing::FreshDirectory;
using testing::Mle;
using testing::Scalar;
using testing::WriteResult;

// A real sweep of the default config with `overrides`, on the panels μ = e1
// and e3, into `out`; true if it completed.
::testing::AssertionResult RunTestSweep(const fs::path& out, std::vector<std::string> overrides) {
  overrides.push_back("body.mu=[[1.0,0.0,0.0],[0.0,0.0,1.0]]");
  SweepConfig config;
  std::string error;
  if (!LoadSweepConfig("", "test", overrides, &config, &error))
    return ::testing::AssertionFailure() << error;
  RunOptions run;
  run.out_dir = out.string();
  run.progress = false;
  run.version = "test";
  if (!RunSweep(config, run).complete) return ::testing::AssertionFailure() << "incomplete";
  return ::testing::AssertionSuccess();
}

TEST(AtlasResult, ReadsPanelsLayersValuesAndFailures) {
  const fs::path dir = FreshDirectory("read");
  WriteResult(dir);
  const std::vector<AtlasPanelData> panels = ReadAtlasResult(dir);
  ASSERT_EQ(panels.size(), 2u);
  EXPECT_EQ(panels[1].mu, Vec3(0, 0, 1));
  // The balance layer was off: no n_staude_stable field.
  EXPECT_FALSE(panels[0].layers.contains("n_staude_stable"));
  for (const char* layer :
       {"mle_mean", "chaotic_fraction", "megno_mean", "rqa_rte", "scalar_curvature"}) {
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
  // Interval flags where 0.07 ≤ 0.01 (i + 6j) ≤ 0.13: i + 6j = 7…13, i.e.
  // j = 1, i = 1…5 and j = 2, i = 0, 1. Hatched are those of them a body
  // lives in (x + y ≥ 1, |x − y| ≤ 1: not (1.75, 0.5)) and not failed (not
  // the blown-up (2, 1)): 5. Panel 1's 0.1 + 0.01 (i + 6j) ≤ 0.13: i = 0…3,
  // j = 0, of which x = 0.75, 1, 1.25 at y = 0.25 are physical: 3.
  ASSERT_TRUE(mle.threshold.has_value());
  EXPECT_EQ(*mle.threshold, 0.1);  // indicators.chaos_threshold's default
  EXPECT_EQ(std::count(mle.straddles.begin(), mle.straddles.end(), 1), 7);
  EXPECT_TRUE(mle.straddles_threshold(1, 1) && mle.straddles_threshold(1, 2));
  EXPECT_FALSE(mle.straddles_threshold(0, 1) || mle.straddles_threshold(2, 2));
  EXPECT_EQ(mle.StraddlingCount(), 5);
  EXPECT_EQ(panels[1].layers.at("mle_mean").StraddlingCount(), 3);
  // The fraction's flags in column i = 0 (x = 0.5), physical from y = 0.5 up: 3.
  const ScalarField& fraction = panels[0].layers.at("chaotic_fraction");
  EXPECT_EQ(*fraction.threshold, 0.5);
  EXPECT_EQ(fraction.StraddlingCount(), 3);
  EXPECT_TRUE(panels[0].layers.at("megno_mean").straddles.empty());  // no threshold
  // A NaN in a computed layer is a failure too.
  EXPECT_TRUE(panels[1].layers.at("megno_mean").is_failed(4, 3));
  EXPECT_EQ(panels[1].layers.at("megno_mean").FailedCount(), 1);
  fs::remove_all(dir);
}

TEST(AtlasResult, AFlagFailsOnlyTheLayersItBearsOn) {
  // One cell of each status flag that is not a layer switched off, on a
  // 4 × 1 grid with every layer computed: blowup and off_surface spoil the
  // indicators only; undecided stability leaves n_staude_stable a lower
  // bound (failed there only); unmatched starts is a note and fails nothing.
  const fs::path dir = FreshDirectory("flags");
  SweepConfig config;
  config.x = {0.5, 1.25};
  config.y = {0.5, 0.5};
  config.nx = 4;
  config.ny = 1;
  config.mu = {Vec3(1, 0, 0)};
  ResultWriter writer(dir.string(), config);
  const char* flags[] = {"blowup", "off_surface", "balance_undecided_stability",
                         "balance_unmatched_starts"};
  for (int i = 0; i < 4; ++i) {
    CellResult cell(config.samples);
    cell.Set(Col("panel"), 0);
    for (int k = 0; k < 3; ++k) cell.Set(Col("mu"), k, config.mu[0][k]);
    cell.Set(Col("i"), i);
    cell.Set(Col("j"), 0);
    cell.Set(Col("x"), 0.5 + 0.25 * i);
    cell.Set(Col("y"), 0.5);
    cell.Set(Col("physical"), 1);
    cell.Set(Col("regime"), 0);
    cell.Set(Col("scalar_curvature"), Scalar(0.5 + 0.25 * i, 0.5));
    cell.Set(Col("mle_mean"), 0.5);
    cell.Set(Col("chaotic_fraction"), 0.5);
    cell.Set(Col("megno_mean"), 0.5);
    cell.Set(Col("rqa_rte"), 0.5);
    cell.Set(Col("n_staude"), 4);
    cell.Set(Col("n_staude_stable"), 2);
    cell.Set(Col("n_ok"), 4);
    cell.Set(Col("status"), FlagBit(Col("status"), flags[i]));
    writer.Append(cell);
  }
  writer.Commit({{"version", "test"}});
  const std::vector<AtlasPanelData> panels = ReadAtlasResult(dir);
  ASSERT_EQ(panels.size(), 1u);
  const auto& layers = panels[0].layers;
  for (const char* c : {"mle_mean", "chaotic_fraction", "megno_mean", "rqa_rte"}) {
    const ScalarField& f = layers.at(c);
    EXPECT_TRUE(f.is_failed(0, 0)) << c;   // blowup
    EXPECT_TRUE(f.is_failed(1, 0)) << c;   // off_surface
    EXPECT_FALSE(f.is_failed(2, 0)) << c;  // undecided stability: a balance matter
    EXPECT_FALSE(f.is_failed(3, 0)) << c;  // unmatched starts: a note
  }
  const ScalarField& staude = layers.at("n_staude_stable");
  EXPECT_FALSE(staude.is_failed(0, 0));
  EXPECT_FALSE(staude.is_failed(1, 0));
  EXPECT_TRUE(staude.is_failed(2, 0));
  EXPECT_FALSE(staude.is_failed(3, 0));
  EXPECT_EQ(layers.at("scalar_curvature").FailedCount(), 0);
  // Of the newly drawable: the total count of rotations includes the
  // undecided ones, so nothing fails it; the ensemble's own counts count the
  // blown-up samples; GALI, off by default, is no layer of this result.
  EXPECT_EQ(layers.at("n_staude").FailedCount(), 0);
  EXPECT_EQ(layers.at("n_ok").FailedCount(), 0);
  EXPECT_FALSE(layers.contains("gali_aligned_fraction"));
  // The legend names the two meanings apart: 2 flagged cells in each of the
  // 4 indicator layers fail; the undecided cell is a lower bound, no failure.
  EXPECT_EQ(layers.at("mle_mean").failed_label, "failed cells");
  EXPECT_EQ(staude.failed_label, "stability undecided");
  const AtlasFigure figure = ComposeAtlasFigure(panels, {}, std::make_shared<const Font>());
  EXPECT_TRUE(testing::HasText(figure.drawing, "failed cells (8 over all panels)"));
  EXPECT_TRUE(testing::HasText(figure.drawing, "stability undecided (1 over all panels)"));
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

TEST(AtlasFigure, RendersEveryComputedLayerInEveryFormatWithProvenance) {
  const fs::path dir = FreshDirectory("render");
  WriteResult(dir);
  AtlasFigureOptions options;
  options.dpi =
      200;  // hatch lines 0.35 pt = 1 px: thinner and readers draw hairlines their own way
  options.metadata = {{"Software", "atlas test"}, {"Config digest", "abc123"}};
  const AtlasRenderSummary summary = RenderAtlasDirectory(dir, options);
  // 2 panels × 4 computed layers, the scalar curvature once (the same for
  // every μ), then the atlas, each as PNG, PDF, SVG.
  ASSERT_EQ(summary.written.size(), 30u);
  EXPECT_EQ(summary.skipped_layers, std::vector<std::string>{"n_staude_stable"});
  for (const char* ext : {".png", ".pdf", ".svg"}) {
    EXPECT_TRUE(fs::exists(dir / "panels" / ("mle_mean_0" + std::string(ext))));
    EXPECT_TRUE(fs::exists(dir / "panels" / ("mle_mean_1" + std::string(ext))));
    EXPECT_TRUE(fs::exists(dir / "panels" / ("scalar_curvature_0" + std::string(ext))));
    EXPECT_FALSE(fs::exists(dir / "panels" / ("scalar_curvature_1" + std::string(ext))));
  }
  EXPECT_EQ(summary.written.back(), dir / "atlas.svg");

  // The panel file is exactly what DrawPanel draws for the CSV's field.
  const PngFile panel = ReadPng(dir / "panels" / "mle_mean_0.png");
  const std::vector<AtlasPanelData> data = ReadAtlasResult(dir);
  const AtlasFigure figure = ComposeAtlasFigure(data, options, std::make_shared<const Font>());
  auto gl = CreateOffscreenContext();
  EXPECT_EQ(panel.image.bytes(),
            RasterizeDrawing(*gl, figure.panels[0].figure.drawing, 200).bytes());
  EXPECT_NEAR(panel.dpi, 200, 1e-3);
  ASSERT_GE(panel.text.size(), 3u);  // the two given, the title, the renderer
  EXPECT_EQ(panel.text[1], (PngText{"Config digest", "abc123"}));
  EXPECT_EQ(panel.text[2], (PngText{"Title", "mle_mean, \u03bc = (1, 0, 0)"}));

  // The whole figure is 7 in wide: 504 pt at 200 dpi is 1400 px.
  const PngFile atlas = ReadPng(dir / "atlas.png");
  EXPECT_EQ(atlas.image.width(), 1400);
  EXPECT_NEAR(figure.drawing.height() * 200 / 72, atlas.image.height(), 1);
  // Its PDF and SVG, rasterised by poppler and librsvg, are the same page
  // (the tolerances and their reasons: tests/draw/page_compare.h).
  for (const char* ext : {"pdf", "svg"}) {
    const Image page = testing::RasterisePage(dir / ("atlas." + std::string(ext)), 200);
    const testing::PageDifference d = testing::ComparePages(atlas.image, page);
    EXPECT_TRUE(testing::WithinPageTolerance(d)) << ext;
    std::printf("atlas.%s vs atlas.png at 200 dpi: mean |d| %.3f, %.4f over 64, worst block %.1f\n",
                ext, d.mean_abs, d.fraction_over, d.worst_block);
  }
  fs::remove_all(dir);
}

TEST(AtlasFigure, TextIsAtLeast7PointsAtSevenInchesAndPanelsAreLettered) {
  const fs::path dir = FreshDirectory("text");
  WriteResult(dir);
  const std::vector<AtlasPanelData> data = ReadAtlasResult(dir);
  const AtlasFigure figure = ComposeAtlasFigure(data, {}, std::make_shared<const Font>());
  ASSERT_EQ(figure.panels.size(), 9u);  // 4 layers × 2 μ, the scalar curvature once
  for (const testing::DrawnText& t : testing::TextsOf(figure.drawing)) {
    // Every tick label, axis label, legend entry: 7 pt or more in print.
    EXPECT_GE(t.size, 7.0 - 1e-9) << t.text;
  }
  // At 8 pt, too long for a third of 7 in: in two lines, the μ on the second.
  EXPECT_TRUE(testing::HasText(figure.drawing, "(a) Largest Lyapunov exponent,"));
  EXPECT_TRUE(testing::HasText(figure.drawing, "\u03bc = (1, 0, 0)"));
  EXPECT_TRUE(
      testing::HasLines(figure.drawing, "(a) Largest Lyapunov exponent, \u03bc = (1, 0, 0)"));
  // The panel files carry no letter.
  EXPECT_TRUE(testing::HasLines(figure.panels[0].figure.drawing,
                                "Largest Lyapunov exponent, \u03bc = (1, 0, 0)"));
  // One blown-up cell: the figure's legend says so, once.
  EXPECT_TRUE(testing::HasText(figure.drawing, "failed cells (5 over all panels)"));
  // The hatched cells, counted per threshold over both panels (5 + 3 and 3 + 3).
  EXPECT_TRUE(testing::HasText(
      figure.drawing,
      "95 % interval spans the chaos threshold 0.1, marked on the colour bar (8 over all panels)"));
  EXPECT_TRUE(testing::HasText(
      figure.drawing,
      "95 % interval spans one half, marked on the colour bar (6 over all panels)"));
  // Each panel's own legend counts its own.
  EXPECT_TRUE(
      testing::HasText(figure.panels[0].figure.drawing, "95 % interval spans the mark at 0.1 (5)"));
  fs::remove_all(dir);
}

TEST(AtlasFigure, ManifestHasEveryKeyAReaderReads) {
  // A real (tiny, analytic-only) sweep: every key some reader of manifest.json
  // reads (manifest_key::kReadKeys) is in the manifest it writes, and the
  // result verifies.
  const fs::path dir = FreshDirectory("manifest_keys");
  ASSERT_TRUE(RunTestSweep(dir / "result", {"grid.nx=2", "grid.ny=2", "layers.balance=false",
                                            "layers.indicators=false"}));
  std::ifstream in(dir / "result" / "manifest.json");
  const nlohmann::json manifest = nlohmann::json::parse(in);
  for (const char* key : manifest_key::kReadKeys) EXPECT_TRUE(manifest.contains(key)) << key;
  VerifiedResult verified;
  std::string problem;
  EXPECT_TRUE(VerifyResult((dir / "result").string(), &verified, &problem)) << problem;
  fs::remove_all(dir);
}

TEST(AtlasFigure, ManifestListsTheLociThePanelsDraw) {
  // A real (tiny, analytic-only) sweep: manifest.json names per panel the
  // integrable loci of its μ, and the figure draws exactly those that fall in
  // its plot — same names, kinds and coordinates.
  const fs::path dir = FreshDirectory("manifest");
  ASSERT_TRUE(RunTestSweep(dir / "result",
                           {"grid.x=[0.25,2.0]", "grid.y=[0.25,2.0]", "grid.nx=8", "grid.ny=8",
                            "layers.balance=false", "layers.indicators=false"}));
  std::ifstream in(dir / "result" / "manifest.json");
  const nlohmann::json manifest = nlohmann::json::parse(in);
  const std::vector<AtlasPanelData> data = ReadAtlasResult(dir / "result");
  AtlasFigureOptions options = AtlasFigureOptionsFromResult(dir / "result");
  // The ensemble's count of ok samples depends on μ, the curvature does not:
  // its one panel draws the loci that every panel lists.
  options.layers = {"n_ok", "scalar_curvature"};
  const AtlasFigure figure = ComposeAtlasFigure(data, options, std::make_shared<const Font>());
  ASSERT_EQ(manifest["panels"].size(), 2u);
  ASSERT_EQ(figure.panels.size(), 3u);  // n_ok per μ, scalar_curvature once
  auto listed = [&](int panel, const PanelLayout& l) {
    std::multiset<std::string> listed_in_range;
    for (const nlohmann::json& locus : manifest["panels"][panel]["integrable_loci"]) {
      const std::string kind = locus["kind"];
      if (kind == "point") {
        const double x = locus["x"], y = locus["y"];
        if (x < l.axis_x_min || x > l.axis_x_max || y < l.axis_y_min || y > l.axis_y_max) continue;
        listed_in_range.insert(locus["name"].get<std::string>() + " point " + std::to_string(x) +
                               " " + std::to_string(y));
      } else {
        // Every line of these families crosses [0.25, 2]²: x = 1, y = 1 or y = x.
        listed_in_range.insert(locus["name"].get<std::string>() + " " + kind);
      }
    }
    return listed_in_range;
  };
  for (const AtlasPanelFigure& p : figure.panels) {
    const PanelLayout& l = p.figure.layout;
    std::multiset<std::string> listed_in_range = listed(p.panel, l), drawn;
    if (p.every_mu) {
      // The loci μ = e1 and e3 share (docs/model.md): the sphere and the
      // Kovalevskaya and Goryachev–Chaplygin points on y = 1, listed by both
      // panels (their Lagrange lines differ: y = x and x = 1).
      EXPECT_EQ(p.layer, "scalar_curvature");
      listed_in_range = {"goryachev_chaplygin point 0.250000 1.000000",
                         "kovalevskaya point 0.500000 1.000000",
                         "spherical point 1.000000 1.000000"};
      for (int panel : {0, 1}) {
        const std::multiset<std::string> of_panel = listed(panel, l);
        for (const std::string& locus : listed_in_range)
          EXPECT_TRUE(of_panel.contains(locus)) << locus << " of panel " << panel;
      }
    }
    for (const DrawnOverlay& d : l.overlays) {
      const PlaneOverlay& o = d.overlay;
      drawn.insert(o.kind == PlaneOverlay::Kind::kPoint
                       ? o.name + " point " + std::to_string(o.x) + " " + std::to_string(o.y)
                       : o.name + (o.kind == PlaneOverlay::Kind::kLine ? " line" : " plane"));
    }
    EXPECT_EQ(drawn, listed_in_range) << "panel " << p.panel;
    EXPECT_FALSE(drawn.empty());
  }
  fs::remove_all(dir);
}

TEST(AtlasFigure, DrawsEveryDrawableColumnOfTheSchema) {
  // A real sweep with every layer on, the opt-in GALI and OFLI too, an
  // energy axis of two slices (for the layers over it) and each cell in its
  // time scale (for time_scale), small enough for a test: 2 μ panels of
  // 4 × 3 cells in [0.6, 1.4]², all physical (x + y ≥ 1.2, |x − y| ≤ 0.8),
  // 4 samples of T = 60 τ (300 RQA points, the 100 of rqa_min_diagonal
  // fit), seed 1; slice 0 is drawn.
  const fs::path dir = FreshDirectory("every_layer");
  ASSERT_TRUE(RunTestSweep(
      dir / "result",
      {"grid.x=[0.6,1.4]", "grid.y=[0.6,1.4]", "grid.nx=4", "grid.ny=3", "ensemble.samples=4",
       "ensemble.seed=1", "integration.time=60", "layers.gali=true", "layers.ofli=true",
       "ensemble.energy=[1.0, 1.5]", "ensemble.scale_time=true"}));
  std::string error;
  AtlasFigureOptions options = AtlasFigureOptionsFromResult(dir / "result");
  const std::vector<DrawableLayer> layers = DrawableLayers();
  options.layers.clear();  // not the default six: every one
  for (const DrawableLayer& layer : layers) options.layers.push_back(layer.name);
  const std::vector<AtlasPanelData> data = ReadAtlasResult(dir / "result");
  const AtlasFigure figure = ComposeAtlasFigure(data, options, std::make_shared<const Font>());
  EXPECT_TRUE(figure.skipped_layers.empty());
  // The μ panels one after the other, every layer on the first, on the
  // second those that depend on μ: the curvatures and the triangle
  // inequality (ricci_1…3, scalar_curvature, physical) are drawn once.
  std::vector<std::pair<DrawableLayer, int>> expected;
  for (int panel = 0; panel < 2; ++panel) {
    for (const DrawableLayer& layer : layers) {
      if (panel == 0 || !layer.column.descriptor().plot.same_for_every_mu)
        expected.emplace_back(layer, panel);
    }
  }
  ASSERT_EQ(figure.panels.size(), 2 * layers.size() - 5);
  ASSERT_EQ(figure.panels.size(), expected.size());
  int counts = 0, fractions = 0;
  for (std::size_t k = 0; k < figure.panels.size(); ++k) {
    const AtlasPanelFigure& p = figure.panels[k];
    const DrawableLayer& layer = expected[k].first;
    ASSERT_EQ(p.layer, layer.name);
    ASSERT_EQ(p.panel, expected[k].second);
    const bool every_mu = layer.column.descriptor().plot.same_for_every_mu;
    EXPECT_EQ(p.every_mu, every_mu) << layer.name;
    if (every_mu) {
      // It is: the two panels' values are the same bits.
      const ScalarField& a = data[0].layers.at(layer.name);
      const ScalarField& b = data[1].layers.at(layer.name);
      ASSERT_EQ(a.values.size(), b.values.size());
      EXPECT_EQ(std::memcmp(a.values.data(), b.values.data(), a.values.size() * sizeof(double)), 0)
          << layer.name;
    }
    const PanelLayout& l = p.figure.layout;
    // The title and the colour bar's label (and unit) are the schema row's,
    // in one line or wrapped into more; μ only where the layer depends on it.
    EXPECT_TRUE(testing::HasLines(p.figure.drawing,
                                  every_mu ? layer.Title() : layer.Title() + ", " + FormatMu(p.mu)))
        << layer.name;
    EXPECT_TRUE(testing::HasLines(p.figure.drawing, layer.ColourBarLabel(), /*prefix=*/true))
        << layer.name << ": no text starts with " << layer.ColourBarLabel();
    // No text leaves the panel at the sides.
    for (const PlacedText& t : l.texts) {
      EXPECT_GE(t.box.x, 0) << layer.name << ": " << t.text;
      EXPECT_LE(t.box.right(), l.width + 1e-3) << layer.name << ": " << t.text;
    }
    // A count's bar has one block per integer from its smallest to its
    // largest value; every sample is ok here, so a fraction's values are
    // k/4 and its bar has the 4 + 1 blocks k = 0…4.
    const std::vector<double> values = data[p.panel].layers.at(layer.name).PhysicalValues();
    if (values.empty()) continue;
    const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
    if (layer.values() == LayerValues::kInteger) {
      ++counts;
      EXPECT_TRUE(l.scale.discrete) << layer.name;
      EXPECT_EQ(l.scale.levels.size(), static_cast<std::size_t>(*hi - *lo + 1)) << layer.name;
    } else if (layer.values() == LayerValues::kFraction) {
      ++fractions;
      EXPECT_TRUE(l.scale.discrete) << layer.name;
      EXPECT_EQ(l.scale.levels.size(), 5u) << layer.name;
    } else {
      EXPECT_FALSE(l.scale.discrete) << layer.name;
    }
  }
  // Each μ panel: the counts n_staude, n_staude_stable, n_ok, n_blowup,
  // n_off_surface, balance_unmatched_starts, n_staude_undecided and, over
  // the energy axis, onset_blowup_slices and blowup_slices, and physical
  // once; the fractions chaotic_fraction, gali_aligned_fraction and, over
  // the energy axis, peak_chaotic_fraction.
  EXPECT_EQ(counts, 2 * 9 + 1);
  EXPECT_EQ(fractions, 2 * 3);
  // Nothing else can be asked for.
  options.layers = {"regime"};
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("'regime' is a text column of atlas.csv"), std::string::npos) << error;
  fs::remove_all(dir);
}

TEST(AtlasFigure, TheScalarCurvatureIsDrawnOnceNotPerMu) {
  // The default six layers on 2 μ panels: five per μ and the Milnor scalar
  // curvature, a function of the moments alone, once, in the first μ's
  // place (f), titled without μ, with the loci μ = e1 and e3 share: the
  // sphere (1, 1) and Kovalevskaya's (½, 1) in this plot (Goryachev–
  // Chaplygin's (¼, 1) is left of it).
  const fs::path dir = FreshDirectory("once");
  WriteResult(dir, /*balance=*/true);
  const std::vector<AtlasPanelData> data = ReadAtlasResult(dir);
  const AtlasFigure figure = ComposeAtlasFigure(data, {}, std::make_shared<const Font>());
  ASSERT_EQ(figure.panels.size(), 2u * 5 + 1);
  int curvature = 0;
  for (std::size_t k = 0; k < figure.panels.size(); ++k) {
    const AtlasPanelFigure& p = figure.panels[k];
    EXPECT_EQ(p.panel, k < 6 ? 0 : 1) << p.layer;
    if (p.layer != "scalar_curvature") {
      EXPECT_FALSE(p.every_mu) << p.layer;
      continue;
    }
    ++curvature;
    EXPECT_EQ(k, 5u);
    EXPECT_TRUE(p.every_mu);
    EXPECT_TRUE(testing::HasLines(figure.drawing, "(f) Milnor scalar curvature"));
    EXPECT_TRUE(testing::HasLines(p.figure.drawing, "Milnor scalar curvature"));
    for (const PlacedText& t : p.figure.layout.texts)
      EXPECT_EQ(t.text.find("\u03bc ="), std::string::npos) << t.text;
    std::set<std::string> loci;
    for (const DrawnOverlay& d : p.figure.layout.overlays) loci.insert(d.overlay.name);
    EXPECT_EQ(loci, (std::set<std::string>{"kovalevskaya", "spherical"}));
  }
  EXPECT_EQ(curvature, 1);
  fs::remove_all(dir);
}

TEST(AtlasFigure, MissingResultIsAClearErrorAndWritesNothing) {
  const fs::path dir = FreshDirectory("missing");
  EXPECT_THROW(RenderAtlasDirectory(dir), RenderError);
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

// The bytes of `path`.
std::string FileBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// FNV-1a 64 of `bytes` as 16 hex digits, from its definition (offset basis
// 0xcbf29ce484222325, prime 0x100000001b3), not from the program's.
std::string Fnv1a64Hex(const std::string& bytes) {
  std::uint64_t hash = 0xcbf29ce484222325ull;
  for (const char c : bytes) hash = (hash ^ static_cast<unsigned char>(c)) * 0x100000001b3ull;
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
  return text;
}

// DIR/figures.json's files: name → (bytes, digest).
std::map<std::string, std::pair<std::uint64_t, std::string>> ListedFiles(const fs::path& dir) {
  const nlohmann::json json = nlohmann::json::parse(FileBytes(dir / "figures.json"));
  std::map<std::string, std::pair<std::uint64_t, std::string>> listed;
  for (const auto& [name, entry] : json.at("files").items())
    listed[name] = {entry.at("bytes").get<std::uint64_t>(), entry.at("fnv1a64").get<std::string>()};
  return listed;
}

// The options of the render tests: only names, sizes and digests matter, so
// the PNGs are small (50 dpi).
AtlasFigureOptions SmallRender(std::vector<std::string> layers, std::vector<FigureFormat> formats) {
  AtlasFigureOptions options;
  options.dpi = 50;
  options.layers = std::move(layers);
  options.formats = std::move(formats);
  return options;
}

TEST(FigureList, ASecondRenderRemovesWhatItNoLongerDrawsButNotWhatTheUserChanged) {
  const fs::path dir = FreshDirectory("replace");
  WriteResult(dir);
  const AtlasRenderSummary first = RenderAtlasDirectory(
      dir, SmallRender({"mle_mean", "chaotic_fraction"}, {FigureFormat::kPng, FigureFormat::kPdf}));
  // 2 layers × 2 panels and the atlas, each as PNG and PDF; nothing before it.
  ASSERT_EQ(first.written.size(), 10u);
  EXPECT_EQ(ListedFiles(dir).size(), 10u);
  EXPECT_TRUE(first.removed.empty());
  EXPECT_TRUE(first.kept.empty());

  // The user's doing: a listed panel edited (a byte appended: same name,
  // another size), a listed one replaced by a link to a file elsewhere, and
  // a file of their own with a panel's name that no render wrote.
  std::ofstream(dir / "panels" / "chaotic_fraction_1.png", std::ios::app | std::ios::binary) << 'x';
  const fs::path elsewhere = dir.string() + "-elsewhere.pdf";
  std::ofstream(elsewhere, std::ios::binary) << "not a figure";
  fs::remove(dir / "panels" / "chaotic_fraction_0.pdf");
  fs::create_symlink(elsewhere, dir / "panels" / "chaotic_fraction_0.pdf");
  std::ofstream(dir / "panels" / "megno_mean_0.png", std::ios::binary) << "mine";

  const AtlasRenderSummary second =
      RenderAtlasDirectory(dir, SmallRender({"mle_mean"}, {FigureFormat::kPng}));
  // 1 layer × 2 panels and the atlas, as PNG.
  ASSERT_EQ(second.written.size(), 3u);
  // Of the 10 − 3 = 7 the first wrote and the second did not, the two the
  // user touched stay; the other 5 (every PDF, the other layer's PNG) go.
  const std::set<fs::path> removed(second.removed.begin(), second.removed.end());
  const std::set<fs::path> expected_removed = {
      dir / "atlas.pdf", dir / "panels" / "mle_mean_0.pdf", dir / "panels" / "mle_mean_1.pdf",
      dir / "panels" / "chaotic_fraction_0.png", dir / "panels" / "chaotic_fraction_1.pdf"};
  EXPECT_EQ(removed, expected_removed);
  for (const fs::path& path : expected_removed) EXPECT_FALSE(fs::exists(path)) << path;
  // Kept, in the order of their names, each with why.
  ASSERT_EQ(second.kept.size(), 2u);
  EXPECT_EQ(second.kept[0].path, dir / "panels" / "chaotic_fraction_0.pdf");
  EXPECT_NE(second.kept[0].why.find("symbolic link"), std::string::npos) << second.kept[0].why;
  EXPECT_EQ(second.kept[1].path, dir / "panels" / "chaotic_fraction_1.png");
  EXPECT_EQ(second.kept[1].why, "changed since the render that wrote it");
  // The link is still a link, and what it points to is untouched.
  EXPECT_TRUE(fs::is_symlink(dir / "panels" / "chaotic_fraction_0.pdf"));
  EXPECT_EQ(FileBytes(elsewhere), "not a figure");
  EXPECT_EQ(FileBytes(dir / "panels" / "megno_mean_0.png"), "mine");

  // figures.json lists exactly the second render's files, each with the
  // size and digest of its bytes on disk, and what drew them.
  std::map<std::string, std::pair<std::uint64_t, std::string>> expected;
  for (const fs::path& path : second.written) {
    const std::string bytes = FileBytes(path);
    expected[path.lexically_relative(dir).string()] = {bytes.size(), Fnv1a64Hex(bytes)};
  }
  EXPECT_EQ(ListedFiles(dir), expected);
  EXPECT_TRUE(expected.contains("panels/mle_mean_1.png"));
  const nlohmann::json json = nlohmann::json::parse(FileBytes(dir / "figures.json"));
  EXPECT_EQ(json["layers"], nlohmann::json::array({"mle_mean"}));
  EXPECT_EQ(json["formats"], nlohmann::json::array({"png"}));
  EXPECT_EQ(json["dpi"], 50);
  EXPECT_EQ(json["columns"], 3);     // the default
  EXPECT_EQ(json["width_pt"], 504);  // the default 7 in

  // A third render forgets the kept ones: they are the user's now.
  const AtlasRenderSummary third =
      RenderAtlasDirectory(dir, SmallRender({"chaotic_fraction"}, {FigureFormat::kPng}));
  EXPECT_TRUE(third.kept.empty());
  EXPECT_EQ(third.removed.size(), 2u);  // mle_mean_0.png and mle_mean_1.png
  EXPECT_TRUE(fs::is_symlink(dir / "panels" / "chaotic_fraction_0.pdf"));
  fs::remove_all(dir);
  fs::remove(elsewhere);
}

TEST(FigureList, AListedNameTheRendererDoesNotMakeIsNeverTouched) {
  const fs::path dir = FreshDirectory("foreign_names");
  WriteResult(dir);
  fs::create_directories(dir / "panels" / "sub");
  // Files a hand-made record lists with their true sizes and digests, each
  // outside what a render writes: not in DIR or DIR/panels, not a drawable
  // layer, not the renderer's spelling of a panel or a format.
  // The one outside DIR is named for this process, as DIR is.
  const std::string outside = "../" + dir.filename().string() + "_outside.png";
  const std::vector<std::string> names = {"notes.txt",
                                          outside,
                                          "panels/sub/mle_mean_0.png",
                                          "panels/regime_0.png",
                                          "panels/mle_mean_00.png",
                                          "atlas.PNG",
                                          "panels/atlas.png",
                                          "mle_mean_0.png"};
  nlohmann::json files = nlohmann::json::object();
  for (const std::string& name : names) {
    EXPECT_FALSE(IsRenderedFigureName(name)) << name;
    std::ofstream(dir / name, std::ios::binary) << "user's " << name;
    const std::string bytes = FileBytes(dir / name);
    files[name] = {{"bytes", bytes.size()}, {"fnv1a64", Fnv1a64Hex(bytes)}};
  }
  const nlohmann::json record = {{"layers", {"mle_mean"}},
                                 {"skipped_layers", nlohmann::json::array()},
                                 {"formats", {"png"}},
                                 {"width_pt", 504},
                                 {"dpi", 50},
                                 {"columns", 3},
                                 {"files", files}};
  std::ofstream(dir / "figures.json", std::ios::binary) << record.dump();
  const AtlasRenderSummary summary =
      RenderAtlasDirectory(dir, SmallRender({"megno_mean"}, {FigureFormat::kSvg}));
  EXPECT_TRUE(summary.removed.empty());
  EXPECT_TRUE(summary.kept.empty());
  for (const std::string& name : names) EXPECT_TRUE(fs::exists(dir / name)) << name;
  // The renderer's own names, for contrast (ricci_1: a component's column).
  for (const char* name : {"atlas.svg", "panels/mle_mean_12.pdf", "panels/ricci_1_0.png"})
    EXPECT_TRUE(IsRenderedFigureName(name)) << name;
  EXPECT_EQ(PanelFigureName("mle_mean", 1, FigureFormat::kPdf), "panels/mle_mean_1.pdf");
  EXPECT_EQ(AtlasFigureName(FigureFormat::kSvg), "atlas.svg");
  fs::remove(dir / outside);
  fs::remove_all(dir);
}

TEST(FigureList, AMalformedListStopsTheRenderBeforeItDrawsOrRemovesAnything) {
  const fs::path dir = FreshDirectory("malformed");
  WriteResult(dir);
  RenderAtlasDirectory(dir, SmallRender({"mle_mean"}, {FigureFormat::kPng}));
  const std::string figure = FileBytes(dir / "atlas.png");
  // Not JSON at all, then JSON of another shape (a negative size).
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"files": {"atlas.png": )", "not valid JSON"},
      {R"({"layers": [], "skipped_layers": [], "formats": [], "width_pt": 504, "dpi": 50,
           "columns": 3, "files": {"atlas.png": {"bytes": -1, "fnv1a64": "0"}}})",
       "not the record of a render's figures"}};
  for (const auto& [text, why] : cases) {
    std::ofstream(dir / "figures.json", std::ios::binary) << text;
    try {
      RenderAtlasDirectory(dir, SmallRender({"chaotic_fraction"}, {FigureFormat::kPdf}));
      ADD_FAILURE() << "expected a RenderError for " << text;
    } catch (const RenderError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
      EXPECT_NE(message.find((dir / "figures.json").string() + ": " + why), std::string::npos)
          << message;
    }
    // Nothing drawn, nothing removed, the record as it was.
    EXPECT_FALSE(fs::exists(dir / "panels" / "chaotic_fraction_0.pdf"));
    EXPECT_EQ(FileBytes(dir / "atlas.png"), figure);
    EXPECT_TRUE(fs::exists(dir / "panels" / "mle_mean_1.png"));
    EXPECT_EQ(FileBytes(dir / "figures.json"), text);
  }
  fs::remove_all(dir);
}

TEST(AtlasFigure, SubtitleNamesTheEnergyTimeEnsembleAndIntegrator) {
  SweepConfig config;
  config.energy = {1.5};
  config.time = 200;
  config.samples = 16;
  config.integrator = "lie_poisson4";
  config.dt = 0.01;
  EXPECT_EQ(AtlasSubtitle(config),
            "h = 1.5, T = 200, 16 samples per cell, lie_poisson4 (dt = 0.01)");
  // An adaptive method: its tolerances, not its first step; one sample; a
  // negative energy with a true minus sign.
  config.energy = {-0.25};
  config.time = 60;
  config.samples = 1;
  config.integrator = "dopri5";
  config.rtol = 1e-9;
  config.atol = 1e-12;
  EXPECT_EQ(AtlasSubtitle(config),
            "h = \u22120.25, T = 60, 1 sample per cell, dopri5 (rtol = 1e-09, atol = 1e-12)");
}

TEST(AtlasFigure, TheResultsSubtitleIsDrawnUnderTheTitle) {
  // The test result's config is the default one but for its grid and μ.
  const fs::path dir = FreshDirectory("subtitle");
  WriteResult(dir);
  const AtlasFigureOptions options = AtlasFigureOptionsFromResult(dir);
  EXPECT_EQ(options.subtitle, "h = 1.5, T = 200, 16 samples per cell, lie_poisson6 (dt = 0.05)");
  const AtlasFigure figure =
      ComposeAtlasFigure(ReadAtlasResult(dir), options, std::make_shared<const Font>());
  // At 7 in, in one line at 7.5 pt, between the title (9 pt) and the panels.
  const auto line = std::find_if(figure.texts.begin(), figure.texts.end(),
                                 [&](const PlacedText& t) { return t.text == options.subtitle; });
  ASSERT_NE(line, figure.texts.end());
  EXPECT_EQ(line->size, 7.5);
  ASSERT_EQ(figure.texts.front().size, 9);  // the title, drawn first
  EXPECT_GE(line->box.y, figure.texts.front().box.bottom());
  EXPECT_LE(line->box.bottom(), figure.panels.front().at.y);
  fs::remove_all(dir);
}

TEST(AtlasFigure, FormatsMu) {
  EXPECT_EQ(FormatMu(Vec3(1, 0, 0)), "\u03bc = (1, 0, 0)");
  EXPECT_EQ(FormatMu(Vec3(-0.5, 0, 2)), "\u03bc = (\u22120.5, 0, 2)");
}

}  // namespace
}  // namespace atlas
