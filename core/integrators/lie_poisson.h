// The Lie–Poisson splitting integrator of the Euler–Poisson flow.
//
// The Hamiltonian H = T + V, T = Σ M_i²/(2I_i), V = −⟨μ,Γ⟩ (M = IΩ) is split
// into pieces whose flows are exact:
//
//   V            kick:      M += h μ × Γ, Γ and q unchanged;
//   |M|²/(2I_a)  rotation of Γ (and q) about the fixed axis M/I_a;
//   c_i M_i²/2   rotation of M, Γ (and q) about body axis e_i at rate c_i M_i,
//                c_i = 1/I_i − 1/I_a, i ≠ a,
//
// where a is the axis of the middle moment. The first kinetic piece commutes
// with the others (both depend on M only and {|M|², M_i} = 0), so only the
// two axis rotations need splitting; for a symmetric body one c_i is 0 and the
// kinetic flow is exact, for a spherical free top the whole step is exact.
// Every piece preserves |Γ|, ⟨M,Γ⟩ and the unit quaternion to round-off.
//
// The base step is the symmetric (Strang) composition
//   S2(h) = K(h/2) G_j(h/2) G_k(h) G_j(h/2) F(h) K(h/2),
// of order 2; orders 4 and 6 are the symmetric compositions of S2 with
// Yoshida's weights (H. Yoshida, Phys. Lett. A 150, 262, 1990: the triple
// jump, and the seven-stage "solution A"); adjacent kicks are merged.
//
// Tangent vectors are propagated by the exact derivative of each substep, so
// the tangent map is the derivative of the discrete map itself.
//
// The substeps are written once, templated on the lane type, in
// core/splitting_kernel.h: this scalar integrator and the batched kernel
// (core/batch.h) run the same operations, so an orbit is bitwise the same
// integrated alone or in a batch.
#ifndef ATLAS_CORE_LIE_POISSON_H_
#define ATLAS_CORE_LIE_POISSON_H_

#include <memory>
#include <span>
#include <vector>

#include "core/integrator.h"
#include "core/splitting_kernel.h"

namespace atlas {

// Weights of S2 in the symmetric composition of the given order (2, 4 or 6).
std::span<const double> LiePoissonWeights(int order);

// The kernel's view of a body and a composition of the given order.
splitting::SplitPlan SplitPlanFor(const Body& body, int order);

std::unique_ptr<Integrator> MakeLiePoissonIntegrator(int order, double dt);

}  // namespace atlas

#endif  // ATLAS_CORE_LIE_POISSON_H_
