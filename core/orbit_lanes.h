// The fixed-step indicator run of the splitting for batch lanes
// (T = lanes::Lanes<…>, the batch of `atlas run`, core/batch.h): the scalar
// IndicatorEngine::Run (core/indicators.cc, `atlas orbit`) repeated lane-wise
// operation for operation. The same schedule of N steps of h = T/N with its
// events — a renormalisation every `renormalize_every` steps and at the end
// of the transient, an RQA sample every `sample_every` steps, and N — taken
// as the engine takes them: one integrator call per span between events,
// with the hand-over of (Ω, δΩ) at each (see RunLanes). After every step it
// updates FLI and MEGNO from ln |δ| (core/tangent_growth.h) and the energy
// drift; at the events it checks the state, samples and renormalises.
// Everything a lane computes depends on that lane's input only, so a batch
// lane is bitwise the scalar run of its initial condition.//
// An orbit that becomes non-finite (at an event, as the scalar engine sees
// it) is recorded there — its time, state and samples so far — and the lane
// is parked on a harmless state for the rest of the batch; so are the lanes
// a group has no orbit for (`live` = 0). The scalar engine stops instead.
#ifndef ATLAS_CORE_ORBIT_LANES_H_
#define ATLAS_CORE_ORBIT_LANES_H_

#include <algorithm>
#include <array>
#include <cmath>

#include "core/fixed_steps.h"
#include "core/lane_math.h"
#include "core/lanes.h"
#include "core/splitting_kernel.h"
#include "core/tangent_growth.h"

namespace atlas::splitting {

// What every lane of a run shares.
struct LaneJob {
  SplitPlan plan;
  long steps = 0;  // N
  double h = 0;    // T/N
  long renormalize_every = 1;
  long transient_step = 0;  // 0: no transient
  double transient = 0;     // its time, for the start of the measurement
  long sample_every = 1;
  bool tangents = false;     // accumulate ln |δ| at the renormalisations (MLE)
  bool watch_steps = false;  // FLI and MEGNO: ln |δ| after every step
  bool sampling = false;     // (Ω, Γ) at t = 0 and every sample_every steps
  bool energy = false;       // max over the steps of |H(x_n) − H(x_0)|
  double initial_tangent[6] = {1, 0, 0, 0, 0, 0};  // δ(0) = (δΩ, δΓ), unit
  // The engine's segments between events (see RunLanes), of steps ≤ dt; or
  // (AdvanceBatch, as the integrator's Advance) every step h.
  bool engine_segments = true;
  double dt = 0;
};

// The inputs and outputs of one group of W lanes, structure of arrays:
// component c of lane l at [c·W + l].
struct LaneGroup {
  const double* x0 = nullptr;           // [6][W] (Ω, Γ)
  const double* tangent0 = nullptr;     // [6][W] each lane's δ(0), or null: job.initial_tangent
  const unsigned char* live = nullptr;  // [W]: 0 = no orbit in this lane
  double* samples = nullptr;            // [sample][6][W], if sampling
  // Per lane, at T or at the event where the lane's orbit failed:
  double* final_x = nullptr;               // [6][W]
  double* final_tangent = nullptr;         // [6][W] δ = (δΩ, δΓ), if not null
  double* time = nullptr;                  // [W]
  long* failed_at = nullptr;               // [W]: the step of the failing event, or −1
  long* samples_taken = nullptr;           // [W]
  double* log_sum = nullptr;               // [W] Σ ln |δ| at the measured renormalisations
  double* log_final = nullptr;             // [W] ln |δ(T)| since the last renormalisation
  double* fli = nullptr;                   // [W]
  double* megno_y = nullptr;               // [W] Y(T)
  double* megno_integral = nullptr;        // [W] Σ h Y(t_k)
  double* energy_drift = nullptr;          // [W]
  unsigned char* energy_finite = nullptr;  // [W]
  // The same for every lane (the schedule's):
  bool measuring = false;
  double measure_start = 0;
  double last_step_time = 0;  // the time of the last step taken
};

inline namespace ATLAS_LANES_ISA {
namespace lanes_internal {

template <typename T>
T LoadLanes(const double* p) {
  if constexpr (lanes::kWidthOf<T> == 1) {
    return *p;
  } else {
    return T::Load(p);
  }
}

template <typename T>
void StoreLanes(const T& v, double* p) {
  if constexpr (lanes::kWidthOf<T> == 1) {
    *p = v;
  } else {
    v.Store(p);
  }
}

// H = ½⟨IΩ, Ω⟩ − ⟨μ, Γ⟩ summed in the order of model.h's Energy.
template <typename T>
T EnergyOf(const SplitPlan& plan, const T* omega, const T* g) {
  T kinetic = 0.0, potential = 0.0;
  for (int i = 0; i < 3; ++i) {
    kinetic = kinetic + plan.inertia[i] * omega[i] * omega[i];
    potential = potential + plan.mu[i] * g[i];
  }
  return 0.5 * kinetic - potential;
}

// d/dt ln|δ| = ⟨δ, Jδ⟩/⟨δ, δ⟩ at (Ω, Γ), δ = (δΩ, δΓ): model.h's
// TangentLogRate, operation for operation.
template <typename T>
T LogRateOf(const SplitPlan& plan, const T* w, const T* g, const T* delta) {
  const double I1 = plan.inertia[0], I2 = plan.inertia[1], I3 = plan.inertia[2];
  const double a1 = (I2 - I3) / I1, a2 = (I3 - I1) / I2, a3 = (I1 - I2) / I3;
  const T *d = delta, *e = delta + 3;
  const double* m = plan.mu;
  const T geo = a1 * d[0] * (w[2] * d[1] + w[1] * d[2]) + a2 * d[1] * (w[2] * d[0] + w[0] * d[2]) +
                a3 * d[2] * (w[1] * d[0] + w[0] * d[1]);
  const T ext = d[0] * (m[1] * e[2] - m[2] * e[1]) / I1 + d[1] * (m[2] * e[0] - m[0] * e[2]) / I2 +
                d[2] * (m[0] * e[1] - m[1] * e[0]) / I3;
  const T pull = e[0] * (g[1] * d[2] - g[2] * d[1]) + e[1] * (g[2] * d[0] - g[0] * d[2]) +
                 e[2] * (g[0] * d[1] - g[1] * d[0]);
  T norm2 = 0.0;
  for (int i = 0; i < 6; ++i) norm2 = norm2 + delta[i] * delta[i];
  return (geo + ext + pull) / norm2;
}

}  // namespace lanes_internal

template <typename Axes, typename T, typename Tangents>
void RunLanes(const LaneJob& job, LaneGroup& out, Tangents& tangents) {
  using lanes_internal::LoadLanes;
  using lanes_internal::StoreLanes;
  using M = lanes::Mask<T>;
  constexpr int W = lanes::kWidthOf<T>;
  const SplitPlan& plan = job.plan;
  NoAttitude none;

  // M = IΩ; the first tangent is δ(0) = (I δΩ(0), δΓ(0)), the others the hooks'.
  T m[3], g[3];
  for (int i = 0; i < 3; ++i) {
    m[i] = plan.inertia[i] * LoadLanes<T>(out.x0 + i * W);
    g[i] = LoadLanes<T>(out.x0 + (3 + i) * W);
    if (out.tangent0 != nullptr) {
      tangents[0].dm[i] = plan.inertia[i] * LoadLanes<T>(out.tangent0 + i * W);
      tangents[0].dg[i] = LoadLanes<T>(out.tangent0 + (3 + i) * W);
    } else {
      tangents[0].dm[i] = T(plan.inertia[i] * job.initial_tangent[i]);
      tangents[0].dg[i] = T(job.initial_tangent[3 + i]);
    }
  }
  // Lanes without an orbit, and failed ones, turn slowly about e3 forever.
  M dead = M(false);
  if constexpr (W > 1) {
    for (int l = 0; l < W; ++l) {
      if (!out.live[l]) dead.set_lane(l, true);
    }
  }
  auto park = [&] {
    if constexpr (W > 1) {
      for (int i = 0; i < 3; ++i) {
        const double unit = i == 2 ? 1.0 : 0.0;
        m[i] = lanes::Select(dead, T(0.0), m[i]);
        g[i] = lanes::Select(dead, T(unit), g[i]);
        for (auto& d : tangents) {
          d.dm[i] = lanes::Select(dead, T(0.0), d.dm[i]);
          d.dg[i] = lanes::Select(dead, T(unit), d.dg[i]);
        }
      }
    }
  };
  park();

  // H(x_0) per lane, from the initial condition as given (model.h's Energy).
  T energy0 = 0.0;
  if (job.energy) {
    T omega0[3], gamma0[3];
    for (int i = 0; i < 3; ++i) {
      omega0[i] = LoadLanes<T>(out.x0 + i * W);
      gamma0[i] = LoadLanes<T>(out.x0 + (3 + i) * W);
    }
    energy0 = lanes_internal::EnergyOf(plan, omega0, gamma0);
  }
  TangentGrowth<T> growth;
  T log_sum = 0.0;
  bool measuring = !(job.transient > 0);
  double measure_start = 0.0;
  T drift = 0.0;
  M energy_bad = M(false);
  long samples = 0;
  auto store_sample = [&](const T* omega, const T* gamma) {
    double* at = out.samples + samples * 6 * W;
    for (int i = 0; i < 3; ++i) {
      StoreLanes(omega[i], at + i * W);
      StoreLanes(gamma[i], at + (3 + i) * W);
    }
    ++samples;
  };
  if (job.sampling) {
    T omega0[3], gamma0[3];
    for (int i = 0; i < 3; ++i) {
      omega0[i] = LoadLanes<T>(out.x0 + i * W);
      gamma0[i] = LoadLanes<T>(out.x0 + (3 + i) * W);
    }
    store_sample(omega0, gamma0);
  }
  for (int l = 0; l < W; ++l) out.failed_at[l] = -1;

  // Ω = M/I, δΩ = I⁻¹ δM and |δ| of the first tangent.
  auto omega_of = [&](T* omega) {
    for (int i = 0; i < 3; ++i) omega[i] = m[i] / plan.inertia[i];
  };
  auto omega_form = [&](const Tangent<T>& d, T* delta) {
    for (int i = 0; i < 3; ++i) {
      delta[i] = plan.inverse_inertia[i] * d.dm[i];
      delta[3 + i] = d.dg[i];
    }
  };
  auto tangent_norm = [&](const Tangent<T>& d) {
    T delta[6];
    omega_form(d, delta);
    return PairedNorm6(delta);
  };
  // L' of the first tangent (for MEGNO's Hermite rule).
  auto log_rate = [&] {
    T omega[3], delta[6];
    omega_of(omega);
    omega_form(tangents[0], delta);
    return lanes_internal::LogRateOf(plan, omega, g, delta);
  };
  if (job.watch_steps) {
    // L'(0) from the initial condition and δ(0) as given, as the engine's Start.
    T omega0[3], gamma0[3], delta0[6];
    for (int i = 0; i < 3; ++i) {
      omega0[i] = LoadLanes<T>(out.x0 + i * W);
      gamma0[i] = LoadLanes<T>(out.x0 + (3 + i) * W);
    }
    for (int i = 0; i < 6; ++i) {
      delta0[i] =
          out.tangent0 != nullptr ? LoadLanes<T>(out.tangent0 + i * W) : T(job.initial_tangent[i]);
    }
    growth.SetStartRate(lanes_internal::LogRateOf(plan, omega0, gamma0, delta0));
  }
  // What the integrator last handed over (Store): Ω = M/I and the first
  // tangent as (δΩ, δΓ) = (I⁻¹δM, δΓ). The engine measures, samples and
  // reports these, not M and δM.
  T omega[3], stored[6];
  auto store = [&] {
    omega_of(omega);
    omega_form(tangents[0], stored);
  };
  store();
  // Lane l's state (and first tangent) where it ended: the last hand-over.
  auto record_end = [&](int l, double t) {
    out.time[l] = t;
    out.samples_taken[l] = samples;
    for (int i = 0; i < 3; ++i) {
      out.final_x[i * W + l] = lanes::LaneOf(omega[i], l);
      out.final_x[(3 + i) * W + l] = lanes::LaneOf(g[i], l);
    }
    if (out.final_tangent != nullptr) {
      for (int i = 0; i < 6; ++i) out.final_tangent[i * W + l] = lanes::LaneOf(stored[i], l);
    }
  };
  // Records lane l's orbit as failed at step n.
  auto record_failure = [&](int l, long n, double t) {
    out.failed_at[l] = n;
    record_end(l, t);
  };

  const long steps = job.steps;
  const double h = job.h;
  bool stopped = false;
  double last_step_time = 0.0;  // where MEGNO's ⟨Y⟩ ends
  // The schedule of the engine (core/indicators.cc): from event to event —
  // a renormalisation, the end of the transient, a sample, N — one call of
  // the integrator's Advance over the span n_next·h − n·h, i.e. that span's
  // ⌈span/dt⌉ steps of span/⌈span/dt⌉ (within an ulp of h, not always h),
  // with the step times n·h + k·h_seg; at each event the integrator hands
  // over (Ω, δΩ) = (M/I, I⁻¹δM) and takes back (IΩ, IδΩ), rounded both ways.
  long n = 0;
  while (n < steps && !stopped) {
    long next = std::min(steps, (n / job.renormalize_every + 1) * job.renormalize_every);
    next = std::min(next, (n / job.sample_every + 1) * job.sample_every);
    if (job.transient_step > n) next = std::min(next, job.transient_step);
    const double t0 = static_cast<double>(n) * h;
    long segment_steps = next - n;
    double step = h;
    if (job.engine_segments) {
      const double span = static_cast<double>(next) * h - t0;
      segment_steps = FixedStepCount(span, job.dt);
      step = span / static_cast<double>(segment_steps);
    }
    for (long k = 1; k <= segment_steps; ++k) {
      Step<Axes>(plan, step, m, g, tangents, none);
      const double t = t0 + static_cast<double>(k) * step;
      last_step_time = t;
      if (job.watch_steps) {
        growth.Observe(lanes::Log(tangent_norm(tangents[0])), t, step, log_rate());
      }
      if (job.energy) {
        T omega[3];
        omega_of(omega);
        const T e = lanes_internal::EnergyOf(plan, omega, g);
        const T d = lanes::Abs(e - energy0);
        // std::fmax: a NaN d leaves it; a parked lane's energy is not its orbit's.
        const M alive = !dead;
        drift = lanes::Select((d > drift) & alive, d, drift);
        energy_bad = energy_bad | ((!lanes::IsFinite(e)) & alive);
      }
    }
    n = next;
    const double t = static_cast<double>(n) * h;
    // The hand-over to the engine (Store) and back (the next Advance's Load).
    store();
    for (int i = 0; i < 3; ++i) {
      m[i] = plan.inertia[i] * omega[i];
      tangents[0].dm[i] = plan.inertia[i] * stored[i];
    }
    const bool sample = n % job.sample_every == 0;
    const bool renormalize = n % job.renormalize_every == 0 || n == job.transient_step;
    // An event: the orbit must be finite here (state, and the tangents that are watched).
    M finite = lanes::IsFinite(omega[0]);
    for (int i = 0; i < 3; ++i) {
      finite = finite & lanes::IsFinite(omega[i]) & lanes::IsFinite(g[i]);
    }
    if (job.tangents || job.watch_steps) {
      for (int i = 0; i < 6; ++i) finite = finite & lanes::IsFinite(stored[i]);
    }
    if constexpr (W == 1) {
      if (!finite) {
        record_failure(0, n, t);
        stopped = true;
        break;
      }
    } else {
      const M failing = (!finite) & (!dead);
      if (lanes::AnyOf(failing)) {
        for (int l = 0; l < W; ++l) {
          if (lanes::LaneOf(failing, l)) record_failure(l, n, t);
        }
        dead = dead | failing;
        park();
        // The parked lanes' hand-over too (the live ones keep theirs), so
        // that no NaN sends the group down the general sine's path.
        T parked_omega[3], parked[6];
        omega_of(parked_omega);
        omega_form(tangents[0], parked);
        for (int i = 0; i < 3; ++i) omega[i] = lanes::Select(dead, parked_omega[i], omega[i]);
        for (int i = 0; i < 6; ++i) stored[i] = lanes::Select(dead, parked[i], stored[i]);
      }
    }
    if (sample && job.sampling) store_sample(omega, g);
    if (renormalize && n < steps) {
      // Column 0 as LyapunovAccumulator::Renormalize does it, on (δΩ, δΓ):
      // δ ← δ/|δ|. Without tangents to measure, the carried one is only kept
      // bounded.
      const T norm = PairedNorm6(stored);
      for (int i = 0; i < 3; ++i) {
        tangents[0].dm[i] = plan.inertia[i] * (stored[i] / norm);
        tangents[0].dg[i] = stored[3 + i] / norm;
      }
      if (job.tangents) {
        const T log_norm = lanes::Log(norm);
        growth.Renormalized(log_norm);
        if (measuring) {
          log_sum = log_sum + log_norm;
        } else if (growth_internal::TransientReached(t, job.transient)) {
          measuring = true;  // the growth up to here was the transient's
          measure_start = t;
        }
      }
    }
  }

  // What the lanes reached at the last hand-over (a failed lane keeps what
  // record_failure wrote).
  const T log_final = job.tangents ? lanes::Log(PairedNorm6(stored)) : T(0.0);
  const double end = static_cast<double>(steps) * h;
  for (int l = 0; l < W; ++l) {
    if (out.failed_at[l] < 0) record_end(l, end);
  }
  StoreLanes(log_sum, out.log_sum);
  StoreLanes(log_final, out.log_final);
  StoreLanes(growth.fli, out.fli);
  StoreLanes(growth.megno_y, out.megno_y);
  StoreLanes(growth.megno_integral, out.megno_integral);
  StoreLanes(drift, out.energy_drift);
  for (int l = 0; l < W; ++l) out.energy_finite[l] = !lanes::LaneOf(energy_bad, l);
  out.measuring = measuring;
  out.measure_start = measure_start;
  out.last_step_time = last_step_time;
}

}  // namespace ATLAS_LANES_ISA
}  // namespace atlas::splitting

#endif  // ATLAS_CORE_ORBIT_LANES_H_
