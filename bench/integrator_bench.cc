// Cost per step of every integrator, with and without one tangent vector,
// beside a plain odeint RK4 on std::vector<double> (the baseline).
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <boost/numeric/odeint.hpp>

#include "core/integrator.h"

namespace atlas {
namespace {

const Body kBody{{1.0, 1.7, 0.6}, {0.3, -0.2, 0.9}};
const State kX0 = MakeState({0.3, 0.2, 0.5}, {0.6, 0, 0.8});
constexpr int kStepsPerIteration = 1000;

void BM_Integrator(benchmark::State& state, const std::string& name, int tangents) {
  auto integrator = MakeIntegrator({name, 0.01, 1e-10, 1e-12}, nullptr);
  Orbit orbit(kX0, tangents);
  orbit.tangents.setOnes();
  long steps = 0;
  const StepObserver count = [&](const Orbit&, double) { ++steps; };
  const bool adaptive = name == "dopri5" || name == "rkf78";
  for (auto _ : state) {
    // Adaptive methods: count their accepted steps at rtol 1e-10.
    integrator->Advance(kBody, orbit, kStepsPerIteration * 0.01, adaptive ? &count : nullptr);
    if (!adaptive) steps += kStepsPerIteration;
    benchmark::DoNotOptimize(orbit.x.data());
    orbit.x = kX0;  // stay on the same orbit
    orbit.tangents.setOnes();
  }
  // Inverted rate: seconds per step, printed with an SI prefix (e.g. 85n).
  state.counters["s_per_step"] = benchmark::Counter(
      static_cast<double>(steps), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// The baseline: the Euler–Poisson right-hand side written plainly and odeint's
// runge_kutta4 on std::vector<double>, as a first program would do it.
void BM_PlainOdeintRk4(benchmark::State& state) {
  using Vector = std::vector<double>;
  const double I1 = kBody.inertia[0], I2 = kBody.inertia[1], I3 = kBody.inertia[2];
  const double m1 = kBody.mu[0], m2 = kBody.mu[1], m3 = kBody.mu[2];
  auto rhs = [&](const Vector& x, Vector& f, double) {
    f[0] = ((I2 - I3) * x[1] * x[2] + m2 * x[5] - m3 * x[4]) / I1;
    f[1] = ((I3 - I1) * x[2] * x[0] + m3 * x[3] - m1 * x[5]) / I2;
    f[2] = ((I1 - I2) * x[0] * x[1] + m1 * x[4] - m2 * x[3]) / I3;
    f[3] = x[4] * x[2] - x[5] * x[1];
    f[4] = x[5] * x[0] - x[3] * x[2];
    f[5] = x[3] * x[1] - x[4] * x[0];
  };
  boost::numeric::odeint::runge_kutta4<Vector> stepper;
  Vector x(kX0.data(), kX0.data() + 6);
  long steps = 0;
  for (auto _ : state) {
    for (int n = 0; n < kStepsPerIteration; ++n) stepper.do_step(rhs, x, n * 0.01, 0.01);
    benchmark::DoNotOptimize(x.data());
    std::copy(kX0.data(), kX0.data() + 6, x.begin());
    steps += kStepsPerIteration;
  }
  // Inverted rate: seconds per step, printed with an SI prefix (e.g. 85n).
  state.counters["s_per_step"] = benchmark::Counter(
      static_cast<double>(steps), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

BENCHMARK(BM_PlainOdeintRk4);
#define ATLAS_INTEGRATOR_BENCHMARKS(name)                                                   \
  BENCHMARK_CAPTURE(BM_Integrator, name##_no_tangent, std::string(#name), 0);               \
  BENCHMARK_CAPTURE(BM_Integrator, name##_one_tangent, std::string(#name), 1)
ATLAS_INTEGRATOR_BENCHMARKS(rk4);
ATLAS_INTEGRATOR_BENCHMARKS(dopri5);
ATLAS_INTEGRATOR_BENCHMARKS(rkf78);
ATLAS_INTEGRATOR_BENCHMARKS(lie_poisson2);
ATLAS_INTEGRATOR_BENCHMARKS(lie_poisson4);
ATLAS_INTEGRATOR_BENCHMARKS(lie_poisson6);

}  // namespace
}  // namespace atlas
