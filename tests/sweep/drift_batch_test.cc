// With the indicators off, a cell's ensemble runs through the batch
// (AdvanceBatch, the lanes with the energy drift alone) and gives the very
// samples of the scalar path (ATLAS_BATCH=off: each orbit alone with an
// observer of its energy), bit for bit, at every level.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/batch.h"
#include "sweep/evaluation/cell.h"
#include "sweep/results/cell_codec.h"

namespace atlas {
namespace {

constexpr CellKey kCell{.panel = 0, .i = 3, .j = 5};

// 19 samples: a full group of 16 and a masked one of 3 (AVX-512), two of 8
// and a masked one (baseline, AVX2). dt = 0.1 for drifts well above the
// rounding, so that a threshold between them splits the ensemble.
SweepConfig DriftOnlyConfig() {
  SweepConfig config;
  config.nx = config.ny = 8;
  config.samples = 19;
  config.dt = 0.1;
  config.time = 50.0;
  config.balance_layer = false;
  config.indicator_layer = false;
  return config;
}

// The cell with ATLAS_BATCH set to `batch` while its evaluator is built.
CellResult EvaluateWith(const SweepConfig& config, const std::string& batch) {
  ::setenv("ATLAS_BATCH", batch.c_str(), 1);
  CellEvaluator evaluator(config);
  ::unsetenv("ATLAS_BATCH");
  return evaluator.Evaluate(kCell);
}

std::uint64_t Bits(double x) { return std::bit_cast<std::uint64_t>(x); }

TEST(DriftOnlyBatch, EveryLevelGivesTheScalarSamplesBitForBit) {
  SweepConfig config = DriftOnlyConfig();
  // The threshold of a blow-up at the 10th smallest drift: 10 samples ok,
  // the 9 others blown up by their drift (the status is compared too).
  std::vector<double> drifts;
  const CellResult probe = EvaluateWith(config, "off");
  for (int s = 0; s < config.samples; ++s) {
    drifts.push_back(probe.GetSample(Col("sample_energy_drift"), s));
  }
  std::sort(drifts.begin(), drifts.end());
  ASSERT_LT(drifts[9], drifts[10]) << "the drifts must differ to split the ensemble";
  config.blowup_energy_drift = drifts[9];

  const CellResult scalar = EvaluateWith(config, "off");
  EXPECT_EQ(scalar.Get(Col("n_ok")), 10.0);
  EXPECT_EQ(scalar.Get(Col("n_blowup")), 9.0);
  for (IsaLevel level : AvailableIsaLevels()) {
    const std::string name(IsaLevelName(level));
    const CellResult batched = EvaluateWith(config, name);
    for (int s = 0; s < config.samples; ++s) {
      const std::string where = name + " sample " + std::to_string(s);
      EXPECT_EQ(Bits(batched.GetSample(Col("sample_energy_drift"), s)),
                Bits(scalar.GetSample(Col("sample_energy_drift"), s)))
          << where;
      EXPECT_EQ(batched.GetSample(Col("sample_status"), s),
                scalar.GetSample(Col("sample_status"), s))
          << where;
    }
    EXPECT_EQ(FormatCsvRow(batched), FormatCsvRow(scalar)) << name;
  }
}

}  // namespace
}  // namespace atlas
