#include "core/batch.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "core/indicators.h"
#include "core/integrator.h"
#include "core/model.h"

namespace atlas {
namespace {

// Bitwise equality of doubles (NaN included), with a message naming the place.
void ExpectSameBits(double a, double b, const std::string& where) {
  EXPECT_EQ(std::bit_cast<std::uint64_t>(a), std::bit_cast<std::uint64_t>(b))
      << where << ": " << a << " vs " << b;
}

// Initial conditions of one body: the first few are ordinary, one spins fast
// enough (|Ω| ~ 40) that its rotation angles exceed 1/4 per substep, so its
// lanes take the general sine and cosine while the others take the series.
std::vector<State> Ensemble(int count) {
  std::vector<State> x0;
  for (int k = 0; k < count; ++k) {
    const double a = 0.37 * k + 0.1;
    const Vec3 gamma = Vec3(std::cos(a), std::sin(a), 0.3 * std::cos(2 * a)).normalized();
    const double speed = k % 5 == 3 ? 40.0 : 0.4 + 0.05 * k;
    x0.push_back(MakeState(speed * Vec3(std::sin(1.3 * a), 0.5, std::cos(0.7 * a)), gamma));
  }
  return x0;
}

const Body kGeneric{{1.0, 1.7, 0.6}, {0.3, -0.2, 0.9}};
const Body kSymmetric{{2.0, 2.0, 1.0}, {1.0, 0.0, 0.0}};   // c_j = 0: one rotation skipped
const Body kThinDisc{{1.0, 0.05, 1.02}, {0.0, 0.0, 1.0}};  // I2 tiny: large angles
// I3 the largest moment: the rotations about axes 0 and 2 (a default-atlas cell, x = 1.2, y = 2).
const Body kHeavyThirdAxis{{1.0, 1.2, 2.0}, {1.0, 0.0, 0.0}};

struct BatchCase {
  std::string name;
  Body body;
  int order;
};

class AdvanceBatchTest : public ::testing::TestWithParam<BatchCase> {};

TEST_P(AdvanceBatchTest, EveryLevelAndWidthEqualsTheScalarIntegratorBitForBit) {
  const BatchCase& c = GetParam();
  auto scalar =
      MakeIntegrator({"lie_poisson" + std::to_string(c.order), 0.01, 1e-10, 1e-12}, nullptr);
  // 1, a partial group, one group of 16 exactly, and more than two groups.
  for (int count : {1, 5, 16, 37}) {
    std::vector<Orbit> expected;
    for (const State& x0 : Ensemble(count)) {
      Orbit o(x0, 1);
      o.tangents.col(0) << 1, -0.5, 0.25, 0.1, 0.2, -0.3;
      expected.push_back(o);
    }
    std::vector<Orbit> start = expected;
    for (Orbit& o : expected) scalar->Advance(c.body, o, 20.0);  // 2000 steps
    for (IsaLevel level : AvailableIsaLevels()) {
      std::vector<Orbit> batch = start;
      AdvanceBatch(c.body, c.order, 0.01, batch, 20.0, level);
      for (int k = 0; k < count; ++k) {
        const std::string where = c.name + " " + std::string(IsaLevelName(level)) +
                                  " n=" + std::to_string(count) + " orbit " + std::to_string(k);
        for (int i = 0; i < 6; ++i) {
          ExpectSameBits(batch[k].x[i], expected[k].x[i], where + " x");
          ExpectSameBits(batch[k].tangents(i, 0), expected[k].tangents(i, 0), where + " δ");
        }
        EXPECT_EQ(batch[k].t, expected[k].t);
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Bodies, AdvanceBatchTest,
                         ::testing::Values(BatchCase{"generic2", kGeneric, 2},
                                           BatchCase{"generic4", kGeneric, 4},
                                           BatchCase{"generic6", kGeneric, 6},
                                           BatchCase{"symmetric4", kSymmetric, 4},
                                           BatchCase{"thin_disc4", kThinDisc, 4},
                                           BatchCase{"heavy_third_axis4", kHeavyThirdAxis, 4}),
                         [](const auto& info) { return info.param.name; });

// The energy drift of orbits without a tangent (the kernel steps the state
// alone), against the scalar integrator's Advance with an observer of
// Energy after every step: the orbit and its drift bit for bit, for a
// partial group and 19 orbits (a full group of 16 and a masked one), with a
// NaN orbit and one whose energy overflows (|Ω| ~ 1e154) among them.
TEST(AdvanceBatch, EnergyDriftOfOrbitsWithoutTangentsEqualsTheScalarObserverBitForBit) {
  const Body& body = kHeavyThirdAxis;
  auto scalar = MakeIntegrator({"lie_poisson4", 0.01, 1e-10, 1e-12}, nullptr);
  std::vector<State> x0 = Ensemble(19);
  x0[2][4] = NAN;
  x0[17] = MakeState({1e154, 2e154, -1e154}, {0, 0.6, 0.8});
  std::vector<Orbit> expected;
  std::vector<EnergyDrift> expected_drift;
  for (const State& x : x0) {
    Orbit o(x);
    EnergyDrift drift;
    const double h = Energy(body, x.data());
    const StepObserver observer = [&](const Orbit& at, double) {
      const double e = Energy(body, at.x.data());
      if (!std::isfinite(e)) drift.finite = false;
      drift.max = std::fmax(drift.max, std::fabs(e - h));
    };
    scalar->Advance(body, o, 20.0, &observer);  // 2000 steps
    expected.push_back(o);
    expected_drift.push_back(drift);
  }
  EXPECT_FALSE(expected_drift[2].finite);   // NaN from the start
  EXPECT_FALSE(expected_drift[17].finite);  // H overflows
  EXPECT_TRUE(expected_drift[0].finite);
  EXPECT_GT(expected_drift[0].max, 0.0);  // a drift to compare, not the initial 0
  for (IsaLevel level : AvailableIsaLevels()) {
    for (int count : {5, 19}) {
      std::vector<Orbit> batch;
      for (int k = 0; k < count; ++k) batch.emplace_back(x0[k]);
      std::vector<EnergyDrift> drifts(count);
      AdvanceBatch(body, 4, 0.01, batch, 20.0, level, drifts);
      for (int k = 0; k < count; ++k) {
        const std::string where = std::string(IsaLevelName(level)) + " n=" + std::to_string(count) +
                                  " orbit " + std::to_string(k);
        for (int i = 0; i < 6; ++i) ExpectSameBits(batch[k].x[i], expected[k].x[i], where + " x");
        ExpectSameBits(drifts[k].max, expected_drift[k].max, where + " drift");
        EXPECT_EQ(drifts[k].finite, expected_drift[k].finite) << where;
      }
    }
  }
}

TEST(BatchLevels, BaselineIsAlwaysThereAndLanesAreWholeVectors) {
  const std::vector<IsaLevel> levels = AvailableIsaLevels();
  ASSERT_FALSE(levels.empty());
  EXPECT_EQ(levels.front(), IsaLevel::kBaseline);
  EXPECT_EQ(BestIsaLevel(), levels.back());
  // Native widths: 2 doubles (SSE2), 4 (AVX2), 8 (AVX-512).
  const int width[] = {2, 4, 8};
  for (IsaLevel level : levels) {
    EXPECT_EQ(BatchLanes(level) % width[static_cast<int>(level)], 0) << IsaLevelName(level);
  }
}

TEST(BatchOptions, ReadsTheEnvironment) {
  BatchOptions options;
  std::string error;
  ::setenv("ATLAS_BATCH", "off", 1);
  ASSERT_TRUE(BatchOptions::FromEnvironment(&options, &error)) << error;
  EXPECT_FALSE(options.enabled);
  ::setenv("ATLAS_BATCH", "baseline", 1);
  ASSERT_TRUE(BatchOptions::FromEnvironment(&options, &error)) << error;
  EXPECT_TRUE(options.enabled);
  EXPECT_EQ(options.ResolvedLevel(), IsaLevel::kBaseline);
  ::setenv("ATLAS_BATCH", "sse9", 1);
  EXPECT_FALSE(BatchOptions::FromEnvironment(&options, &error));
  EXPECT_NE(error.find("ATLAS_BATCH=sse9"), std::string::npos) << error;
  ::unsetenv("ATLAS_BATCH");
  ASSERT_TRUE(BatchOptions::FromEnvironment(&options, &error));
  EXPECT_TRUE(options.enabled);
  EXPECT_EQ(options.ResolvedLevel(), BestIsaLevel());
}

// Every field the sweep reads from a report, bit for bit.
void ExpectSameReport(const IndicatorReport& a, const IndicatorReport& b,
                      const std::string& where) {
  EXPECT_EQ(a.failure, b.failure) << where;
  ExpectSameBits(a.time, b.time, where + " time");
  for (int i = 0; i < 6; ++i) ExpectSameBits(a.final_state[i], b.final_state[i], where + " x(T)");
  // The drift up to the failure, too: a parked lane must not add to it.
  ExpectSameBits(a.energy_drift, b.energy_drift, where + " energy drift");
  EXPECT_EQ(a.energy_finite, b.energy_finite) << where;
  if (!a.ok() || !b.ok()) return;
  ExpectSameBits(a.mle, b.mle, where + " mle");
  ExpectSameBits(a.fli, b.fli, where + " fli");
  ExpectSameBits(a.megno, b.megno, where + " megno");
  ExpectSameBits(a.megno_y, b.megno_y, where + " megno_y");
  EXPECT_EQ(a.rqa.samples, b.rqa.samples) << where;
  ExpectSameBits(a.rqa.epsilon, b.rqa.epsilon, where + " rqa ε");
  ExpectSameBits(a.rqa.rr, b.rqa.rr, where + " rqa rr");
  ExpectSameBits(a.rqa.det, b.rqa.det, where + " rqa det");
  ExpectSameBits(a.rqa.lam, b.rqa.lam, where + " rqa lam");
  ExpectSameBits(a.rqa.rte, b.rqa.rte, where + " rqa rte");
  EXPECT_EQ(a.gali.k, b.gali.k) << where;
  ExpectSameBits(a.gali.gali, b.gali.gali, where + " gali");
  ExpectSameBits(a.gali.alignment_time, b.gali.alignment_time, where + " gali alignment time");
  EXPECT_EQ(a.gali.aligned, b.gali.aligned) << where;
  ExpectSameBits(a.gali.threshold, b.gali.threshold, where + " gali threshold");
}

struct EngineCase {
  std::string name;
  std::string indicators;
  double transient;
  int gali_k = 2;  // GaliOptions::k, if "gali" is listed
};

// The bodies of the engine's batch: the generic one, and cells of the
// default atlas's two panels (μ = e1, μ = e3: zero components of μ), with
// I3 the largest moment (the rotation axes (j, k) = (0, 2), the plan the
// generic body does not take) and with I1 = I2 (a skipped rotation). A
// lane run that kept the kernel's state in its members once moved the
// tangents of exactly these, at AVX2 and AVX-512 only, while the state
// itself stayed bitwise right.
const std::pair<std::string, Body> kEngineBodies[] = {
    {"generic", kGeneric},
    {"mu_e1_x1.1_y0.5", Body{{1.0, 1.1, 0.5}, {1.0, 0.0, 0.0}}},
    {"mu_e1_x1_y2", Body{{1.0, 1.0, 2.0}, {1.0, 0.0, 0.0}}},
    {"mu_e1_x1.2_y2", Body{{1.0, 1.2, 2.0}, {1.0, 0.0, 0.0}}},
    {"mu_e3_x1.2_y2", Body{{1.0, 1.2, 2.0}, {0.0, 0.0, 1.0}}},
};

// RunBatch of the engine, under every available level, for 1, 3 and 19
// orbits (a full group of 16 and 3 in a masked one), each report bit for
// bit the scalar Run's.
void ExpectBatchEqualsScalar(IndicatorEngine& engine, const Body& body, const std::string& name) {
  const IndicatorOptions& options = engine.options();
  std::vector<State> x0 = Ensemble(19);  // a full group of 16 and 3 in a masked one
  // Orbits that fail: a NaN from the start (the first event) and one so fast
  // (|Ω| ~ 1e154) that its energy overflows, and with tangents their growth
  // too (the rotations keep the state itself finite).
  x0[2][4] = NAN;
  x0[17] = MakeState({1e154, 2e154, -1e154}, {0, 0.6, 0.8});
  std::vector<IndicatorReport> expected;
  for (const State& x : x0) expected.push_back(engine.Run(body, x));
  EXPECT_FALSE(expected[2].ok());
  EXPECT_FALSE(expected[17].energy_finite);
  if (options.indicators.NeedsTangents()) {
    EXPECT_FALSE(expected[17].ok());
  }
  EXPECT_TRUE(expected[0].ok()) << expected[0].failure;
  for (IsaLevel level : AvailableIsaLevels()) {
    BatchOptions batch;
    batch.level = level;
    for (int count : {1, 3, 19}) {
      const std::vector<IndicatorReport> reports =
          engine.RunBatch(body, std::span<const State>(x0.data(), count), batch);
      ASSERT_EQ(reports.size(), static_cast<std::size_t>(count));
      for (int k = 0; k < count; ++k) {
        ExpectSameReport(reports[k], expected[k],
                         name + " " + std::string(IsaLevelName(level)) +
                             " n=" + std::to_string(count) + " orbit " + std::to_string(k));
      }
    }
  }
}

class RunBatchTest : public ::testing::TestWithParam<EngineCase> {};

TEST_P(RunBatchTest, EveryLevelEqualsTheScalarEngineMaskedAndBlownUpLanesIncluded) {
  const EngineCase& c = GetParam();
  IndicatorOptions options;
  std::string error;
  ASSERT_TRUE(ParseIndicatorList(c.indicators, &options.indicators, &error)) << error;
  options.time = 30;  // 1500 steps of 0.02, 30 renormalisations, 151 RQA samples
  options.integrator.dt = 0.02;
  options.transient = c.transient;
  options.rqa.sample_interval = 0.2;
  options.energy_drift = true;
  options.gali.k = c.gali_k;
  IndicatorEngine engine(options);
  ASSERT_TRUE(engine.Batchable());

  for (const auto& [body_name, body] : kEngineBodies) {
    ExpectBatchEqualsScalar(engine, body, c.name + " " + body_name);
  }
}

INSTANTIATE_TEST_SUITE_P(Selections, RunBatchTest,
                         ::testing::Values(EngineCase{"sweep", "mle,fli,megno,rqa", 0.0},
                                           EngineCase{"transient", "mle,megno", 5.0},
                                           EngineCase{"rqa_only", "rqa", 0.0},
                                           EngineCase{"fli_only", "fli", 0.0},
                                           // GALI's k vectors ride in the lanes, after
                                           // column 0 or alone, with a transient or not.
                                           EngineCase{"sweep_gali2", "mle,fli,megno,rqa,gali", 0.0},
                                           EngineCase{"gali3_only", "gali", 0.0, 3},
                                           EngineCase{"mle_gali4", "mle,gali", 5.0, 4}),
                         [](const auto& info) { return info.param.name; });

// GALI on the orbits of tests/core/gali_test.cc, long enough for the chaotic
// one to align: the generic heavy top from InitialState() is in its chaotic
// sea (λ ≈ 0.13, GALI_2 < 1e-12 by t ≈ 250, GALI_3 sooner), the
// Kovalevskaya top from there on a 2-torus (GALI_2 ≈ const, GALI_3 ∝ t⁻²:
// ~1e-5 at T, far above the threshold). Each batch also holds lanes that end
// early, a NaN one and a blown-up one, among lanes that run to T, 19 orbits
// in all (a full group of 16 and a masked one).
TEST(RunBatch, GaliOfAChaoticAndARegularOrbitEqualsTheScalarEngine) {
  const State start = MakeState({0.5, 0.3, 0.8}, Vec3(0.3, 0.5, -0.8).normalized());
  const Body chaotic{{1, 2, 3}, {1, 1, 1}}, kovalevskaya{{2, 2, 1}, {1, 0, 0}};
  std::vector<State> x0 = Ensemble(19);
  x0[0] = start;
  x0[2][4] = NAN;
  x0[17] = MakeState({1e154, 2e154, -1e154}, {0, 0.6, 0.8});
  for (int k : {2, 3}) {
    IndicatorOptions options;
    std::string error;
    ASSERT_TRUE(ParseIndicatorList("mle,gali", &options.indicators, &error)) << error;
    options.time = 300;  // 3·10⁴ steps of 0.01, 300 renormalisations
    options.gali.k = k;
    IndicatorEngine engine(options);
    ASSERT_TRUE(engine.Batchable());
    for (const bool regular : {false, true}) {
      const Body& body = regular ? kovalevskaya : chaotic;
      const std::string name =
          std::string(regular ? "regular" : "chaotic") + " k=" + std::to_string(k);
      std::vector<IndicatorReport> expected;
      for (const State& x : x0) expected.push_back(engine.Run(body, x));
      ASSERT_TRUE(expected[0].ok()) << expected[0].failure;
      EXPECT_EQ(expected[0].gali.aligned, !regular) << name << " GALI " << expected[0].gali.gali;
      if (!regular) {
        EXPECT_LT(expected[0].gali.alignment_time, 300.0) << name;
      }
      EXPECT_FALSE(expected[2].ok()) << name;
      EXPECT_FALSE(expected[17].ok()) << name;
      // Both stop at their first event (an RQA sample, t = Δs), the others run to T.
      EXPECT_LT(expected[2].time, 1.0) << name;
      EXPECT_LT(expected[17].time, 1.0) << name;
      EXPECT_EQ(expected[0].time, 300.0) << name;
      for (IsaLevel level : AvailableIsaLevels()) {
        BatchOptions batch;
        batch.level = level;
        const std::vector<IndicatorReport> reports = engine.RunBatch(body, x0, batch);
        ASSERT_EQ(reports.size(), x0.size());
        for (std::size_t n = 0; n < x0.size(); ++n) {
          ExpectSameReport(
              reports[n], expected[n],
              name + " " + std::string(IsaLevelName(level)) + " orbit " + std::to_string(n));
        }
      }
    }
  }
}

TEST(RunBatch, BatchingOffOrUnbatchableRunsOneByOne) {
  IndicatorOptions options;  // all indicators: the spectrum is not batchable
  options.time = 5;
  IndicatorEngine engine(options);
  EXPECT_FALSE(engine.Batchable());
  const std::vector<State> x0 = Ensemble(3);
  const std::vector<IndicatorReport> reports = engine.RunBatch(kGeneric, x0);
  for (int k = 0; k < 3; ++k) {
    const IndicatorReport alone = engine.Run(kGeneric, x0[k]);
    ExpectSameReport(reports[k], alone, "unbatchable orbit " + std::to_string(k));
    EXPECT_EQ(reports[k].lyapunov_spectrum, alone.lyapunov_spectrum);
  }
}

}  // namespace
}  // namespace atlas
