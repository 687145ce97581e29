#include "core/balance.h"

#include <Eigen/Eigenvalues>  // SelfAdjointEigenSolver (symmetric: always converges)
#include <Eigen/LU>           // the 4×4 determinant
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/counter_rng.h"
#include "core/energy_surface_sampler.h"
#include "core/integrable_cases.h"

namespace atlas {
namespace {

bool Fail(std::string* error, const std::string& message) {
  if (error) *error = message;
  return false;
}

// The drift of Ω over t ∈ [0, span]: the largest ‖Ω(t) − Ω0‖ at the
// integrator's accepted steps.
double MeasureDrift(const Body& body, const State& x0, double span,
                    const IntegratorOptions& integrator_options) {
  if (span <= 0) return 0.0;
  std::string error;
  std::unique_ptr<Integrator> integrator = MakeIntegrator(integrator_options, &error);
  if (!integrator) return HUGE_VAL;  // options were validated; not reached
  const Vec3 omega0 = x0.head<3>();
  double drift = 0.0;
  StepObserver observer = [&](const Orbit& orbit, double) {
    drift = std::max(drift, (orbit.x.head<3>() - omega0).norm());
  };
  Orbit orbit(x0);
  integrator->Advance(body, orbit, span, &observer);
  return std::max(drift, (orbit.x.head<3>() - omega0).norm());
}

// Whether the energy–Casimir function F = H − a|Γ|² − ν⟨IΩ,Γ⟩ has a
// definite Hessian on the leaf's tangent space (columns of `tangent`):
// multipliers by least squares from ∇H = a∇|Γ|² + ν∇⟨IΩ,Γ⟩ (exact at a fixed
// point), ∇²F = [[I, −νI], [−νI, −2a]]. A symmetric eigenproblem, whose
// solver converges (checked all the same).
bool EnergyCasimirHessianIsDefinite(const Body& body, const State& x,
                                    const Eigen::HouseholderQR<Eigen::Matrix<double, 6, 2>>& qr,
                                    const Eigen::Matrix<double, 6, 4>& tangent, double tolerance) {
  const Vec3 omega = x.head<3>();
  State grad_h;
  grad_h << body.inertia.cwiseProduct(omega), -body.mu;
  const Eigen::Vector2d multipliers = qr.solve(grad_h);
  const double a = multipliers[0], nu = multipliers[1];
  Jacobian hessian = Jacobian::Zero();
  for (int i = 0; i < 3; ++i) {
    hessian(i, i) = body.inertia[i];
    hessian(i, 3 + i) = hessian(3 + i, i) = -nu * body.inertia[i];
    hessian(3 + i, 3 + i) = -2.0 * a;
  }
  const Eigen::Matrix4d on_leaf = tangent.transpose() * hessian * tangent;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> solver(on_leaf, Eigen::EigenvaluesOnly);
  if (solver.info() != Eigen::Success) return false;
  const Eigen::Vector4d e = solver.eigenvalues();  // ascending
  const double margin = tolerance * e.cwiseAbs().maxCoeff();
  return e[0] > margin || e[3] < -margin;
}

// A continuous symmetry forces a zero pair: for a Lagrange top (or a
// spherical one with μ ≠ 0) the turn about its axis e moves x along
// ξ = (e × Ω, e × Γ), a circle of fixed points on the same leaf, unless x is
// on the axis (ξ = 0).
bool SymmetryForcesZeroPair(const Body& body, const State& x) {
  const std::optional<CaseFrame> frame = FindCaseFrame(IntegrableCase::kLagrange, body);
  if (!frame) return false;
  const Vec3 e = frame->rotation.row(2).transpose();
  State xi;
  xi << e.cross(Vec3(x.head<3>())), e.cross(Vec3(x.tail<3>()));
  return xi.norm() > 1e-8 * x.norm();
}

// The linearisation restricted to the leaf's tangent space T (balance.h,
// LinearStabilityOnLeaf): an orthonormal basis of T from the QR of the
// Casimirs' gradients, and A = J|_T in it.
struct LeafRestriction {
  LeafRestriction(const Body& body, const State& x);

  Eigen::HouseholderQR<Eigen::Matrix<double, 6, 2>> qr;  // of the Casimirs' gradients
  Eigen::Matrix<double, 6, 4> tangent;                   // orthonormal basis of T
  Eigen::Matrix4d restricted;                            // J|_T
};

LeafRestriction::LeafRestriction(const Body& body, const State& x) {
  const Vec3 omega = x.head<3>(), gamma = x.tail<3>();
  // ∇|Γ|² = (0, 2Γ) and ∇⟨IΩ, Γ⟩ = (IΓ, IΩ): independent, since IΓ ≠ 0.
  Eigen::Matrix<double, 6, 2> normals;
  normals.col(0) << Vec3::Zero(), 2.0 * gamma;
  normals.col(1) << body.inertia.cwiseProduct(gamma), body.inertia.cwiseProduct(omega);
  qr.compute(normals);
  const Jacobian q = qr.householderQ();
  tangent = q.rightCols<4>();
  restricted = tangent.transpose() * EulerPoissonJacobian(body, x) * tangent;
}

}  // namespace

double BalanceResidualNorm(const Body& body, const Vec3& omega, const Vec3& gamma) {
  Vec3 geo, ext;
  KGeo(body, omega.data(), geo.data());
  KExt(body, gamma.data(), ext.data());
  return (geo + ext).norm();
}

std::string_view SolutionKindName(SolutionKind kind) {
  switch (kind) {
    case SolutionKind::kEquilibrium:
      return "equilibrium";
    case SolutionKind::kStaude:
      return "staude";
    case SolutionKind::kInstantaneous:
      return "instantaneous";
  }
  return "instantaneous";
}

std::string_view SpectralVerdictName(SpectralVerdict verdict) {
  switch (verdict) {
    case SpectralVerdict::kStable:
      return "stable";
    case SpectralVerdict::kUnstable:
      return "unstable";
    case SpectralVerdict::kUndecided:
      return "undecided";
  }
  return "undecided";
}

std::string_view SpectrumStructureName(SpectrumStructure structure) {
  switch (structure) {
    case SpectrumStructure::kSimple:
      return "simple";
    case SpectrumStructure::kSemisimple:
      return "semisimple";
    case SpectrumStructure::kDefective:
      return "defective";
  }
  return "defective";
}

LeafPolynomial LeafCharacteristicPolynomial(const Body& body, const State& x) {
  const Eigen::Matrix4d restricted = LeafRestriction(body, x).restricted;
  // det(λ − A) = λ⁴ − ½ tr(A²) λ² + det A for a Hamiltonian A (tr A = tr A³ = 0).
  return {.a = -0.5 * (restricted * restricted).trace(),
          .b = restricted.determinant(),
          .scale = restricted.norm()};
}

LeafSpectrum LinearStabilityOnLeaf(const Body& body, const State& x, double tolerance) {
  const LeafRestriction leaf(body, x);
  const Eigen::HouseholderQR<Eigen::Matrix<double, 6, 2>>& qr = leaf.qr;
  const Eigen::Matrix<double, 6, 4>& tangent = leaf.tangent;
  const Eigen::Matrix4d& restricted = leaf.restricted;

  LeafSpectrum spectrum;
  spectrum.scale = restricted.norm();
  if (!restricted.allFinite()) {
    spectrum.eigenvalues.fill({NAN, NAN});
    spectrum.max_abs_real = NAN;
    spectrum.separation = NAN;
    spectrum.verdict = SpectralVerdict::kUndecided;
    spectrum.structure = SpectrumStructure::kDefective;
    return spectrum;
  }
  if (spectrum.scale == 0) {
    // A = 0 (the free top at rest): the linear flow is the identity.
    spectrum.eigenvalues.fill(0.0);
    spectrum.verdict = SpectralVerdict::kStable;
    spectrum.structure = SpectrumStructure::kSemisimple;
    return spectrum;
  }

  spectrum.definite_energy = EnergyCasimirHessianIsDefinite(body, x, qr, tangent, tolerance);

  // z² + βz + γ = 0 for z = (λ/‖A‖)², from A/‖A‖ (entries ≤ 1, |z| ≤ 1).
  const Eigen::Matrix4d unit = restricted / spectrum.scale;
  const Eigen::Matrix4d unit_squared = unit * unit;
  const double beta = -0.5 * unit_squared.trace();
  const double gamma_coefficient = unit.determinant();
  double discriminant = beta * beta - 4.0 * gamma_coefficient;
  const double collision_band = 4.0 * tolerance;   // |z1 − z2| = √|discriminant| below this
  const double zero_band = tolerance * tolerance;  // |z| below this: |λ| ≤ tolerance
  if (spectrum.definite_energy && discriminant < 0) discriminant = 0;  // on the axis, proven

  const bool symmetry_zero = SymmetryForcesZeroPair(body, x);

  std::array<std::complex<double>, 2> z;
  bool collision = false;
  if (symmetry_zero) {
    z = {0.0, -beta};  // z1 + z2 = −β with z1 = 0 exactly
  } else if (discriminant >= 0) {
    // Real roots, the larger in magnitude first (no cancellation), the other from z1·z2 = γ.
    const double root = std::sqrt(discriminant);
    const double big = -0.5 * (beta + std::copysign(root, beta));
    z = {big, big != 0 ? gamma_coefficient / big : 0.0};
    collision = root <= collision_band;
  } else {
    const double root = std::sqrt(-discriminant);
    z = {std::complex<double>(-0.5 * beta, 0.5 * root),
         std::complex<double>(-0.5 * beta, -0.5 * root)};
    collision = root <= collision_band;
  }
  for (int k = 0; k < 2; ++k) {
    const std::complex<double> lambda = std::sqrt(z[k]) * spectrum.scale;
    spectrum.eigenvalues[2 * k] = lambda;
    spectrum.eigenvalues[2 * k + 1] = -lambda;
  }
  std::sort(spectrum.eigenvalues.begin(), spectrum.eigenvalues.end(),
            [](const std::complex<double>& l, const std::complex<double>& r) {
              return l.real() != r.real() ? l.real() < r.real() : l.imag() < r.imag();
            });
  spectrum.separation = HUGE_VAL;
  for (int i = 0; i < 4; ++i) {
    spectrum.max_abs_real =
        std::max(spectrum.max_abs_real, std::abs(spectrum.eigenvalues[i].real()));
    for (int j = i + 1; j < 4; ++j) {
      spectrum.separation =
          std::min(spectrum.separation,
                   std::abs(spectrum.eigenvalues[i] - spectrum.eigenvalues[j]) / spectrum.scale);
    }
  }

  // Structure: at a double root z0 ≠ 0, A is diagonalisable iff A² = z0·I; at
  // a zero pair beside z2, iff A(A² − z2·I) = 0 (the minimal polynomial has
  // simple roots). A Jordan block leaves a residual of order 1 (entries of
  // A/‖A‖), a near-collision one of order |z1 − z2| ≤ 4·tolerance: √tolerance
  // separates them.
  const bool zero_pair =
      symmetry_zero || std::abs(z[0]) <= zero_band || std::abs(z[1]) <= zero_band;
  const double jordan_threshold = std::sqrt(tolerance);
  if (collision && !symmetry_zero) {
    const double z0 = -0.5 * beta;
    const double residual = std::abs(z0) <= zero_band
                                ? 1.0  // a quadruple zero of a non-zero A is nilpotent
                                : (unit_squared - z0 * Eigen::Matrix4d::Identity()).norm();
    spectrum.structure = residual > jordan_threshold ? SpectrumStructure::kDefective
                                                     : SpectrumStructure::kSemisimple;
  } else if (zero_pair) {
    const double other = std::abs(z[0]) <= std::abs(z[1]) ? z[1].real() : z[0].real();
    const double residual = (unit * (unit_squared - other * Eigen::Matrix4d::Identity())).norm();
    spectrum.structure = residual > jordan_threshold ? SpectrumStructure::kDefective
                                                     : SpectrumStructure::kSemisimple;
  }

  if (spectrum.definite_energy) {
    spectrum.verdict = SpectralVerdict::kStable;
  } else if (spectrum.max_abs_real > tolerance * spectrum.scale) {
    spectrum.verdict = SpectralVerdict::kUnstable;
  } else if (symmetry_zero) {
    spectrum.verdict =
        std::abs(z[1]) <= zero_band ? SpectralVerdict::kUndecided : SpectralVerdict::kStable;
  } else if (collision || zero_pair) {
    spectrum.verdict = SpectralVerdict::kUndecided;
  } else {
    spectrum.verdict = SpectralVerdict::kStable;  // two simple imaginary pairs
  }
  return spectrum;
}

bool ClassifyOptions::IsValid(std::string* error) const {
  if (!std::isfinite(kind_tolerance) || !(kind_tolerance > 0)) {
    return Fail(error, "kind_tolerance must be positive and finite");
  }
  if (!std::isfinite(omega_ref) || !(omega_ref > 0)) {
    return Fail(error, "omega_ref must be positive and finite");
  }
  if (!std::isfinite(drift_time) || !(drift_time >= 0)) {
    return Fail(error, "drift_time must be non-negative and finite");
  }
  if (!std::isfinite(stability_tolerance) || !(stability_tolerance > 0)) {
    return Fail(error, "stability_tolerance must be positive and finite");
  }
  return integrator.IsValid(error);
}

double BodyFrequencyScale(const Body& body) {
  const double mu = body.mu.norm();
  if (!(mu > 0)) return 1.0;
  return std::sqrt(mu / body.inertia.minCoeff());
}

BalancedSolution ClassifyBalanced(const Body& body, const Vec3& omega, const Vec3& gamma,
                                  const ClassifyOptions& options) {
  BalancedSolution solution;
  solution.omega = omega;
  solution.gamma = gamma;
  solution.residual = BalanceResidualNorm(body, omega, gamma);
  const State x = MakeState(omega, gamma);
  solution.energy = Energy(body, x.data());
  const double speed = omega.norm();
  const bool free_top = body.mu.isZero(0.0);
  if (speed <= options.kind_tolerance * options.omega_ref) {
    solution.kind = SolutionKind::kEquilibrium;
  } else if (free_top || gamma.cross(omega).norm() <= options.kind_tolerance * speed) {
    solution.kind = SolutionKind::kStaude;
  } else {
    solution.kind = SolutionKind::kInstantaneous;
  }
  solution.stationary = solution.kind != SolutionKind::kInstantaneous;
  solution.drift = MeasureDrift(body, x, options.drift_time, options.integrator);
  if (solution.stationary) {
    // With μ = 0 and Γ ∦ Ω the state is not a fixed point (Γ precesses), but
    // Γ does not act on Ω: the spectrum of the Ω-motion is that of the fixed
    // point with Γ along Ω.
    State fixed = x;
    if (free_top && speed > 0) fixed.tail<3>() = omega / speed;
    solution.spectrum = LinearStabilityOnLeaf(body, fixed, options.stability_tolerance);
  }
  return solution;
}

bool BalanceOptions::IsValid(std::string* error) const {
  if (num_starts < 1) return Fail(error, "num_starts must be at least 1");
  if (energy && !std::isfinite(*energy)) return Fail(error, "energy must be finite");
  if (!std::isfinite(accept_tolerance) || !(accept_tolerance > 0)) {
    return Fail(error, "accept_tolerance must be positive and finite");
  }
  if (!std::isfinite(dedup_tolerance) || !(dedup_tolerance > 0)) {
    return Fail(error, "dedup_tolerance must be positive and finite");
  }
  if (max_iterations < 1) return Fail(error, "max_iterations must be at least 1");
  ClassifyOptions checked = classify;
  checked.omega_ref = 1.0;  // set from the body by SolveBalance
  return checked.IsValid(error);
}

bool SolveBalance(const Body& body, const BalanceOptions& options, BalanceResult* result,
                  std::string* error) {
  if (!body.IsValid(error) || !options.IsValid(error)) return false;
  *result = BalanceResult();
  const double omega_ref = BodyFrequencyScale(body);
  BalanceCostFunctor residual;
  residual.body = body;
  residual.omega_ref = omega_ref;
  residual.energy_ref = body.inertia.minCoeff() * omega_ref * omega_ref;
  if (options.energy) {
    residual.energy_weight = 1.0;
    residual.energy = *options.energy;
    residual.energy_ref = std::max(residual.energy_ref, std::abs(*options.energy));
  }
  ClassifyOptions classify = options.classify;
  classify.omega_ref = omega_ref;

  for (int start = 0; start < options.num_starts; ++start) {
    // Γ and the direction of Ω uniform on S², |Ω| log-uniform within a
    // factor 4 of ω_ref; with an energy, Ω scaled onto H = h (the legacy
    // sampler's law) where the kinetic energy h + ⟨μ, Γ⟩ is positive.
    SeededStream stream(options.seed, StreamPurpose::kSearchStarts,
                        static_cast<std::uint64_t>(start));
    const auto [gamma, direction] = DrawLegacyDirections(stream);
    const double speed = omega_ref * std::exp(std::log(4.0) * (2.0 * stream.NextUniform() - 1.0));
    Vec3 omega = speed * direction;
    if (options.energy) {
      if (const std::optional<State> x = LegacyStateAt(body, *options.energy, gamma, direction)) {
        omega = x->head<3>();
      }
    }
    ++result->starts;
    internal::PolishedPoint point =
        internal::SolveBalanceFrom(residual, omega, gamma, options.max_iterations);
    if (!(point.max_residual <= options.accept_tolerance)) continue;
    ++result->converged;
    // Ω enters the balance quadratically, so near Ω = 0 Levenberg–Marquardt
    // converges only sublinearly and stops with |Ω| ~ √residual. A point
    // that close to rest is snapped onto the equilibrium it approaches when
    // that is itself a solution (Γ = ±μ/|μ|; any Γ for μ = 0).
    if (point.omega.norm() <= 10.0 * std::sqrt(options.accept_tolerance) * omega_ref) {
      internal::PolishedPoint rest = point;
      rest.omega.setZero();
      if (!body.mu.isZero(0.0)) {
        rest.gamma = std::copysign(1.0, body.mu.dot(point.gamma)) * body.mu.normalized();
      }
      double r[BalanceCostFunctor::kNumResiduals];
      residual(rest.omega.data(), rest.gamma.data(), r);
      rest.max_residual = 0.0;
      for (double value : r) rest.max_residual = std::max(rest.max_residual, std::abs(value));
      if (rest.max_residual <= options.accept_tolerance) point = rest;
    }
    const State x = MakeState(point.omega, point.gamma);
    const double tolerance = options.dedup_tolerance * (1.0 + point.omega.norm() / omega_ref);
    // The free top at rest is one state whatever Γ (Γ does not act): one
    // representative of that continuum.
    const bool free_rest = body.mu.isZero(0.0) && point.omega.isZero(0.0);
    const bool seen = std::any_of(
        result->solutions.begin(), result->solutions.end(), [&](const BalancedSolution& s) {
          if (free_rest) return s.omega.isZero(0.0);
          return (MakeState(s.omega, s.gamma) - x).cwiseAbs().maxCoeff() <= tolerance;
        });
    if (seen) continue;
    result->solutions.push_back(ClassifyBalanced(body, point.omega, point.gamma, classify));
    result->solutions.back().representative = free_rest;
  }
  return true;
}

}  // namespace atlas
