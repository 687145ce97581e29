// The fixed-step indicator run of the splitting for batch lanes
// (T = lanes::Lanes<…>, the batch of `atlas run`, core/batch.h): a lane of
// the event driver (core/event_driver.h), walked over the same EventGrid as
// the scalar IndicatorEngine::Run (core/indicators/indicators.cc, `atlas orbit`) and
// repeating its arithmetic lane-wise, operation for operation. Between events
// (LaneRun::Advance) one integrator call per span, with FLI and MEGNO from
// ln |δ| (core/tangent_growth.h) and the energy drift after every step; at
// each event (LaneRun::Event) the hand-over of (Ω, δΩ), the check of the
// state, the sample and the renormalisation. Everything a lane computes
// depends on that lane's input only, so a batch lane is bitwise the scalar
// run of its initial condition.
//
// An observer's own vectors (GALI's k, core/gali.h) ride after the first
// tangent: the kernel steps them as it steps the first, each event hands them
// over as the scalar integrator does, and at every renormalisation each
// lane's are gathered into a 6 × k array and handed to the observer's scalar
// code (LaneGroup::renormalize_vectors), compiled once rather than per level,
// so that its norms, QR and rounding are the scalar run's own.
//
// With no tangent at all (Tangents = std::array<Tangent<T>, 0>: nothing
// reads δ, e.g. the energy drift alone) the kernel steps the state only,
// which is the same bits, since δ never feeds back into (M, Γ).
//
// An orbit that becomes non-finite (at an event, as the scalar engine sees
// it) is recorded there — its time, state and samples so far — and the lane
// is parked on a harmless state for the rest of the batch; so are the lanes
// a group has no orbit for (`live` = 0). The scalar engine stops instead.
#ifndef ATLAS_CORE_ORBIT_LANES_H_
#define ATLAS_CORE_ORBIT_LANES_H_

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

#include "core/event_driver.h"
#include "core/fixed_steps.h"
#include "core/lane_math.h"
#include "core/lanes.h"
#include "core/splitting_kernel.h"
#include "core/tangent_growth.h"

namespace atlas::splitting {

// The most vectors an observer may add (GALI's k ≤ 4, the leaf's dimension).
inline constexpr int kMaxLaneVectors = 4;

// Room for N tangents of which the first `count` are stepped: the kernel's
// loops over tangents (range-for, core/splitting_kernel.h) run to the count
// at run time, so that one instantiation serves every number of vectors, the
// unused slots untouched. A std::array<Tangent<T>, K> fixes the count at
// compile time instead (the first tangent alone: the default sweep's path).
template <typename T, int N>
struct LiveTangents {
  std::array<Tangent<T>, N> slots{};
  int count = N;
  Tangent<T>* begin() { return slots.data(); }
  Tangent<T>* end() { return slots.data() + count; }
  bool empty() const { return count == 0; }
  Tangent<T>& operator[](int i) { return slots[i]; }
  const Tangent<T>& operator[](int i) const { return slots[i]; }
};

// What every lane of a run shares.
struct LaneJob {
  SplitPlan plan;
  EventGrid grid;            // the events, in whole steps of h
  double h = 0;              // T/N
  double transient = 0;      // its time, for the start of the measurement
  bool tangents = false;     // accumulate ln |δ| at the renormalisations (MLE)
  bool watch_steps = false;  // FLI and MEGNO: ln |δ| after every step
  bool sampling = false;     // (Ω, Γ) at t = 0 and at every grid sample
  bool energy = false;       // max over the steps of |H(x_n) − H(x_0)|
  int vectors = 0;           // an observer's vectors after the first tangent (GALI's k), 0–4
  double initial_tangent[6] = {1, 0, 0, 0, 0, 0};  // δ(0) = (δΩ, δΓ), unit
  // The engine's segments between events (see LaneRun::Advance), of steps ≤ dt; or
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
  // The job's `vectors` (k of them) as (δΩ, δΓ), vector j's component c of
  // lane l at [(j·6 + c)·W + l]: at t = 0, and at T or where the lane failed.
  const double* vectors0 = nullptr;
  double* final_vectors = nullptr;
  // At every renormalisation, for each live lane: its vectors as a 6 × k
  // column-major array, normalised (and measured) in place by the observer.
  void (*renormalize_vectors)(void* context, int lane, double t, double* vectors) = nullptr;
  void* vectors_context = nullptr;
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

template <typename T>
void SetLane(T& v, int l, double x) {
  if constexpr (lanes::kWidthOf<T> == 1) {
    v = x;
  } else {
    v.set_lane(l, x);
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

// The tangents a LaneRun carries: how many it has room for, and how many it
// steps (fixed for a std::array, the count of a LiveTangents).
template <typename Tangents>
struct TangentSlots;

template <typename T, std::size_t K>
struct TangentSlots<std::array<Tangent<T>, K>> {
  static constexpr int kCapacity = static_cast<int>(K);
  static constexpr bool kFixed = true;
  static constexpr int Count(const std::array<Tangent<T>, K>&) { return static_cast<int>(K); }
};

template <typename T, int N>
struct TangentSlots<LiveTangents<T, N>> {
  static constexpr int kCapacity = N;
  static constexpr bool kFixed = false;
  static int Count(const LiveTangents<T, N>& tangents) { return tangents.count; }
};

// The kernel's step over a LiveTangents, flattened: its substeps, sines and
// cosines inlined into one loop over the live tangents (the rest of the run,
// the events and renormalisations, is compiled as usual).
template <typename Axes, typename T, int N>
__attribute__((flatten)) void FlatStep(const SplitPlan& plan, double h, T* m, T* g,
                                       LiveTangents<T, N>& tangents) {
  NoAttitude none;
  Step<Axes>(plan, h, m, g, tangents, none);
}

// W lanes of the splitting kernel (T = double: W = 1) as a lane of the event
// driver (core/event_driver.h): between events the kernel's steps, with FLI,
// MEGNO and the energy drift after each; at each event the hand-over, the
// check of the state, the sample and the renormalisation.
template <typename Axes, typename T, typename Tangents>
class LaneRun {
 public:
  using M = lanes::Mask<T>;
  static constexpr int W = lanes::kWidthOf<T>;
  // Whether the lanes step a first tangent at all (std::array<Tangent<T>, 0>: the state alone).
  static constexpr bool kCarriesTangent = TangentSlots<Tangents>::kCapacity > 0;
  // Room for the observer's vectors after the first tangent (LaneJob::vectors).
  static constexpr int kMaxVectors = kCarriesTangent ? TangentSlots<Tangents>::kCapacity - 1 : 0;

  LaneRun(const LaneJob& job, LaneGroup& out, Tangents& tangents)
      : job_(job), plan_(job.plan), out_(out), tangents_(tangents) {}

  void Start();
  void Advance(long n, long next);
  bool Event(const GridEvent& e);
  void Finish();

 private:
  T Load(const double* p) const { return lanes_internal::LoadLanes<T>(p); }
  // The observer's vectors this run steps: kMaxVectors, or a LiveTangents' count − 1.
  int Vectors() const { return kCarriesTangent ? TangentSlots<Tangents>::Count(tangents_) - 1 : 0; }
  // (Ω, Γ) of the lanes' initial conditions, as given.
  void LoadInitial(T* omega0, T* gamma0) const {
    for (int i = 0; i < 3; ++i) {
      omega0[i] = Load(out_.x0 + i * W);
      gamma0[i] = Load(out_.x0 + (3 + i) * W);
    }
  }
  void Park();
  void StoreSample(const T* omega, const T* gamma);
  // Ω = M/I, δΩ = I⁻¹ δM and |δ| of a tangent.
  void OmegaOf(const T* m, T* omega) const {
    for (int i = 0; i < 3; ++i) omega[i] = m[i] / plan_.inertia[i];
  }
  void OmegaForm(const Tangent<T>& d, T* delta) const {
    for (int i = 0; i < 3; ++i) {
      delta[i] = plan_.inverse_inertia[i] * d.dm[i];
      delta[3 + i] = d.dg[i];
    }
  }
  T TangentNorm(const Tangent<T>& d) const {
    T delta[6];
    OmegaForm(d, delta);
    return PairedNorm6(delta);
  }
  // L' of the first tangent (for MEGNO's Hermite rule).
  T LogRate(const T* m, const T* g, const Tangent<T>& d) const {
    T omega[3], delta[6];
    OmegaOf(m, omega);
    OmegaForm(d, delta);
    return lanes_internal::LogRateOf(plan_, omega, g, delta);
  }
  // What the integrator hands over (Store): Ω = M/I and the tangents as
  // (δΩ, δΓ) = (I⁻¹δM, δΓ). The engine measures, samples and reports these,
  // not M and δM.
  void Store() {
    OmegaOf(m_, omega_);
    if constexpr (kCarriesTangent) {
      OmegaForm(tangents_[0], stored_);
      for (int j = 0; j < Vectors(); ++j) OmegaForm(tangents_[1 + j], vectors_[j]);
    }
  }
  // What it takes back at the next call: δM = I δΩ of an observer's vectors.
  void LoadVectors() {
    if constexpr (kMaxVectors > 0) {
      for (int j = 0; j < Vectors(); ++j) {
        for (int i = 0; i < 3; ++i) {
          tangents_[1 + j].dm[i] = plan_.inertia[i] * vectors_[j][i];
          tangents_[1 + j].dg[i] = vectors_[j][3 + i];
        }
      }
    }
  }
  // What every step updates: FLI and MEGNO from ln |δ|, the energy drift.
  struct Watched {
    TangentGrowth<T> growth;
    T drift = 0.0;
    M energy_bad = M(false);
    double last_step_time = 0.0;  // where MEGNO's ⟨Y⟩ ends
  };
  // After each step, into w.
  void ObserveStep(const T* m, const T* g, const Tangents& tangents, double t, double step,
                   Watched& w) const;
  bool CheckFinite(long n, double t);
  void ParkHandOver();
  void Renormalize(double t);
  // The observer's vectors, lane by lane through its scalar code.
  void RenormalizeVectors(double t);
  // Lane l's state (and first tangent) where it ended: the last hand-over.
  void RecordEnd(int l, double t);

  const LaneJob& job_;
  const SplitPlan& plan_;
  LaneGroup& out_;
  Tangents& tangents_;
  NoAttitude none_;
  T m_[3], g_[3];      // M = IΩ and Γ
  M dead_ = M(false);  // lanes without an orbit, and failed ones
  T energy0_ = 0.0;    // H(x_0) per lane
  Watched watched_;
  T log_sum_ = 0.0;
  bool measuring_ = false;
  double measure_start_ = 0.0;
  long samples_ = 0;
  T omega_[3], stored_[6] = {};                      // the last hand-over (Store)
  T vectors_[kMaxVectors > 0 ? kMaxVectors : 1][6];  // and of the observer's vectors
};

template <typename Axes, typename T, typename Tangents>
void LaneRun<Axes, T, Tangents>::Start() {
  // M = IΩ; the first tangent is δ(0) = (I δΩ(0), δΓ(0)), the others the hooks'.
  for (int i = 0; i < 3; ++i) {
    m_[i] = plan_.inertia[i] * Load(out_.x0 + i * W);
    g_[i] = Load(out_.x0 + (3 + i) * W);
    if constexpr (kCarriesTangent) {
      if (out_.tangent0 != nullptr) {
        tangents_[0].dm[i] = plan_.inertia[i] * Load(out_.tangent0 + i * W);
        tangents_[0].dg[i] = Load(out_.tangent0 + (3 + i) * W);
      } else {
        tangents_[0].dm[i] = T(plan_.inertia[i] * job_.initial_tangent[i]);
        tangents_[0].dg[i] = T(job_.initial_tangent[3 + i]);
      }
      for (int j = 0; j < Vectors(); ++j) {
        tangents_[1 + j].dm[i] = plan_.inertia[i] * Load(out_.vectors0 + (6 * j + i) * W);
        tangents_[1 + j].dg[i] = Load(out_.vectors0 + (6 * j + 3 + i) * W);
      }
    }
  }
  if constexpr (W > 1) {
    for (int l = 0; l < W; ++l) {
      if (!out_.live[l]) dead_.set_lane(l, true);
    }
  }
  Park();
  T omega0[3], gamma0[3];
  LoadInitial(omega0, gamma0);
  // H(x_0) from the initial condition as given (model.h's Energy).
  if (job_.energy) energy0_ = lanes_internal::EnergyOf(plan_, omega0, gamma0);
  measuring_ = !(job_.transient > 0);
  if (job_.sampling) StoreSample(omega0, gamma0);
  for (int l = 0; l < W; ++l) out_.failed_at[l] = -1;
  if (kCarriesTangent && job_.watch_steps) {
    // L'(0) from the initial condition and δ(0) as given, as the engine's Start.
    T delta0[6];
    for (int i = 0; i < 6; ++i) {
      delta0[i] =
          out_.tangent0 != nullptr ? Load(out_.tangent0 + i * W) : T(job_.initial_tangent[i]);
    }
    watched_.growth.SetStartRate(lanes_internal::LogRateOf(plan_, omega0, gamma0, delta0));
  }
  Store();
}

// Lanes without an orbit, and failed ones, turn slowly about e3 forever.
template <typename Axes, typename T, typename Tangents>
void LaneRun<Axes, T, Tangents>::Park() {
  if constexpr (W > 1) {
    for (int i = 0; i < 3; ++i) {
      const double unit = i == 2 ? 1.0 : 0.0;
      m_[i] = lanes::Select(dead_, T(0.0), m_[i]);
      g_[i] = lanes::Select(dead_, T(unit), g_[i]);
      for (auto& d : tangents_) {
        d.dm[i] = lanes::Select(dead_, T(0.0), d.dm[i]);
        d.dg[i] = lanes::Select(dead_, T(unit), d.dg[i]);
      }
    }
  }
}

template <typename Axes, typename T, typename Tangents>
void LaneRun<Axes, T, Tangents>::StoreSample(const T* omega, const T* gamma) {
  double* at = out_.samples + samples_ * 6 * W;
  for (int i = 0; i < 3; ++i) {
    lanes_internal::StoreLanes(omega[i], at + i * W);
    lanes_internal::StoreLanes(gamma[i], at + (3 + i) * W);
  }
  ++samples_;
}

// From event n to event next, as the engine (core/indicators/indicators.cc): one call
// of the integrator's Advance over the span next·h − n·h, i.e. that span's
// ⌈span/dt⌉ steps of span/⌈span/dt⌉ (within an ulp of h, not always h),
// with the step times n·h + k·h_seg.
template <typename Axes, typename T, typename Tangents>
void LaneRun<Axes, T, Tangents>::Advance(long n, long next) {
  const double h = job_.h;
  const double t0 = static_cast<double>(n) * h;
  long segment_steps = next - n;
  double step = h;
  if (job_.engine_segments) {
    const double span = static_cast<double>(next) * h - t0;
    segment_steps = FixedStepCount(span, job_.dt);
    step = span / static_cast<double>(segment_steps);
  }
  // Everything the steps change, in locals for the span, as one function's
  // registers: stored to the members after every step, the doubles may alias
  // the plan's, which is then read again in every substep (2–3× slower);
  // stepped in place in the members, the tangents of some bodies (I3 the
  // largest moment) came out other bits at AVX2 and AVX-512
  // (tests/core/batch_test.cc).
  T m[3], g[3];
  for (int i = 0; i < 3; ++i) m[i] = m_[i], g[i] = g_[i];
  Tangents tangents = tangents_;
  Watched w = watched_;
  for (long k = 1; k <= segment_steps; ++k) {
    if constexpr (TangentSlots<Tangents>::kFixed) {
      Step<Axes>(plan_, step, m, g, tangents, none_);
    } else {
      FlatStep<Axes>(plan_, step, m, g, tangents);
    }
    const double t = t0 + static_cast<double>(k) * step;
    w.last_step_time = t;
    ObserveStep(m, g, tangents, t, step, w);
  }
  for (int i = 0; i < 3; ++i) m_[i] = m[i], g_[i] = g[i];
  tangents_ = tangents;
  watched_ = w;
}

template <typename Axes, typename T, typename Tangents>
void LaneRun<Axes, T, Tangents>::ObserveStep(const T* m, const T* g, const Tangents& tangents,
                                             double t, double step, Watched& w) const {
  if constexpr (kCarriesTangent) {
    if (job_.watch_steps) {
      const Tangent<T>& d = tangents[0];
      w.growth.Observe(lanes::Log(TangentNorm(d)), t, step, LogRate(m, g, d));
    }
  }
  if (job_.energy) {
    T omega[3];
    OmegaOf(m, omega);
    const T e = lanes_internal::EnergyOf(plan_, omega, g);
    const T d = lanes::Abs(e - energy0_);
    // std::fmax: a NaN d leaves it; a parked lane's energy is not its orbit's.
    const M alive = !dead_;
    w.drift = lanes::Select((d > w.drift) & alive, d, w.drift);
    w.energy_bad = w.energy_bad | ((!lanes::IsFinite(e)) & alive);
  }
}

// At each event the integrator hands over (Ω, δΩ) = (M/I, I⁻¹δM) and takes
// back (IΩ, IδΩ), rounded both ways; then the engine checks, samples and
// renormalises.
template <typename Axes, typename T, typename Tangents>
bool LaneRun<Axes, T, Tangents>::Event(const GridEvent& e) {
  Store();
  for (int i = 0; i < 3; ++i) {
    m_[i] = plan_.inertia[i] * omega_[i];
    if constexpr (kCarriesTangent) tangents_[0].dm[i] = plan_.inertia[i] * stored_[i];
  }
  LoadVectors();
  if (!CheckFinite(e.n, e.t)) return false;
  if (e.sample && job_.sampling) StoreSample(omega_, g_);
  if (e.renormalize) {
    Renormalize(e.t);
    RenormalizeVectors(e.t);
  }
  return true;
}

// An event: the orbit must be finite here (state, and the tangents that are
// watched). A failing single lane stops the run; in a group, failing lanes
// are recorded and parked. False if the run stops.
template <typename Axes, typename T, typename Tangents>
bool LaneRun<Axes, T, Tangents>::CheckFinite(long n, double t) {
  M finite = lanes::IsFinite(omega_[0]);
  for (int i = 0; i < 3; ++i) finite = finite & lanes::IsFinite(omega_[i]) & lanes::IsFinite(g_[i]);
  if (job_.tangents || job_.watch_steps) {
    for (int i = 0; i < 6; ++i) finite = finite & lanes::IsFinite(stored_[i]);
  }
  for (int j = 0; j < Vectors(); ++j) {
    for (int i = 0; i < 6; ++i) finite = finite & lanes::IsFinite(vectors_[j][i]);
  }
  if constexpr (W == 1) {
    if (!finite) {
      out_.failed_at[0] = n;
      RecordEnd(0, t);
      return false;
    }
  } else {
    const M failing = (!finite) & (!dead_);
    if (lanes::AnyOf(failing)) {
      for (int l = 0; l < W; ++l) {
        if (!lanes::LaneOf(failing, l)) continue;
        out_.failed_at[l] = n;
        RecordEnd(l, t);
      }
      dead_ = dead_ | failing;
      Park();
      ParkHandOver();
    }
  }
  return true;
}

// The parked lanes' hand-over too (the live ones keep theirs), so that no
// NaN sends the group down the general sine's path.
template <typename Axes, typename T, typename Tangents>
void LaneRun<Axes, T, Tangents>::ParkHandOver() {
  T parked_omega[3], parked[6];
  OmegaOf(m_, parked_omega);
  for (int i = 0; i < 3; ++i) omega_[i] = lanes::Select(dead_, parked_omega[i], omega_[i]);
  if constexpr (kCarriesTangent) {
    OmegaForm(tangents_[0], parked);
    for (int i = 0; i < 6; ++i) stored_[i] = lanes::Select(dead_, parked[i], stored_[i]);
    for (int j = 0; j < Vectors(); ++j) {
      OmegaForm(tangents_[1 + j], parked);
      for (int i = 0; i < 6; ++i) vectors_[j][i] = lanes::Select(dead_, parked[i], vectors_[j][i]);
    }
  }
}

// Column 0 as LyapunovAccumulator::Renormalize does it, on (δΩ, δΓ):
// δ ← δ/|δ|. Without tangents to measure, the carried one is only kept
// bounded; without one carried (the state alone), there is nothing to do.
template <typename Axes, typename T, typename Tangents>
void LaneRun<Axes, T, Tangents>::Renormalize(double t) {
  if constexpr (kCarriesTangent) {
    const T norm = PairedNorm6(stored_);
    for (int i = 0; i < 3; ++i) {
      tangents_[0].dm[i] = plan_.inertia[i] * (stored_[i] / norm);
      tangents_[0].dg[i] = stored_[3 + i] / norm;
    }
    if (!job_.tangents) return;
    const T log_norm = lanes::Log(norm);
    watched_.growth.Renormalized(log_norm);
    if (measuring_) {
      log_sum_ = log_sum_ + log_norm;
    } else if (growth_internal::TransientReached(t, job_.transient)) {
      measuring_ = true;  // the growth up to here was the transient's
      measure_start_ = t;
    }
  }
}

// Each live lane's vectors, gathered as a 6 × k (δΩ, δΓ) array, go through
// the observer's scalar code and come back normalised; the next call of the
// kernel takes them as the scalar integrator's Load, δM = I δΩ.
template <typename Axes, typename T, typename Tangents>
void LaneRun<Axes, T, Tangents>::RenormalizeVectors(double t) {
  if constexpr (kMaxVectors > 0) {
    double columns[6 * kMaxVectors];
    for (int l = 0; l < W; ++l) {
      if (lanes::LaneOf(dead_, l)) continue;
      for (int j = 0; j < Vectors(); ++j) {
        for (int i = 0; i < 6; ++i) columns[6 * j + i] = lanes::LaneOf(vectors_[j][i], l);
      }
      out_.renormalize_vectors(out_.vectors_context, l, t, columns);
      for (int j = 0; j < Vectors(); ++j) {
        for (int i = 0; i < 6; ++i) lanes_internal::SetLane(vectors_[j][i], l, columns[6 * j + i]);
      }
    }
    LoadVectors();
  }
}

template <typename Axes, typename T, typename Tangents>
void LaneRun<Axes, T, Tangents>::RecordEnd(int l, double t) {
  out_.time[l] = t;
  out_.samples_taken[l] = samples_;
  for (int i = 0; i < 3; ++i) {
    out_.final_x[i * W + l] = lanes::LaneOf(omega_[i], l);
    out_.final_x[(3 + i) * W + l] = lanes::LaneOf(g_[i], l);
  }
  if (out_.final_tangent != nullptr) {
    for (int i = 0; i < 6; ++i) out_.final_tangent[i * W + l] = lanes::LaneOf(stored_[i], l);
  }
  for (int j = 0; j < Vectors(); ++j) {
    for (int i = 0; i < 6; ++i) {
      out_.final_vectors[(6 * j + i) * W + l] = lanes::LaneOf(vectors_[j][i], l);
    }
  }
}

// What the lanes reached at the last hand-over (a failed lane keeps what
// its failure recorded).
template <typename Axes, typename T, typename Tangents>
void LaneRun<Axes, T, Tangents>::Finish() {
  using lanes_internal::StoreLanes;
  const T log_final = job_.tangents ? lanes::Log(PairedNorm6(stored_)) : T(0.0);
  const double end = static_cast<double>(job_.grid.steps) * job_.h;
  for (int l = 0; l < W; ++l) {
    if (out_.failed_at[l] < 0) RecordEnd(l, end);
  }
  StoreLanes(log_sum_, out_.log_sum);
  StoreLanes(log_final, out_.log_final);
  StoreLanes(watched_.growth.fli, out_.fli);
  StoreLanes(watched_.growth.megno_y, out_.megno_y);
  StoreLanes(watched_.growth.megno_integral, out_.megno_integral);
  StoreLanes(watched_.drift, out_.energy_drift);
  for (int l = 0; l < W; ++l) out_.energy_finite[l] = !lanes::LaneOf(watched_.energy_bad, l);
  out_.measuring = measuring_;
  out_.measure_start = measure_start_;
  out_.last_step_time = watched_.last_step_time;
}

// One group of lanes over the job's grid, driven as the scalar engine is.
template <typename Axes, typename T, typename Tangents>
void RunLaneGroup(const LaneJob& job, LaneGroup& out, Tangents& tangents) {
  LaneRun<Axes, T, Tangents> run(job, out, tangents);
  run.Start();
  DriveFixed(job.grid, job.h, run);
  run.Finish();
}

}  // namespace ATLAS_LANES_ISA
}  // namespace atlas::splitting

#endif  // ATLAS_CORE_ORBIT_LANES_H_
