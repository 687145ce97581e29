// Uses the installed core library from another project: integrates the
// Kovalevskaya top (I1 = I2 = 2 I3, μ = (c, 0, 0)) with the 6th-order
// Lie–Poisson splitting, follows its four integrals and computes the maximal
// Lyapunov exponent on the same trajectory. Exits 1 if an integral drifts,
// so the CI build of this example also checks that the library works.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/indicators.h"
#include "core/invariants.h"
#include "core/model.h"

int main() {
  const atlas::Body body{{2, 2, 1}, {1, 0, 0}};
  const atlas::State x0 = atlas::MakeState({0.3, 0.2, 0.5}, {0.6, 0, 0.8});

  atlas::IndicatorOptions options;
  options.indicators = atlas::IndicatorSet::None().Add(atlas::Indicator::kMle);
  options.integrator.name = "lie_poisson6";
  options.integrator.dt = 0.005;
  options.time = 100.0;
  atlas::IndicatorEngine engine(options);

  atlas::InvariantMonitor monitor(body, x0);
  const atlas::StepObserver observe = [&](const atlas::Orbit& o, double) { monitor.Observe(o.x); };
  const atlas::IndicatorReport report = engine.Run(body, x0, &observe);
  if (!report.ok()) {
    std::fprintf(stderr, "orbit failed: %s\n", report.failure.c_str());
    return 1;
  }
  std::printf("regime %s, MLE over T = %g: %.3e\n", std::string(atlas::Regime(body)).c_str(),
              report.time, report.mle);
  // The 6th-order splitting at dt = 0.005 keeps every integral to ~1e-12
  // over T = 100; 1e-9 is a margin that a broken build would still fail.
  int failures = 0;
  for (const auto& track : monitor.tracks()) {
    const double drift = track.max_abs_drift / std::max(1.0, std::abs(track.initial));
    std::printf("%-12s initial % .12f  max relative drift %.2e\n",
                std::string(atlas::InvariantName(track.invariant)).c_str(), track.initial, drift);
    if (!(drift < 1e-9)) ++failures;
  }
  if (monitor.tracks().size() != 4) ++failures;  // energy, casimir, area, kovalevskaya
  return failures == 0 ? 0 : 1;
}
