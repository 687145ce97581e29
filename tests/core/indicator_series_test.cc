// The convergence series MLE(t), FLI(t), MEGNO(t), GALI(t): one entry per
// renormalisation and one at T, each the value a run ending there reports.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/indicators.h"

namespace atlas {
namespace {

// A generic heavy top on an orbit of its chaotic sea (λ ≈ 0.13).
const Body kChaoticBody{{1, 2, 3}, {1, 1, 1}};
State InitialState() { return MakeState({0.5, 0.3, 0.8}, Vec3(0.3, 0.5, -0.8).normalized()); }

IndicatorOptions Options(const std::string& list, const std::string& integrator, double time) {
  IndicatorOptions options;
  std::string error;
  EXPECT_TRUE(ParseIndicatorList(list, &options.indicators, &error)) << error;
  options.integrator.name = integrator;
  options.time = time;
  options.record_history = true;
  return options;
}

TEST(IndicatorSeries, LastEntryIsTheReportBitForBit) {
  for (const char* integrator : {"lie_poisson4", "dopri5"}) {
    IndicatorOptions options = Options("mle,fli,megno,gali", integrator, 40);
    IndicatorEngine engine(options);
    const IndicatorReport r = engine.Run(kChaoticBody, InitialState());
    ASSERT_TRUE(r.ok()) << r.failure;
    const IndicatorSeries s = r.Series();
    // τ = 1 over T = 40: renormalisations at 1, …, 39 and the end at 40.
    ASSERT_EQ(s.size(), 40u) << integrator;
    EXPECT_EQ(s.mle.back(), r.mle) << integrator;
    EXPECT_EQ(s.fli.back(), r.fli) << integrator;
    EXPECT_EQ(s.megno.back(), r.megno) << integrator;
    EXPECT_EQ(s.megno_y.back(), r.megno_y) << integrator;
    EXPECT_EQ(s.gali.back(), r.gali.gali) << integrator;
    EXPECT_EQ(s.t.back(), r.time) << integrator;
  }
}

TEST(IndicatorSeries, EntryAtTIsTheReportOfARunEndingAtT) {
  // Fixed step, dt = 0.01 dividing τ and T: the run to T = 20 takes the very
  // steps of the first half of the run to T = 40, so entry 19 (t = 20) of the
  // long run's series is the short run's report, bit for bit.
  IndicatorEngine long_engine(Options("mle,fli,megno", "lie_poisson4", 40));
  IndicatorEngine short_engine(Options("mle,fli,megno", "lie_poisson4", 20));
  const IndicatorReport full = long_engine.Run(kChaoticBody, InitialState());
  const IndicatorReport half = short_engine.Run(kChaoticBody, InitialState());
  ASSERT_TRUE(full.ok() && half.ok());
  const IndicatorSeries s = full.Series();
  ASSERT_EQ(s.size(), 40u);
  EXPECT_DOUBLE_EQ(s.t[19], 20.0);  // t_k = kτ, k = 20 (index 19), up to the rounding of n·h
  EXPECT_EQ(s.mle[19], half.mle);
  EXPECT_EQ(s.fli[19], half.fli);
  EXPECT_EQ(s.megno[19], half.megno);
  EXPECT_EQ(s.megno_y[19], half.megno_y);
}

TEST(IndicatorSeries, MleIsMissingWithinTheTransientAndFliNeverFalls) {
  IndicatorOptions options = Options("mle,fli", "lie_poisson4", 30);
  options.transient = 5;
  IndicatorEngine engine(options);
  const IndicatorReport r = engine.Run(kChaoticBody, InitialState());
  ASSERT_TRUE(r.ok()) << r.failure;
  const IndicatorSeries s = r.Series();
  ASSERT_EQ(s.size(), 30u);
  for (std::size_t k = 0; k < s.size(); ++k) {
    // The exponent accumulates from the renormalisation at t = 5 on: none
    // yet at t ≤ 5 (0/0 would be meaningless), a number after.
    if (s.t[k] <= 5 + 1e-9) {
      EXPECT_TRUE(std::isnan(s.mle[k])) << "t = " << s.t[k];
    } else {
      EXPECT_TRUE(std::isfinite(s.mle[k])) << "t = " << s.t[k];
    }
    // FLI is a running supremum: it can only grow.
    if (k > 0) {
      EXPECT_GE(s.fli[k], s.fli[k - 1]) << "t = " << s.t[k];
    }
    // Not asked for: MEGNO and GALI are missing.
    EXPECT_TRUE(std::isnan(s.megno[k]));
    EXPECT_TRUE(std::isnan(s.gali[k]));
  }
}

TEST(IndicatorSeries, EmptyWithoutHistory) {
  IndicatorOptions options = Options("mle", "lie_poisson4", 10);
  options.record_history = false;
  IndicatorEngine engine(options);
  EXPECT_EQ(engine.Run(kChaoticBody, InitialState()).Series().size(), 0u);
}

}  // namespace
}  // namespace atlas
