// Sine, cosine and the natural logarithm of lanes (core/lanes.h): the C
// library's std::sin, std::cos and std::log applied lane by lane, so that
// lane k of a result is bitwise the scalar call for lane k's argument — on
// every instruction-set level, since the library picks its own code once per
// process by the CPU, whatever the caller was compiled for (and nothing here
// is built with -ffast-math, so no call turns into a vector-library one of
// other bits). The integrator (core/splitting_kernel.h: the angles of 1/4 and
// more) and the batch's indicators (core/orbit_lanes.h: ln |δ| every step)
// call these, which keeps a batch lane on the bits of the scalar integrator
// and engine, and of the results from before the batch existed. One scalar
// ln per orbit-step is the price (a few ns beside the step's 30–40).
//
//   double s, c;
//   atlas::lanes::LibmSinCos(1.2, &s, &c);       // std::sin(1.2), std::cos(1.2)
//   T l = atlas::lanes::LibmLog(T(10.0));        // std::log(10) in every lane
#ifndef ATLAS_CORE_LANE_MATH_H_
#define ATLAS_CORE_LANE_MATH_H_

#include <cmath>

#include "core/lanes.h"

namespace atlas::lanes {
inline namespace ATLAS_LANES_ISA {

// f applied lane by lane (for double, f itself).
template <typename F>
double EachLane(double x, F f) {
  return f(x);
}
template <typename V, int P, typename F>
Lanes<V, P> EachLane(const Lanes<V, P>& x, F f) {
  double v[Lanes<V, P>::kWidth];
  x.Store(v);
  for (double& e : v) e = f(e);
  return Lanes<V, P>::Load(v);
}

template <typename T>
T LibmLog(const T& x) {
  return EachLane(x, [](double v) { return std::log(v); });
}

template <typename T>
void LibmSinCos(const T& x, T* sin_x, T* cos_x) {
  *sin_x = EachLane(x, [](double v) { return std::sin(v); });
  *cos_x = EachLane(x, [](double v) { return std::cos(v); });
}

}  // namespace ATLAS_LANES_ISA
}  // namespace atlas::lanes

#endif  // ATLAS_CORE_LANE_MATH_H_
