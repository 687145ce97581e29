// Each slice's energy drift over all the samples that ran (the manifest's
// `slices` and the run's report), and the count of blown-up slices under a
// body's onset that the onset maps hatch, checked against the cells
// evaluated here, one by one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "sweep/config/cell_setup.h"
#include "sweep/config/config.h"
#include "sweep/evaluation/cell.h"
#include "sweep/results/result.h"
#include "tests/atlas/run_atlas.h"

namespace {

namespace fs = std::filesystem;
using atlas::testing::RunAtlas;
using atlas::testing::Slurp;
using atlas::testing::TempPath;

// One panel, 3 slices of 4 × 4 cells, 4 samples of T = 20. The drifts of
// its samples span 1e-9 to 2e-3 (larger at higher energy): at a bound of
// 1e-6 some samples of most slices blow up and others do not, so that some
// onsets rest on a blown-up slice and some do not.
constexpr char kConfig[] =
    "[grid]\nnx = 4\nny = 4\n[body]\nmu = [[1, 0, 0]]\n"
    "[ensemble]\nsamples = 4\nenergy = [0.5, 1.5, 3.0]\n"
    "[integration]\ntime = 20\nblowup_energy_drift = 1e-6\n[layers]\nbalance = false\n";

TEST(SliceDrift, EverySliceReportsItsWorstDriftOverEverySampleThatRan) {
  const std::string config_path = TempPath("drift.toml"), out = TempPath("drift");
  std::ofstream(config_path) << kConfig;
  const auto r = RunAtlas("run " + config_path + " --out " + out + " --no-render --force");
  ASSERT_EQ(r.status, 0) << r.err;
  atlas::SweepConfig config;
  std::string error;
  ASSERT_TRUE(atlas::LoadSweepConfig(kConfig, "drift.toml", {}, &config, &error)) << error;
  const nlohmann::json manifest = nlohmann::json::parse(Slurp(out + "/manifest.json"));
  const nlohmann::json& slices = manifest.at("slices");
  ASSERT_EQ(slices.size(), 3u);

  atlas::CellEvaluator evaluator(config);
  const int off_surface = atlas::CategoryCode(atlas::Col("sample_status"), "off_surface");
  const atlas::ResultTable table = atlas::LoadResult(out);
  int over_in_all = 0, hatched = 0, unhatched = 0;
  // Each body's slices with a blown-up sample, and whether its onset came.
  std::vector<int> blown(16, 0), under_onset(16, 0);
  std::vector<bool> onset_seen(16, false);
  for (int e = 0; e < 3; ++e) {
    double worst = 0;
    std::int64_t ran = 0, over = 0;
    for (int j = 0; j < 4; ++j) {
      for (int i = 0; i < 4; ++i) {
        const atlas::CellResult cell =
            evaluator.Evaluate({.panel = 0, .energy = e, .i = i, .j = j});
        for (int s = 0; s < config.samples; ++s) {
          if (cell.GetSample(atlas::Col("sample_status"), s) == off_surface) continue;
          ++ran;
          const double drift = cell.GetSample(atlas::Col("sample_energy_drift"), s);
          if (std::isnan(drift) || drift > 1e-6) ++over;
          if (!std::isnan(drift)) worst = std::max(worst, drift);
        }
        // The onset rests on the slices up to the first whose lower bound
        // exceeds analysis.onset_fraction = 0.1.
        const int body = j * 4 + i;
        const bool blew_up = cell.Get(atlas::Col("n_blowup")) > 0;
        blown[body] += blew_up;
        if (!onset_seen[body]) under_onset[body] += blew_up;
        if (cell.Get(atlas::Col("chaotic_fraction_lower")) > 0.1) onset_seen[body] = true;
      }
    }
    const nlohmann::json& slice = slices[static_cast<std::size_t>(e)];
    EXPECT_EQ(slice.at("panel"), 0);
    EXPECT_EQ(slice.at("energy_index"), e);
    EXPECT_EQ(slice.at("energy_absolute").get<double>(),
              config.energy[static_cast<std::size_t>(e)]);
    EXPECT_EQ(slice.at("energy_drift_max").get<double>(), worst);  // the same doubles
    EXPECT_EQ(slice.at("samples").get<std::int64_t>(), ran);
    EXPECT_EQ(slice.at("samples_over_drift").get<std::int64_t>(), over);
    over_in_all += static_cast<int>(over);
    // The report names the slice, its worst drift and its count.
    char line[160];
    std::snprintf(line, sizeof line,
                  "h = %g: energy drift at most %.3g over %lld samples, %lld over",
                  config.energy[static_cast<std::size_t>(e)], worst, static_cast<long long>(ran),
                  static_cast<long long>(over));
    EXPECT_NE(r.err.find(line), std::string::npos) << r.err;
  }
  EXPECT_GT(over_in_all, 0);  // the bound is met: the count is not trivially 0
  for (int j = 0; j < 4; ++j) {
    for (int i = 0; i < 4; ++i) {
      const int body = j * 4 + i;
      for (int e = 0; e < 3; ++e) {  // over-energy columns: the same in every slice's row
        const atlas::CellKey key{.panel = 0, .energy = e, .i = i, .j = j};
        EXPECT_EQ(table.Get(atlas::Col("onset_blowup_slices"), key), under_onset[body]);
        EXPECT_EQ(table.Get(atlas::Col("blowup_slices"), key), blown[body]);
      }
      (under_onset[body] > 0 ? hatched : unhatched) += 1;
    }
  }
  // The config was chosen so that both occur: the hatch marks some onsets.
  EXPECT_GT(hatched, 0);
  EXPECT_GT(unhatched, 0);
}

}  // namespace
