// The substeps of the Lie–Poisson splitting (core/lie_poisson.h), written
// once and templated on the lane type T (core/lanes.h): T = double is the
// scalar integrator behind `atlas orbit`, T = Lanes<…> advances W orbits of
// one body in structure-of-arrays lockstep for `atlas run`. Both execute the
// same IEEE operations in the same order, so an orbit's bits do not depend
// on whether it was integrated alone or in a batch, nor on the batch width or
// the instruction-set level.
//
//   // plan: atlas::SplitPlanFor(body, 4) of core/lie_poisson.h, for the body
//   atlas::splitting::SplitState<double, 1> s{};   // M = IΩ, Γ, (δM, δΓ)
//   const long steps = 100;
//   const double h = 0.01;
//   atlas::splitting::WithAxes(plan, [&](auto axes) {
//     for (long n = 0; n < steps; ++n) atlas::splitting::Step<decltype(axes)>(plan, h, s);
//   });
//
// The two axis rotations' axes are template parameters (WithAxes picks the
// body's pair once per run), so that the components of the state are
// registers, not an array indexed at run time: worth 1.35× on the scalar
// path and more on the batch.
//
// Branches are per body (which axis is the middle one, a zero coefficient),
// per step or per batch (`AnyOf`): an angle of |θ| < 1/4 takes the Taylor
// series, a larger one the project's vectorised sine and cosine
// (core/lane_math.h's SinCos, the same bits for double and lanes), and a
// batch whose lanes disagree computes both and selects lane by lane. A step
// whose angles are all bounded below 1/4 beforehand (SmallAngles) runs the
// series alone, without the per-substep tests.
#ifndef ATLAS_CORE_SPLITTING_KERNEL_H_
#define ATLAS_CORE_SPLITTING_KERNEL_H_

#include <array>
#include <cmath>
#include <cstddef>

#include "core/lane_math.h"
#include "core/lanes.h"

namespace atlas::splitting {

// The data types are shared by every level's translation unit; the
// functions below are compiled per level (core/lanes.h's inline namespace).

// What the kernel needs of a body and a method, computed once in double.
struct SplitPlan {
  int free_axis = 1;             // a: the axis of the middle moment
  int axis_j = 0;                // the smallest moment
  int axis_k = 2;                // the largest moment
  double inverse_inertia_a = 1;  // 1/I_a
  double coefficient_j = 0;      // c_i = 1/I_i − 1/I_a (0: that rotation is skipped)
  double coefficient_k = 0;
  double mu[3] = {0, 0, 0};
  double inertia[3] = {1, 1, 1};
  double inverse_inertia[3] = {1, 1, 1};  // 1.0/I_i, for δΩ = I⁻¹ δM
  int num_weights = 1;                    // stages of the symmetric composition
  double weights[7] = {1};                // Yoshida's weights of S2
  // For the bound on a step's angles (SmallAngles): the largest rate of a
  // substep's angle per unit |M| and h, max_s |w_s| · max(|c_j|/2, |c_k|,
  // 1/I_a), and the kicks' total per unit h times |μ|, Σ_s |w_s| · |μ|.
  // The defaults admit no bound.
  double angle_rate = HUGE_VAL;
  double kick_reach = HUGE_VAL;
};

// Which branch of the angle functions a substep takes: per batch, by the
// angles it meets (kAny), or the Taylor series alone, when the whole step's
// angles are known to be small in every lane (kSmall, see SmallAngles).
enum class Angles { kAny, kSmall };

// One tangent vector (δM, δΓ).
template <typename T>
struct Tangent {
  T dm[3], dg[3];
};

// The state on M = IΩ: (M, Γ) and K tangent vectors (K fixed at compile time).
template <typename T, int K>
struct SplitState {
  T m[3], g[3];
  std::array<Tangent<T>, K> tangents;
};

// The axes of the two rotations as compile-time constants (see WithAxes).
template <int J, int K>
struct Axes {
  static constexpr int j = J, k = K;
};

inline namespace ATLAS_LANES_ISA {

using lanes::AllOf;
using lanes::AnyOf;
using lanes::Select;
using lanes::Sqrt;

// The attitude is the scalar integrator's alone; the batch has none.
struct NoAttitude {
  static constexpr bool kTracked = false;
  void TurnAboutAxis(int, double) {}
  void TurnAbout(const double*, double, double) {}
};

// sin θ and cos θ of a rotation angle: for the small angles of a step
// (|θ| < 1/4) by their Taylor polynomials in θ² to θ¹³ and θ¹² (the first
// omitted terms are below 1e-19), several times cheaper than the general
// function, which takes the other lanes. sin θ = θ + θ³ B(θ²) and
// cos θ = 1 + θ² C(θ²), the brackets by Estrin's scheme (lane_math.h): their
// rounding is scaled by θ² ≤ 1/16, the large term is added last.
template <Angles kAngles = Angles::kAny, typename T>
void AngleSinCos(const T& theta, T* sin_theta, T* cos_theta) {
  using lanes::SmallTail;
  // (−1)ⁿ/(2n+1)!, n ≥ 1, of sin θ's bracket and (−1)ⁿ/(2n)! of cos θ, in θ².
  constexpr double kSinTail[] = {-1.0 / 6,     1.0 / 120,       -1.0 / 5040,
                                 1.0 / 362880, -1.0 / 39916800, 1.0 / 6227020800.0};
  constexpr double kCos[] = {1.0,         -1.0 / 2,       1.0 / 24,         -1.0 / 720,
                             1.0 / 40320, -1.0 / 3628800, 1.0 / 479001600.0};
  auto series = [&](T* s, T* c) {
    const T t2 = theta * theta;
    *s = theta + (theta * t2) * lanes::Estrin(kSinTail, t2);
    *c = SmallTail(kCos, t2);
  };
  if constexpr (kAngles == Angles::kSmall) return series(sin_theta, cos_theta);
  const auto small = lanes::Abs(theta) < 0.25;
  if (AllOf(small)) return series(sin_theta, cos_theta);
  lanes::SinCos(theta, sin_theta, cos_theta);
  if (AnyOf(small)) {
    T s, c;
    series(&s, &c);
    *sin_theta = Select(small, s, *sin_theta);
    *cos_theta = Select(small, c, *cos_theta);
  }
}

// Coefficients of the rotation v ↦ v + s (v × a) + c (a(a·v) − φ²v), φ = |a|
// (the flow of v' = v × a for time 1), and of its derivative in a:
// s = sin φ/φ, c = (1 − cos φ)/φ², s'(φ)/φ and c'(φ)/φ. φ² is a·a as
// computed, rounded once, not the square of its rounded root: the series,
// in φ², then need no √, whose latency sat in the chain of substeps.
template <typename T>
struct RotationCoefficients {
  T s, c, ds, dc;
};

template <Angles kAngles, typename T>
RotationCoefficients<T> CoefficientsOf(const T& phi, const T& p2) {
  using lanes::SmallTail;
  // Taylor series in φ²; the first omitted term is below 1e-16 relative at 0.25.
  // s'/φ = Σ_{n≥1} (−1)ⁿ 2n φ^{2n−2}/(2n+1)!,  c'/φ = Σ_{n≥1} (−1)ⁿ 2n φ^{2n−2}/(2n+2)!.
  constexpr double kS[] = {1.0, -1.0 / 6, 1.0 / 120, -1.0 / 5040, 1.0 / 362880, -1.0 / 39916800};
  constexpr double kC[] = {0.5,          -1.0 / 24,     1.0 / 720,
                           -1.0 / 40320, 1.0 / 3628800, -1.0 / 479001600.0};
  constexpr double kDs[] = {-1.0 / 3, 1.0 / 30, -1.0 / 840, 1.0 / 45360, -1.0 / 3991680};
  constexpr double kDc[] = {-1.0 / 12, 1.0 / 180, -1.0 / 6720, 1.0 / 453600, -1.0 / 47900160};
  auto series = [&] {
    return RotationCoefficients<T>{SmallTail(kS, p2), SmallTail(kC, p2), SmallTail(kDs, p2),
                                   SmallTail(kDc, p2)};
  };
  auto closed_form = [&] {
    T sin_phi, cos_phi, sin_half, cos_half;
    lanes::SinCos(phi, &sin_phi, &cos_phi);
    lanes::SinCos(T(0.5 * phi), &sin_half, &cos_half);
    const T half = sin_half / (0.5 * phi);
    RotationCoefficients<T> k;
    k.s = sin_phi / phi;
    k.c = 0.5 * half * half;  // (1 − cos φ)/φ² = 2 sin²(φ/2)/φ², without cancellation
    k.ds = (phi * cos_phi - sin_phi) / (p2 * phi);
    k.dc = (phi * sin_phi - 2.0 * (1.0 - cos_phi)) / (p2 * p2);
    return k;
  };
  if constexpr (kAngles == Angles::kSmall) return series();
  const auto small = phi < 0.25;
  if (AllOf(small)) return series();
  RotationCoefficients<T> k = closed_form();
  if (AnyOf(small)) {
    const RotationCoefficients<T> t = series();
    k.s = Select(small, t.s, k.s);
    k.c = Select(small, t.c, k.c);
    k.ds = Select(small, t.ds, k.ds);
    k.dc = Select(small, t.dc, k.dc);
  }
  return k;
}

// The vector operations, in the evaluation order of Eigen's Vector3d (the
// scalar integrator's former arithmetic): a × b by components, a·b as
// (a0b0 + a1b1) + a2b2.
template <typename A, typename B, typename T>
void Cross(const A* a, const B* b, T* out) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

template <typename T>
T Dot(const T* a, const T* b) {
  return (a[0] * b[0] + a[1] * b[1]) + a[2] * b[2];
}

// v + s w + w × (c a) given w = v × a: the rotation formula, since
// (v × a) × a = a(a·v) − φ²v (15 multiplies with w, instead of 21).
template <typename T>
void Rotate(const T& s, const T* c_a, const T* v, const T* w, T* out) {
  T turn[3];
  Cross(w, c_a, turn);
  for (int i = 0; i < 3; ++i) out[i] = (v[i] + s * w[i]) + turn[i];
}

// V: M += (hμ) × Γ (and δM += (hμ) × δΓ); Γ is unchanged. h is folded
// into μ once (three multiplies of doubles) rather than into each lane's
// torque.
template <typename T, typename Tangents>
void Kick(const SplitPlan& plan, double h, T* m, const T* g, Tangents& tangents) {
  const double h_mu[3] = {h * plan.mu[0], h * plan.mu[1], h * plan.mu[2]};
  T impulse[3];
  Cross(h_mu, g, impulse);
  for (int i = 0; i < 3; ++i) m[i] = m[i] + impulse[i];
  for (auto& d : tangents) {
    Cross(h_mu, d.dg, impulse);
    for (int i = 0; i < 3; ++i) d.dm[i] = d.dm[i] + impulse[i];
  }
}

// c_i M_i²/2: Γ' = Γ × Ω and M' = M × Ω with Ω = h c_i M_i e_i constant, a
// rotation by θ = h c_i M_i in the (j, k) plane of axis i.
template <int i, Angles kAngles, typename T, typename Tangents, typename Attitude>
void AxisRotation(double coefficient, double h, T* m, T* g, Tangents& tangents,
                  Attitude& attitude) {
  if (coefficient == 0) return;
  constexpr int j = (i + 1) % 3, k = (i + 2) % 3;
  const double rate = h * coefficient;
  const T theta = rate * m[i];
  T sn, c;
  AngleSinCos<kAngles>(theta, &sn, &c);
  // (v × e_i)_j = v_k and (v × e_i)_k = −v_j: v_j ← c v_j + s v_k, v_k ← c v_k − s v_j.
  auto rotate = [&](T* v) {
    const T vj = v[j], vk = v[k];
    v[j] = c * vj + sn * vk;
    v[k] = c * vk - sn * vj;
  };
  rotate(m);
  rotate(g);
  for (auto& d : tangents) {
    const T dtheta = rate * d.dm[i];
    rotate(d.dm);
    rotate(d.dg);
    // ∂v'/∂θ = (v'_k, −v'_j) in the (j, k) plane.
    d.dm[j] = d.dm[j] + dtheta * m[k];
    d.dm[k] = d.dm[k] - dtheta * m[j];
    d.dg[j] = d.dg[j] + dtheta * g[k];
    d.dg[k] = d.dg[k] - dtheta * g[j];
  }
  if constexpr (Attitude::kTracked) attitude.TurnAboutAxis(i, theta);
}

// |M|²/(2I_a): Γ' = Γ × M/I_a with M fixed, a rotation of Γ about M by the
// angle h|M|/I_a; δΓ gets the rotation's derivative in M applied to δM.
template <Angles kAngles, typename T, typename Tangents, typename Attitude>
void FreeRotation(double inverse_inertia, double h, const T* m, T* g, Tangents& tangents,
                  Attitude& attitude) {
  const double rate = h * inverse_inertia;
  const T a[3] = {rate * m[0], rate * m[1], rate * m[2]};
  const T phi2 = (a[0] * a[0] + a[1] * a[1]) + a[2] * a[2];
  const T phi = Sqrt(phi2);
  const RotationCoefficients<T> k = CoefficientsOf<kAngles>(phi, phi2);
  const T c_a[3] = {k.c * a[0], k.c * a[1], k.c * a[2]};
  const T gamma[3] = {g[0], g[1], g[2]};
  T g_cross_a[3];
  Cross(gamma, a, g_cross_a);
  Rotate(k.s, c_a, gamma, g_cross_a, g);
  if (!tangents.empty()) {
    const T a_g = Dot(a, gamma);
    const T c_a_g = k.c * a_g;
    for (auto& d : tangents) {
      const T da[3] = {rate * d.dm[0], rate * d.dm[1], rate * d.dm[2]};
      const T a_da = Dot(a, da);
      const T g_da = Dot(gamma, da);
      T g_cross_da[3];
      Cross(gamma, da, g_cross_da);
      // The derivative of the rotation formula in a, applied to δa:
      //   s (γ × δa) + s'/φ (a·δa)(γ × a) + c (δa (a·γ) + a (γ·δa) − 2(a·δa) γ)
      //   + c'/φ (a·δa)(a (a·γ) − φ²γ),
      // gathered by vector: the γ terms' factor −(a·δa)(2c + φ² c'/φ) is
      // −(a·δa) s, since φ² c'/φ = s − 2c; the a terms' is
      // c (γ·δa) + c'/φ (a·δa)(a·γ). 20 multiplies instead of 30.
      const T ds_a_da = k.ds * a_da;
      const T along_a = k.c * g_da + (k.dc * a_da) * a_g;
      T dg_cross_a[3], rotated[3];
      Cross(d.dg, a, dg_cross_a);
      Rotate(k.s, c_a, d.dg, dg_cross_a, rotated);
      for (int i = 0; i < 3; ++i) {
        const T from_axis =
            ((k.s * (g_cross_da[i] - a_da * gamma[i]) + ds_a_da * g_cross_a[i]) + c_a_g * da[i]) +
            along_a * a[i];
        d.dg[i] = rotated[i] + from_axis;
      }
    }
  }
  if constexpr (Attitude::kTracked) attitude.TurnAbout(a, phi, phi2);
}

// Calls f(Axes<j, k>{}) for the plan's pair of axes.
template <typename F>
decltype(auto) WithAxes(const SplitPlan& plan, F&& f) {
  switch (3 * plan.axis_j + plan.axis_k) {
    case 1:
      return f(Axes<0, 1>{});
    case 2:
      return f(Axes<0, 2>{});
    case 3:
      return f(Axes<1, 0>{});
    case 5:
      return f(Axes<1, 2>{});
    case 6:
      return f(Axes<2, 0>{});
    default:
      return f(Axes<2, 1>{});
  }
}

// Whether every angle of a step of h from (M, Γ) stays below 1/4, in each
// lane: the rotations keep |M| and |Γ| and a kick of k adds at most
// |k||μ||Γ| to |M|, so every angle is at most
// h·angle_rate·(|M| + h·kick_reach·|Γ|), whose square is at most twice
// (h·angle_rate)²(|M|² + (h·kick_reach)²|Γ|²). Tested against 0.24², so that
// the rounding of the bound and of the step (relative 1e-15) cannot matter.
// Lanes that fail it, and non-finite ones, take the per-substep choice.
template <typename T>
auto SmallAngles(const SplitPlan& plan, double h, const T* m, const T* g) {
  const double rate = h * plan.angle_rate, reach = h * plan.kick_reach;
  const T bound2 = (2.0 * rate * rate) * (Dot(m, m) + (reach * reach) * Dot(g, g));
  return bound2 < 0.0576;
}

// The composition Π S2(w_s h), S2(h) = K(h/2) G_j(h/2) G_k(h) G_j(h/2) F(h)
// K(h/2), with adjacent half kicks merged.
template <typename AxesJK, Angles kAngles, typename T, typename Tangents, typename Attitude>
void Stages(const SplitPlan& plan, double h, T* m, T* g, Tangents& tangents, Attitude& attitude) {
  constexpr int j = AxesJK::j, k = AxesJK::k;
  double pending_kick = 0.5 * plan.weights[0] * h;
  for (int stage = 0; stage < plan.num_weights; ++stage) {
    const double w = plan.weights[stage] * h;
    Kick(plan, pending_kick, m, g, tangents);
    AxisRotation<j, kAngles>(plan.coefficient_j, 0.5 * w, m, g, tangents, attitude);
    AxisRotation<k, kAngles>(plan.coefficient_k, w, m, g, tangents, attitude);
    AxisRotation<j, kAngles>(plan.coefficient_j, 0.5 * w, m, g, tangents, attitude);
    FreeRotation<kAngles>(plan.inverse_inertia_a, w, m, g, tangents, attitude);
    const double next = stage + 1 < plan.num_weights ? plan.weights[stage + 1] * h : 0.0;
    pending_kick = 0.5 * (w + next);
  }
  Kick(plan, pending_kick, m, g, tangents);
}

// One step: the series alone when the bound admits it in every lane (the
// same bits the per-substep choice would give, without its tests and
// branches inside the chain of substeps), else the per-substep choice.
template <typename AxesJK, typename T, typename Tangents, typename Attitude>
void Step(const SplitPlan& plan, double h, T* m, T* g, Tangents& tangents, Attitude& attitude) {
  if (AllOf(SmallAngles(plan, h, m, g))) {
    Stages<AxesJK, Angles::kSmall>(plan, h, m, g, tangents, attitude);
  } else {
    Stages<AxesJK, Angles::kAny>(plan, h, m, g, tangents, attitude);
  }
}

template <typename AxesJK, typename T, int K>
void Step(const SplitPlan& plan, double h, SplitState<T, K>& s) {
  NoAttitude none;
  Step<AxesJK>(plan, h, s.m, s.g, s.tangents, none);
}

}  // namespace ATLAS_LANES_ISA
}  // namespace atlas::splitting

#endif  // ATLAS_CORE_SPLITTING_KERNEL_H_
