// The per-step arithmetic of the tangent-space indicators (core/lyapunov.h)
// that the scalar accumulator and the batch lanes (core/orbit_lanes.h)
// share, written once for a lane type T (double, or lanes::Lanes<…>): the
// norm of a tangent vector, and FLI and MEGNO from its logarithm. Kept free
// of Eigen so that the per-level batch translation units stay light.
#ifndef ATLAS_CORE_TANGENT_GROWTH_H_
#define ATLAS_CORE_TANGENT_GROWTH_H_

#include <algorithm>

#include "core/lane_math.h"
#include "core/lanes.h"

namespace atlas {
// Per instruction-set level, like everything the batch translation units use
// (see core/lanes.h).
inline namespace ATLAS_LANES_ISA {

// |v| of a d-vector as every engine computes it: √(((v0² + v1²) + v2²) + …),
// the squares summed in index order, so that a batch lane (core/batch.h)
// and the scalar accumulator get the same bits.
template <typename T, typename Component>
T SequentialNorm(int d, Component&& component) {
  T sum = component(0) * component(0);
  for (int i = 1; i < d; ++i) sum = sum + component(i) * component(i);
  return lanes::Sqrt(sum);
}

// FLI and MEGNO of column 0 along the steps, written once for plain doubles
// and for batch lanes (T = lanes::Lanes<…>): the arithmetic of
// LyapunovAccumulator (core/lyapunov.h), MEGNO by the two-point Hermite rule
// on s dL and on Y with the rates L' at both ends of each step.
template <typename T>
struct TangentGrowth {
  T log_growth = 0.0;    // ln |δ| of column 0 at the last renormalisation, |δ(0)| = 1
  T log_previous = 0.0;  // ln |δ_{k−1}| relative to the last renormalisation
  T fli = 0.0;           // ln |δ(0)| = 0 is part of the supremum
  T megno_sum = 0.0;     // ∫₀ᵗ s dL
  T megno_y = 0.0;       // Y(t)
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
