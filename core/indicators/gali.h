// GALI_k, the generalised alignment index (Skokos, Bountis & Antonopoulos,
// Physica D 231, 30, 2007; ChaosTools' `gali`): k deviation vectors carried
// along one orbit by the tangent map, each normalised to unit length (never
// orthogonalised), and
//
//   GALI_k(t) = ‖û_1(t) ∧ … ∧ û_k(t)‖ = σ_1 ⋯ σ_k = |det R|,
//
// the volume of the parallelepiped they span: the product of the singular
// values of the 6 × k matrix Û of unit vectors, i.e. |∏ R_ii| of its QR
// decomposition. On a chaotic orbit every vector turns towards the most
// unstable direction and
//
//   GALI_k(t) ∝ exp(−[(λ1 − λ2) + (λ1 − λ3) + … + (λ1 − λk)] t);
//
// on a regular orbit it stays away from zero or falls like a power of t.
//
// Which power is a question of the phase space. The Euler–Poisson flow on
// R⁶ has two Casimirs, |Γ|² and ⟨IΩ, Γ⟩: it is Hamiltonian on their 4-dimensional
// level sets (the symplectic leaves), a system of N = 2 degrees of freedom,
// and a regular orbit lies on a 2-torus there. The vectors here start on the
// leaf's tangent space (orthogonal to the Casimirs' gradients), and the
// linearised flow keeps them there (∇C(x(t)) · δ(t) is constant, 0), so the
// laws are those of N = 2: with exponents (λ, 0, 0, −λ) on the leaf,
//
//   chaotic:  GALI_2 ∝ t e^{−λt},  GALI_3 ∝ e^{−2λt},  GALI_4 ∝ e^{−4λt};
//   regular:  GALI_2 ≈ const,     GALI_3 ∝ t⁻²,      GALI_4 ∝ t⁻⁴
//
// (chaotic: the factor t is the shear of the neutral pair — the flow
// direction and a change of energy — in which a vector grows like t;
// GALI_3 and GALI_4 hold both directions of the pair, whose area is kept),
// regular: on the torus, in action–angle coordinates, δθ(t) = δθ0 + t A δI
// with δI constant: the vectors grow like t towards the N torus directions,
// so GALI_k ∝ t^{−2(k−N)} for N < k ≤ 2N). Vectors started off the leaf
// would see the two Casimir directions as two more "actions" (δC constant)
// and other powers: GALI_k ∝ t^{−(k−2)} for k ≤ 4 on R⁶ (GALI_3 ∝ t⁻¹, not
// the t⁻² of the leaf). On the leaf k ≤ 4.
//
//   atlas::GaliOptions options;          // GALI_2, threshold 1e-12
//   atlas::GaliAccumulator gali;
//   atlas::Orbit orbit(x0, options.k);
//   gali.Start(options, body, x0, orbit.tangents);  // unit vectors on the leaf at x0
//   for (int k = 0; k < 100; ++k) {                 // a renormalisation every τ = 1
//     integrator->Advance(body, orbit, 1.0);        // δ ← DΦ δ, the orbit's tangent map
//     gali.Renormalize(orbit.t, orbit.tangents);    // normalise, measure GALI_k(t)
//   }
//   atlas::GaliResult r = gali.Finish(orbit.t, orbit.tangents);
#ifndef ATLAS_CORE_GALI_H_
#define ATLAS_CORE_GALI_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/model.h"

namespace atlas {

// The dimension of a symplectic leaf: the largest k with a non-trivial GALI_k.
inline constexpr int kLeafDimension = 4;

struct GaliOptions {
  int k = 2;                    // number of deviation vectors, 2 ≤ k ≤ 4
  double threshold = 1e-12;     // GALI_k below this counts as aligned (ChaosTools' default)
  bool record_history = false;  // keep a GaliSample at every renormalisation

  bool IsValid(std::string* error) const;
};

struct GaliSample {
  double t;     // time of the renormalisation
  double gali;  // GALI_k(t)
};

struct GaliResult {
  int k = 0;
  double gali = 0.0;  // GALI_k at the end of the orbit
  // The first renormalisation time at which GALI_k < threshold, or the end
  // of the orbit if it never fell below (ChaosTools: the last time of its
  // series) — short for chaotic orbits, the whole span for regular ones.
  double alignment_time = 0.0;
  bool aligned = false;    // GALI_k fell below the threshold
  double threshold = 0.0;  // the options' threshold
  std::vector<GaliSample> history;
};

// k orthonormal vectors of the tangent space of the symplectic leaf through
// x = (Ω, Γ): orthogonal to ∇|Γ|² = (0, 2Γ) and ∇⟨IΩ,Γ⟩ = (IΓ, IΩ). They are
// Gram–Schmidt of the projected unit vectors e_1, e_2, … (skipping any nearly
// in the span of those before), so they depend on x only. 1 ≤ k ≤ 4.
Eigen::Matrix<double, 6, Eigen::Dynamic> LeafTangentFrame(const Body& body, const State& x, int k);

// GALI_k of the given vectors (any lengths): the volume spanned by their
// normalisations, |∏ R_ii| of the QR decomposition of the unit vectors.
double GeneralisedAlignmentIndex(const Eigen::Ref<const Eigen::MatrixXd>& vectors);

class GaliAccumulator {
 public:
  // Writes the leaf frame at x0 into `vectors` (6 × options.k). Throws
  // std::invalid_argument if the options are not valid or the shape is wrong.
  void Start(const GaliOptions& options, const Body& body, const State& x0,
             Eigen::Ref<Eigen::MatrixXd> vectors, double t0 = 0.0);

  // At time t: normalises every vector to unit length and measures GALI_k(t).
  void Renormalize(double t, Eigen::Ref<Eigen::MatrixXd> vectors);

  // GALI_k at the end of the orbit, time t (normalises a copy).
  GaliResult Finish(double t, const Eigen::Ref<const Eigen::MatrixXd>& vectors) const;

 private:
  void Measure(double t, double gali);

  GaliOptions options_;
  bool aligned_ = false;
  double alignment_time_ = 0.0;
  std::vector<GaliSample> history_;
};

}  // namespace atlas

#endif  // ATLAS_CORE_GALI_H_
