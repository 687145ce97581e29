// Milnor's curvatures of the left-invariant metric ⟨X, Y⟩ = XᵀIY on
// su(2) = (R³, ×) (J. Milnor, Adv. Math. 21, 1976, §4; docs/model.md):
//
//   λ_i = I_i / √(I1 I2 I3),   m_i = ½(λ1+λ2+λ3) − λ_i,
//   r1 = 2 m2 m3, r2 = 2 m1 m3, r3 = 2 m1 m2 (principal Ricci curvatures),
//   S = r1 + r2 + r3,   K(e_j, e_k) = (r_j + r_k − r_i)/2.
//
// The Ricci signature is (+,+,+) exactly where I obeys the triangle
// inequality, has a zero on its boundary and is (+,−,−) outside.
#ifndef ATLAS_CORE_MILNOR_H_
#define ATLAS_CORE_MILNOR_H_

#include <string>

#include "core/model.h"

namespace atlas {

struct MilnorCurvature {
  Vec3 lambda;     // λ_i
  Vec3 m;          // m_i
  Vec3 ricci;      // r_i, principal Ricci curvatures
  Vec3 sectional;  // K(e2,e3), K(e1,e3), K(e1,e2): the plane opposite e_i
  double scalar;   // S
  // Signs of the r_i in descending order, "(+,+,+)", "(+,0,0)" or "(+,-,-)";
  // an |r_i| below 1e-12·max|r| counts as 0.
  std::string signature;
};

MilnorCurvature ComputeMilnorCurvature(const Vec3& inertia);

}  // namespace atlas

#endif  // ATLAS_CORE_MILNOR_H_
