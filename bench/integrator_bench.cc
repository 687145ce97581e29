// Cost per orbit-step of every integrator, with and without one tangent
// vector, beside two plain odeint RK4 baselines in the same binary:
// - the fair one: runge_kutta4 on a fixed-size std::array<double, 6> with
//   the right-hand side written inline and 1/I precomputed (what a careful
//   first program would do, at -O3);
// - the former one on std::vector<double> (heap state, division per call),
//   kept and labelled as such;
// and the batched kernel (core/batch.h): a group of orbits of one body in
// SIMD lockstep, one tangent each, at every instruction-set level this CPU
// runs. Counter ns_per_orbit_step: CPU ns per step of one orbit; and the
// core's clock measured the same way (BM_ClockDependentAdds).
#include <benchmark/benchmark.h>

#include <array>
#include <boost/numeric/odeint.hpp>
#include <string>
#include <vector>

#include "core/batch.h"
#include "core/integrator.h"

namespace atlas {
namespace {

const Body kBody{{1.0, 1.7, 0.6}, {0.3, -0.2, 0.9}};
const State kX0 = MakeState({0.3, 0.2, 0.5}, {0.6, 0, 0.8});
constexpr int kStepsPerIteration = 1000;

void SetStepCounter(benchmark::State& state, double orbit_steps) {
  // Inverted rate: ns per orbit-step (CPU time).
  state.counters["ns_per_orbit_step"] = benchmark::Counter(
      orbit_steps * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_Integrator(benchmark::State& state, const std::string& name, int tangents) {
  auto integrator = MakeIntegrator({name, 0.01, 1e-10, 1e-12}, nullptr);
  Orbit orbit(kX0, tangents);
  orbit.tangents.setOnes();
  long steps = 0;
  const StepObserver count = [&](const Orbit&, double) { ++steps; };
  const bool adaptive = FindIntegrator(name)->adaptive;
  for (auto _ : state) {
    // Adaptive methods: count their accepted steps at rtol 1e-10.
    integrator->Advance(kBody, orbit, kStepsPerIteration * 0.01, adaptive ? &count : nullptr);
    if (!adaptive) steps += kStepsPerIteration;
    benchmark::DoNotOptimize(orbit.x.data());
    orbit.x = kX0;  // stay on the same orbit
    orbit.tangents.setOnes();
  }
  SetStepCounter(state, static_cast<double>(steps));
}

// The batched kernel at a level: 16 orbits (the default ensemble) a step
// after another, one tangent each; near kX0, so that each lane's arithmetic
// is the scalar benchmark's.
void BM_Batched(benchmark::State& state, int order, IsaLevel level) {
  if (!IsaLevelAvailable(level)) {
    state.SkipWithError("level not available on this CPU");
    return;
  }
  std::vector<Orbit> start;
  for (int k = 0; k < 16; ++k) {
    Orbit o(kX0, 1);
    o.x[0] += 1e-3 * k;
    o.tangents.setOnes();
    start.push_back(o);
  }
  std::vector<Orbit> orbits = start;
  for (auto _ : state) {
    AdvanceBatch(kBody, order, 0.01, orbits, kStepsPerIteration * 0.01, level);
    benchmark::DoNotOptimize(orbits.data());
    orbits = start;
  }
  state.counters["lanes"] = BatchLanes(level);
  SetStepCounter(state, static_cast<double>(state.iterations()) * kStepsPerIteration *
                            static_cast<double>(start.size()));
}

// The Euler–Poisson right-hand side written plainly: Ω' = I⁻¹(IΩ × Ω + μ × Γ),
// Γ' = Γ × Ω, with the three reciprocals of I computed once.
struct PlainRhs {
  double a1, a2, a3;  // (I2 − I3)/I1, (I3 − I1)/I2, (I1 − I2)/I3
  double inv1, inv2, inv3;
  double m1, m2, m3;
  explicit PlainRhs(const Body& b)
      : a1((b.inertia[1] - b.inertia[2]) / b.inertia[0]),
        a2((b.inertia[2] - b.inertia[0]) / b.inertia[1]),
        a3((b.inertia[0] - b.inertia[1]) / b.inertia[2]),
        inv1(1 / b.inertia[0]),
        inv2(1 / b.inertia[1]),
        inv3(1 / b.inertia[2]),
        m1(b.mu[0]),
        m2(b.mu[1]),
        m3(b.mu[2]) {}
  template <typename X>
  void operator()(const X& x, X& f, double) const {
    f[0] = a1 * x[1] * x[2] + inv1 * (m2 * x[5] - m3 * x[4]);
    f[1] = a2 * x[2] * x[0] + inv2 * (m3 * x[3] - m1 * x[5]);
    f[2] = a3 * x[0] * x[1] + inv3 * (m1 * x[4] - m2 * x[3]);
    f[3] = x[4] * x[2] - x[5] * x[1];
    f[4] = x[5] * x[0] - x[3] * x[2];
    f[5] = x[3] * x[1] - x[4] * x[0];
  }
};

// The fair baseline: odeint runge_kutta4 on std::array<double, 6>.
void BM_PlainOdeintRk4Array(benchmark::State& state) {
  using Array = std::array<double, 6>;
  const PlainRhs rhs(kBody);
  boost::numeric::odeint::runge_kutta4<Array> stepper;
  Array x;
  for (auto _ : state) {
    std::copy(kX0.data(), kX0.data() + 6, x.begin());
    for (int n = 0; n < kStepsPerIteration; ++n) stepper.do_step(rhs, x, n * 0.01, 0.01);
    benchmark::DoNotOptimize(x.data());
  }
  SetStepCounter(state, static_cast<double>(state.iterations()) * kStepsPerIteration);
}
BENCHMARK(BM_PlainOdeintRk4Array);

// The former baseline: runge_kutta4 on std::vector<double>, dividing by I
// in the right-hand side (flatters the others by 1.8–2.6×).
void BM_PlainOdeintRk4VectorFormer(benchmark::State& state) {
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
  for (auto _ : state) {
    for (int n = 0; n < kStepsPerIteration; ++n) stepper.do_step(rhs, x, n * 0.01, 0.01);
    benchmark::DoNotOptimize(x.data());
    std::copy(kX0.data(), kX0.data() + 6, x.begin());
  }
  SetStepCounter(state, static_cast<double>(state.iterations()) * kStepsPerIteration);
}
BENCHMARK(BM_PlainOdeintRk4VectorFormer);

// The core's clock while the benchmarks run: a chain of dependent integer
// adds, one per cycle on every x86-64 core since the P6, so adds per ns is
// GHz. Beside the ns above it shows a slow host as one (counter ghz), and
// turns ns into cycles per orbit-step (`make bench` prints both).
void BM_ClockDependentAdds(benchmark::State& state) {
#if defined(__x86_64__)
  constexpr long kAdds = 1 << 24;
  long x = 0;
  for (auto _ : state) {
    for (long i = 0; i < kAdds; i += 8) {
      asm volatile(
          "add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\t"
          "add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0"
          : "+r"(x));
    }
  }
  benchmark::DoNotOptimize(x);
  state.counters["ghz"] = benchmark::Counter(static_cast<double>(state.iterations()) * kAdds * 1e-9,
                                             benchmark::Counter::kIsRate);
#else
  state.SkipWithError("the dependent-add clock is written for x86-64");
#endif
}
BENCHMARK(BM_ClockDependentAdds);

#define ATLAS_INTEGRATOR_BENCHMARKS(name)                                     \
  BENCHMARK_CAPTURE(BM_Integrator, name##_no_tangent, std::string(#name), 0); \
  BENCHMARK_CAPTURE(BM_Integrator, name##_one_tangent, std::string(#name), 1)
ATLAS_INTEGRATOR_BENCHMARKS(rk4);
ATLAS_INTEGRATOR_BENCHMARKS(dopri5);
ATLAS_INTEGRATOR_BENCHMARKS(rkf78);
ATLAS_INTEGRATOR_BENCHMARKS(lie_poisson2);
ATLAS_INTEGRATOR_BENCHMARKS(lie_poisson4);
ATLAS_INTEGRATOR_BENCHMARKS(lie_poisson6);

#define ATLAS_BATCHED_BENCHMARKS(order)                                                         \
  BENCHMARK_CAPTURE(BM_Batched, lie_poisson##order##_one_tangent_baseline, order,               \
                    IsaLevel::kBaseline);                                                       \
  BENCHMARK_CAPTURE(BM_Batched, lie_poisson##order##_one_tangent_avx2, order, IsaLevel::kAvx2); \
  BENCHMARK_CAPTURE(BM_Batched, lie_poisson##order##_one_tangent_avx512, order, IsaLevel::kAvx512)
ATLAS_BATCHED_BENCHMARKS(2);
ATLAS_BATCHED_BENCHMARKS(4);
ATLAS_BATCHED_BENCHMARKS(6);

}  // namespace
}  // namespace atlas
