// Tangent-space chaos indicators along any discrete tangent map: Lyapunov
// exponents, FLI and MEGNO, from the tangent vectors δ that an integrator (or
// any linearised map) carries along the orbit. Nothing here knows the model:
// the accumulator sees only the d × k matrix of tangent vectors after each
// accepted step, so a linear map with known exponents tests it exactly.
//
// - Lyapunov exponents (Benettin, Galgani, Giorgilli & Strelcyn, Meccanica 15,
//   1980): every τ the k vectors are re-orthonormalised by a QR decomposition
//   (Householder; for k = 1 a plain normalisation) and λ_i = (1/T) Σ ln |R_ii|
//   over the measured span T (after an optional transient). Column 0 is never
//   mixed with the others, so λ_1 from k = 6 vectors and the MLE from k = 1
//   are the same number; the exponents are given in that column order
//   (descending once the frame has converged), not sorted.
// - FLI (Froeschlé, Lega & Gonczi, Celest. Mech. 67, 1997): sup_{t ≤ T} ln |δ(t)|
//   of column 0, |δ(0)| = 1, from t = 0.
// - MEGNO (Cincotta & Simó, A&AS 147, 2000): with L = ln |δ| and t from the
//   start,
//     Y(t) = (2/t) ∫₀ᵗ s dL(s),   ⟨Y⟩(t) = (1/t) ∫₀ᵗ Y(s) ds,
//   integrated over the accepted steps by the rule that is exact when L (and
//   then Y) is the cubic through the values and slopes at the two ends of a
//   step, t_a → t_b with h = t_b − t_a:
//     ∫ s dL = ½(t_a + t_b)·ΔL − (h²/12)(L'_a − L'_b)   (by parts, Hermite),
//     ∫ Y ds = ½h(Y_a + Y_b) + (h²/12)(Y'_a − Y'_b),    Y' = 2L' − Y/t,
//   with L' = ⟨δ, δ'⟩/⟨δ, δ⟩ the tangent's growth rate, given by the caller
//   at each step end (TangentLogRate for the Euler–Poisson flow). That is
//   fourth order for any step sequence, so adaptive steps carry no bias; a
//   caller that has no rate (a bare map) gets the second-order rule (the
//   h² terms dropped), still exact for exponential growth. The right-end sum
//   (2/t_n) Σ t_k ΔL_k used before was first order, biased by ~h·L'/2 per
//   step: 7e-4 to 9e-3 in ⟨Y⟩ with lie_poisson4 at dt = 0.02, and 4e-3 to
//   5e-2 with rkf78, whose long steps follow L'. ⟨Y⟩ → 2 on quasi-periodic
//   orbits and grows like λt/2 on chaotic ones. ΔL is the log-ratio of
//   consecutive norms, blind to the renormalisations, so nothing overflows.
//
//   atlas::LyapunovOptions options;   // MLE only, τ = 1
//   atlas::LyapunovAccumulator acc;
//   atlas::Orbit orbit(x0, options.num_exponents);
//   acc.Start(options, orbit.tangents);
//   const double h = 0.01;                       // the integrator's step
//   for (long k = 1; k <= 10000; ++k) {          // t_k = k h
//     integrator->Advance(body, orbit, h);       // δ ← DΦ_h δ
//     acc.ObserveStep(orbit.t, h, orbit.tangents);
//     if (k % 100 == 0) acc.Renormalize(orbit.t, orbit.tangents);  // every τ = 100 h
//   }
//   atlas::LyapunovResult r = acc.Finish(orbit.t, orbit.tangents);
#ifndef ATLAS_CORE_LYAPUNOV_H_
#define ATLAS_CORE_LYAPUNOV_H_

#include <Eigen/Core>
#include <Eigen/QR>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace atlas {

struct LyapunovOptions {
  int num_exponents = 1;                  // k: 1 = the MLE only, up to d = the spectrum
  double renormalization_interval = 1.0;  // τ, time units (used by the drivers)
  double transient = 0.0;                 // time before the exponents accumulate
  bool record_history = false;            // keep a LyapunovSample at every renormalisation
  // Direction of δ(0) (column 0), normalised; empty = (1, …, 1)/√d.
  Eigen::VectorXd initial_tangent;

  bool IsValid(std::string* error) const;
};

// The indicators as they stand at one renormalisation (or at the end): the
// convergence series. Each is the value a run ending at t would report.
struct LyapunovSample {
  double t;           // time of the renormalisation
  double log_growth;  // ln |δ(t)| of column 0, |δ(0)| = 1
  double megno;       // Y(t)
  double mean_megno;  // ⟨Y⟩(t)
  double mle;  // Benettin's estimate Σ ln |R_00| / (t − t_tr); NaN until past the transient
  double fli;  // sup_{s ≤ t} ln |δ(s)|
};

struct LyapunovResult {
  std::vector<double> exponents;  // k exponents in column order; NaN if T ≤ transient
  double mle = 0.0;               // exponents[0], Benettin's estimate
  double fli = 0.0;
  double megno = 0.0;          // ⟨Y⟩(T): the reported MEGNO
  double megno_y = 0.0;        // Y(T)
  double measured_time = 0.0;  // T − transient
  std::vector<LyapunovSample> history;
};

class LyapunovAccumulator {
 public:
  // Begins an orbit at time t0: writes the initial orthonormal frame into
  // `tangents` (d × k, k = options.num_exponents), column 0 along the initial
  // tangent. Throws std::invalid_argument if the options are not valid or k > d.
  void Start(const LyapunovOptions& options, Eigen::Ref<Eigen::MatrixXd> tangents, double t0 = 0.0);

  // L' = ⟨δ, δ'⟩/⟨δ, δ⟩ of column 0 at t0, once Start has written the frame
  // (unknown until set: MEGNO's first step is then second order).
  void SetStartRate(double log_rate);

  // After every accepted step: the time t at its end, its length h, the
  // propagated vectors and L' of column 0 at t (NaN: unknown, then MEGNO's
  // rule is second order over this step). Updates FLI and MEGNO from column 0.
  void ObserveStep(double t, double h, const Eigen::Ref<const Eigen::MatrixXd>& tangents,
                   double log_rate = kUnknownRate);

  static constexpr double kUnknownRate = std::numeric_limits<double>::quiet_NaN();

  // QR re-orthonormalisation at time t: accumulates ln |R_ii| (once t has
  // passed the transient; the renormalisation at the end of the transient
  // starts the measurement) and replaces the vectors by the orthonormal frame.
  void Renormalize(double t, Eigen::Ref<Eigen::MatrixXd> tangents);

  // The indicators at time t, the growth since the last renormalisation included.
  LyapunovResult Finish(double t, const Eigen::Ref<const Eigen::MatrixXd>& tangents) const;

 private:
  LyapunovOptions options_;
  double t0_ = 0.0;
  bool measuring_ = false;
  double measure_start_ = 0.0;
  Eigen::VectorXd log_sums_;   // Σ ln |R_ii| over the measured span
  double log_growth_ = 0.0;    // ln |δ| of column 0 at the last renormalisation
  double log_previous_ = 0.0;  // ln |δ_{k−1}| relative to the last renormalisation
  double fli_ = 0.0;
  double megno_sum_ = 0.0;       // ∫₀ᵗ s dL
  double megno_y_ = 0.0;         // Y(t)
  double megno_integral_ = 0.0;  // ∫₀ᵗ Y ds
  double log_rate_ = 0.0;        // L'(t), NaN if unknown
  double megno_y_rate_ = 0.0;    // Y'(t), NaN if unknown
  double last_t_ = 0.0;
  std::vector<LyapunovSample> history_;
  Eigen::HouseholderQR<Eigen::MatrixXd> qr_;
  Eigen::VectorXd logs_;
  Eigen::MatrixXd frame_;
};

// A map x ↦ Φ_h(x) seen through its tangent map: advances the d × k tangent
// vectors by one step of length h from time t (a linear system, or any orbit
// whose state the caller keeps).
using TangentMapStep = std::function<void(double t, double h, Eigen::Ref<Eigen::MatrixXd>)>;

namespace internal {

// The schedule of a fixed-step run, shared by RunTangentMap and
// IndicatorEngine so that both place their events alike. Events every
// `interval` time units fall every round(interval/h) ≥ 1 steps; the ratio
// is clamped below 2⁶² first, since std::lround of a value beyond the range
// of long is unspecified (τ = 1e300 must mean "never", not "every step").
long StepsPerEvent(double interval, double h);
// The first step at or after the end of a transient: ⌈transient/h⌉, the
// 1e-9 absorbing the rounding of a transient that is a whole number of steps
// (0 without a transient).
long TransientEndStep(double transient, double h);

}  // namespace internal

// Drives the accumulator along `steps` steps of length h from t = 0,
// renormalising every round(τ/h) steps and at the end of the transient.
LyapunovResult RunTangentMap(const TangentMapStep& step, int dimension, double h, long steps,
                             const LyapunovOptions& options);

}  // namespace atlas

#endif  // ATLAS_CORE_LYAPUNOV_H_
