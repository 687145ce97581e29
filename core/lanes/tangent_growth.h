// The per-step arithmetic of the tangent-space indicators for the batch
// lanes (core/orbit_lanes.h), written for a lane type T (double, or
// lanes::Lanes<…>): the norm of a tangent vector, and FLI and MEGNO from its
// logarithm, LyapunovAccumulator's (core/indicators/lyapunov.cc) operation for
// operation, so that a lane has the engine's bits. Kept free of Eigen so
// that the per-level batch translation units stay light.
#ifndef ATLAS_CORE_TANGENT_GROWTH_H_
#define ATLAS_CORE_TANGENT_GROWTH_H_

#include <algorithm>

#include "core/lane_math.h"
#include "core/lanes.h"

namespace atlas {
// Per instruction-set level, like everything the batch translation units use
// (see core/lanes.h).
inline namespace ATLAS_LANES_ISA {

// |v| of a 6-vector as the engine's Eigen computes v.norm() (its 2-lane
// packets, which the project's x86-64 and NEON builds use):
// √(((v0² + v2²) + v4²) + ((v1² + v3²) + v5²)), so that a batch lane
// (core/batch.h) gets the bits of LyapunovAccumulator (core/indicators/lyapunov.cc).
template <typename T>
T PairedNorm6(const T* v) {
  const T even = (v[0] * v[0] + v[2] * v[2]) + v[4] * v[4];
  const T odd = (v[1] * v[1] + v[3] * v[3]) + v[5] * v[5];
  return lanes::Sqrt(even + odd);
}

// FLI and MEGNO of column 0 along the steps, written once for plain doubles
// and for batch lanes (T = lanes::Lanes<…>): the arithmetic of
// LyapunovAccumulator (core/lyapunov.h), MEGNO by the two-point Hermite rule
// on s dL and on Y with the rates L' at both ends of each step.
template <typename T>
struct TangentGrowth {
  T log_growth = 0.0;      // ln |δ| of column 0 at the last renormalisation, |δ(0)| = 1
  T log_previous = 0.0;    // ln |δ_{k−1}| relative to the last renormalisation
  T fli = 0.0;             // ln |δ(0)| = 0 is part of the supremum
  T megno_sum = 0.0;       // ∫₀ᵗ s dL
  T megno_y = 0.0;         // Y(t)
  T megno_integral = 0.0;  // ∫₀ᵗ Y ds
  T log_rate = 0.0;        // L'(t)
  T megno_y_rate = 0.0;    // Y'(t)

  // L' of column 0 at the start (Y(t) = L'(0)·t + O(t²) near 0).
  void SetStartRate(const T& rate) {
    log_rate = rate;
    megno_y_rate = rate;
  }

  // After a step of length h that ends `elapsed` after the start, with
  // ln |δ_k| and L' there (a non-finite correction is dropped, as the
  // accumulator does).
  void Observe(const T& log_norm, double elapsed, double h, const T& rate) {
    const T increment = log_norm - log_previous;  // ΔL = ln(|δ_k| / |δ_{k−1}|)
    log_previous = log_norm;
    const T growth = log_growth + log_norm;
    fli = lanes::Select(fli < growth, growth, fli);  // std::max(fli, growth)
    const double b = elapsed, a = b - h, h2 = h * h / 12;
    const T s_correction = h2 * (log_rate - rate);
    megno_sum = megno_sum + (0.5 * (a + b) * increment -
                             lanes::Select(lanes::IsFinite(s_correction), s_correction, T(0.0)));
    const T y_a = megno_y;
    megno_y = 2.0 * megno_sum / b;
    const T y_rate = 2.0 * rate - megno_y / b;
    const T y_correction = h2 * (megno_y_rate - y_rate);
    megno_integral =
        megno_integral + (0.5 * h * (y_a + megno_y) +
                          lanes::Select(lanes::IsFinite(y_correction), y_correction, T(0.0)));
    log_rate = rate;
    megno_y_rate = y_rate;
  }
  // At a renormalisation of column 0, whose norm had logarithm `log_norm`.
  void Renormalized(const T& log_norm) {
    log_growth = log_growth + log_norm;
    log_previous = 0.0;  // column 0 is a unit vector again
  }
};

namespace growth_internal {

// Whether `elapsed` time units have reached the transient, against the
// rounding of t = n·h.
inline bool TransientReached(double elapsed, double transient) {
  return elapsed >= transient - 1e-9 * std::max(1.0, transient);
}

}  // namespace growth_internal

}  // namespace ATLAS_LANES_ISA
}  // namespace atlas

#endif  // ATLAS_CORE_TANGENT_GROWTH_H_
