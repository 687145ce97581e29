#include "core/staude.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <sstream>

#include "core/counter_rng.h"
#include "core/energy_surface_sampler.h"

namespace atlas {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool Fail(std::string* error, const std::string& message) {
  if (error) *error = message;
  return false;
}

// The moments grouped into eigenspaces: indices whose moments agree to
// 1e-12 relative (a body given as (2, 2, 1) is meant to be symmetric).
struct Eigenspace {
  double value = 0.0;
  std::vector<int> indices;
  bool orthogonal_to_mu = false;  // μ_i = 0 for every index
};

std::vector<Eigenspace> Eigenspaces(const Body& body) {
  std::vector<int> order = {0, 1, 2};
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return body.inertia[a] < body.inertia[b]; });
  const double same = 1e-12 * body.inertia.maxCoeff();
  std::vector<Eigenspace> spaces;
  for (int i : order) {
    if (spaces.empty() || body.inertia[i] - spaces.back().value > same) {
      spaces.push_back({body.inertia[i], {}, true});
    }
    spaces.back().indices.push_back(i);
    if (body.mu[i] != 0.0) spaces.back().orthogonal_to_mu = false;
  }
  return spaces;
}

// λ on a pencil branch as a function of u ∈ (0, 1), and dλ/du: linear on a
// finite interval, λ = a + S u/(1 − u) towards +∞, λ = b − S (1 − u)/u
// towards −∞, with S the largest moment.
struct BranchMap {
  double lower, upper, scale;

  double Parameter(double u) const {
    if (std::isinf(upper)) return lower + scale * u / (1.0 - u);
    if (std::isinf(lower)) return upper - scale * (1.0 - u) / u;
    return lower + (upper - lower) * u;
  }
  double Slope(double u) const {
    if (std::isinf(upper)) return scale / ((1.0 - u) * (1.0 - u));
    if (std::isinf(lower)) return scale / (u * u);
    return upper - lower;
  }
};

BranchMap MapOf(const Body& body, const StaudeBranch& branch) {
  double scale = body.inertia.maxCoeff();
  if (branch.type == StaudeBranchType::kEigenspace) {
    scale = std::max(branch.lower, BodyFrequencyScale(body) * BodyFrequencyScale(body));
  }
  return {branch.lower, branch.upper, scale};
}

// H(λ) and dH/dλ on the pencil: with n_i = μ_i/(I_i − λ), r = |n|,
// m = ⟨μ, n⟩, the state Ω = √r Γ, Γ = −n/r has H = (3/2) m/r + ½ λ r
// (use Σ I_i n_i² = m + λ r²), and dn_i/dλ = n_i/(I_i − λ).
void PencilEnergy(const Body& body, double lambda, double* energy, double* slope) {
  double m = 0, dm = 0, r2 = 0, dr2 = 0;
  for (int i = 0; i < 3; ++i) {
    if (body.mu[i] == 0.0) continue;
    const double gap = body.inertia[i] - lambda;
    const double n = body.mu[i] / gap;
    m += body.mu[i] * n;
    dm += body.mu[i] * n / gap;
    r2 += n * n;
    dr2 += 2.0 * n * n / gap;
  }
  const double r = std::sqrt(r2), dr = dr2 / (2.0 * r);
  *energy = 1.5 * m / r + 0.5 * lambda * r;
  if (slope) *slope = 1.5 * (dm / r - m * dr / r2) + 0.5 * r + 0.5 * lambda * dr;
}

// Chebyshev points of (0, 1), clustered at both ends, plus 10^-k and
// 1 − 10^-k for k = 2…14: the branch ends carry ω → ∞ (a pole) or ω → 0
// (an equilibrium), and roots hide there at extreme energies.
std::vector<double> RootGrid(int samples) {
  std::vector<double> grid;
  for (int k = 0; k < samples; ++k) {
    grid.push_back(0.5 * (1.0 - std::cos(M_PI * (k + 0.5) / samples)));
  }
  for (int k = 2; k <= 14; ++k) {
    grid.push_back(std::pow(10.0, -k));
    grid.push_back(1.0 - std::pow(10.0, -k));
  }
  std::sort(grid.begin(), grid.end());
  grid.erase(std::unique(grid.begin(), grid.end()), grid.end());
  return grid;
}

template <typename F>
double Root(F f, double a, double b, double fa, double fb) {
  boost::uintmax_t iterations = 200;
  try {
    auto bracket = boost::math::tools::toms748_solve(
        f, a, b, fa, fb, boost::math::tools::eps_tolerance<double>(52), iterations);
    return 0.5 * (bracket.first + bracket.second);
  } catch (const std::exception&) {
    return 0.5 * (a + b);
  }
}

// Roots u ∈ (0, 1) of H(λ(u)) = h on a pencil branch, counted between the
// extrema of H (where it is monotone).
std::vector<double> PencilRoots(const Body& body, const BranchMap& map, double h, int samples,
                                double energy_ref) {
  auto g = [&](double u) {
    double energy;
    PencilEnergy(body, map.Parameter(u), &energy, nullptr);
    return energy - h;
  };
  auto dg = [&](double u) {
    double energy, slope;
    PencilEnergy(body, map.Parameter(u), &energy, &slope);
    return slope * map.Slope(u);
  };
  const std::vector<double> grid = RootGrid(samples);
  std::vector<double> breaks = {grid.front()};
  std::vector<double> roots;
  double previous_slope = dg(grid.front());
  for (std::size_t k = 1; k < grid.size(); ++k) {
    const double slope = dg(grid[k]);
    if (previous_slope * slope < 0) {
      const double extremum = Root(dg, grid[k - 1], grid[k], previous_slope, slope);
      breaks.push_back(extremum);
      // A tangency (double root) at the extremum itself.
      if (std::abs(g(extremum)) <= 1e-13 * energy_ref) roots.push_back(extremum);
    }
    previous_slope = slope;
  }
  breaks.push_back(grid.back());
  for (std::size_t k = 1; k < breaks.size(); ++k) {
    const double a = breaks[k - 1], b = breaks[k];
    const double ga = g(a), gb = g(b);
    if (ga == 0.0) roots.push_back(a);
    if (ga * gb < 0) roots.push_back(Root(g, a, b, ga, gb));
  }
  if (g(breaks.back()) == 0.0) roots.push_back(breaks.back());
  return roots;
}

// Roots s > |p| of H(s) = ½ I_v s + (3/2) c / s = h, c = ⟨μ, p⟩:
// I_v s² − 2 h s + 3c = 0, solved without cancellation.
std::vector<double> EigenspaceRoots(const Body& body, const StaudeBranch& branch, double h) {
  const double v = branch.eigenvalue, c = body.mu.dot(branch.p);
  std::vector<double> candidates;
  if (c == 0.0) {
    candidates.push_back(2.0 * h / v);
  } else {
    const double disc = h * h - 3.0 * v * c;
    if (disc < 0) return {};
    const double q = h + std::copysign(std::sqrt(disc), h);
    if (q != 0.0) {
      candidates.push_back(q / v);
      candidates.push_back(3.0 * c / q);
    }
  }
  std::vector<double> roots;
  for (double s : candidates) {
    if (s > 0 && s >= branch.lower) roots.push_back(s);
  }
  return roots;
}

// Maps a rotation to its representative under the body's continuous
// symmetry: rotations of an eigenspace E (dim ≥ 2) orthogonal to μ turn Γ's
// E-part onto +f, the first axis of E.
State Canonical(const std::vector<Eigenspace>& spaces, const State& x) {
  State y = x;
  for (const Eigenspace& space : spaces) {
    if (!space.orthogonal_to_mu || space.indices.size() < 2) continue;
    if (space.indices.size() == 3) {
      const Eigen::Quaterniond turn =
          Eigen::Quaterniond::FromTwoVectors(y.tail<3>(), Vec3::UnitX());
      const Vec3 omega = turn * Vec3(y.head<3>()), gamma = turn * Vec3(y.tail<3>());
      y << omega, gamma;
      continue;
    }
    const int a = space.indices[0], b = space.indices[1];
    const double length = std::hypot(y[3 + a], y[3 + b]);
    if (!(length > 0)) continue;
    const double c = y[3 + a] / length, s = y[3 + b] / length;
    for (int offset : {0, 3}) {
      const double ya = y[offset + a], yb = y[offset + b];
      y[offset + a] = c * ya + s * yb;
      y[offset + b] = -s * ya + c * yb;
    }
  }
  return y;
}

// Newton from a stalled Levenberg–Marquardt point: near a crossing it
// converges linearly (the distance about halves per step) until the
// quadratic regime, at round-off within 7–10 steps from 2–5e-4 (measured at
// the crossing of the tests); 100 leaves room for slower ones.
constexpr int kPolishIterations = 100;

// The residual rows of a root evaluated in doubles: each is a sum of a few
// products, rounded to ε relative to its largest term, and the root itself
// is representable only to ε·|x|. The balance rows carry terms
// ((I_j − I_k)/I_i) Ω_j Ω_k/ω_ref², up to (I_max/I_min)(|Ω|/ω_ref)² (59 at
// the publication plane's corners), the Staude rows |Ω|/ω_ref, the energy
// row O(1) (E ≥ |h|, and the kinetic energy is ≤ |h| + |μ| ≤ 2E). The 64 of
// 64ε covers that anisotropy: on exact rotations rounded to doubles at those
// corners the residual stays within 3 % of the bound (measured by a check
// outside the tests). A Levenberg–Marquardt
// stall near a crossing is at ~1e-10.
bool AtRoundOff(const internal::PolishedPoint& point, double omega_ref) {
  const double speed = point.omega.norm() / omega_ref;
  return point.max_residual <=
         64.0 * std::numeric_limits<double>::epsilon() * (1.0 + speed * speed);
}

StaudeRotation MakeRotation(const Body& body, const Vec3& omega, const Vec3& gamma, int branch,
                            double parameter, bool representative, double tolerance) {
  StaudeRotation rotation;
  rotation.omega = omega;
  rotation.gamma = gamma;
  const State x = MakeState(omega, gamma);
  rotation.energy = Energy(body, x.data());
  rotation.area = body.inertia.cwiseProduct(omega).dot(gamma);
  rotation.branch = branch;
  rotation.parameter = parameter;
  rotation.equilibrium = omega.isZero(0.0);
  rotation.representative = representative;
  const double mu = body.mu.norm();
  const Vec3 i_gamma = body.inertia.cwiseProduct(gamma);
  rotation.cone_residual =
      mu > 0 ? std::abs(StaudeConeDeterminant(body, gamma)) / (i_gamma.norm() * mu) : 0.0;
  rotation.balance_residual = BalanceResidualNorm(body, omega, gamma);
  rotation.spectrum = LinearStabilityOnLeaf(body, x, tolerance);
  return rotation;
}

}  // namespace

double StaudeConeDeterminant(const Body& body, const Vec3& e) {
  return body.mu.dot(e.cross(body.inertia.cwiseProduct(e)));
}

std::string StaudeBranch::Describe() const {
  std::ostringstream text;
  auto end = [](double value) {
    std::ostringstream s;
    if (std::isinf(value)) {
      s << (value < 0 ? "-inf" : "inf");
    } else {
      s << value;
    }
    return s.str();
  };
  if (type == StaudeBranchType::kPencil) {
    text << "pencil lambda in (" << end(lower) << ", " << end(upper) << ")";
  } else {
    text << "eigenspace lambda = " << eigenvalue << ", sigma = " << (sign > 0 ? "+" : "-")
         << ", omega^2 >= " << lower << (continuum ? " (symmetric continuum)" : "");
  }
  return text.str();
}

std::vector<StaudeBranch> StaudeBranches(const Body& body) {
  const std::vector<Eigenspace> spaces = Eigenspaces(body);
  std::vector<StaudeBranch> branches;
  if (!body.mu.isZero(0.0)) {
    std::vector<double> poles = {-kInf};
    for (const Eigenspace& space : spaces) {
      if (!space.orthogonal_to_mu) poles.push_back(space.value);
    }
    poles.push_back(kInf);
    for (std::size_t k = 1; k < poles.size(); ++k) {
      StaudeBranch branch;
      branch.type = StaudeBranchType::kPencil;
      branch.lower = poles[k - 1];
      branch.upper = poles[k];
      branches.push_back(branch);
    }
  }
  for (const Eigenspace& space : spaces) {
    if (!space.orthogonal_to_mu) continue;
    StaudeBranch branch;
    branch.type = StaudeBranchType::kEigenspace;
    branch.eigenvalue = space.value;
    for (int i = 0; i < 3; ++i) {
      const bool inside =
          std::find(space.indices.begin(), space.indices.end(), i) != space.indices.end();
      if (!inside && body.mu[i] != 0.0) branch.p[i] = body.mu[i] / (body.inertia[i] - space.value);
    }
    branch.lower = branch.p.norm();
    branch.upper = kInf;
    branch.f = Vec3::Unit(space.indices.front());
    branch.continuum = space.indices.size() >= 2;
    branch.sign = 1;
    branches.push_back(branch);
    if (!branch.continuum) {
      branch.sign = -1;
      branches.push_back(branch);
    }
  }
  return branches;
}

StaudePoint EvaluateStaudeBranch(const Body& body, const StaudeBranch& branch, double parameter) {
  StaudePoint point;
  if (branch.type == StaudeBranchType::kPencil) {
    Vec3 n = Vec3::Zero();
    for (int i = 0; i < 3; ++i) {
      if (body.mu[i] != 0.0) n[i] = body.mu[i] / (body.inertia[i] - parameter);
    }
    const double r = n.norm();
    point.gamma = -n / r;
    point.omega = std::sqrt(r);
  } else {
    const double s = parameter;
    const double ratio = branch.lower / s;
    const double along = std::sqrt(std::max(0.0, 1.0 - ratio * ratio));
    point.gamma = -branch.p / s + branch.sign * along * branch.f;
    point.omega = std::sqrt(s);
  }
  const State x = MakeState(point.omega * point.gamma, point.gamma);
  point.energy = Energy(body, x.data());
  return point;
}

double StaudeBranchEnergySlope(const Body& body, const StaudeBranch& branch, double parameter) {
  if (branch.type == StaudeBranchType::kEigenspace) {
    return 0.5 * branch.eigenvalue - 1.5 * body.mu.dot(branch.p) / (parameter * parameter);
  }
  double energy = 0.0, slope = 0.0;
  PencilEnergy(body, parameter, &energy, &slope);
  return slope;
}

bool StaudeOptions::IsValid(std::string* error) const {
  if (num_starts < 0) return Fail(error, "num_starts must be non-negative");
  if (num_starts > kMaxBalanceStarts) {
    return Fail(error, "num_starts = " + std::to_string(num_starts) + " is more than the " +
                           std::to_string(kMaxBalanceStarts) + " of one search");
  }
  if (samples_per_branch < 8) return Fail(error, "samples_per_branch must be at least 8");
  for (double value :
       {dedup_tolerance, accept_tolerance, equilibrium_tolerance, stability_tolerance}) {
    if (!std::isfinite(value) || !(value > 0)) {
      return Fail(error, "StaudeOptions tolerances must be positive and finite");
    }
  }
  return true;
}

StaudeSearch StaudeRotationsAtEnergy(const Body& body, double h, const StaudeOptions& options) {
  StaudeSearch search;
  const std::vector<Eigenspace> spaces = Eigenspaces(body);
  const std::vector<StaudeBranch> branches = StaudeBranches(body);
  const double omega_ref = BodyFrequencyScale(body);
  const double energy_ref = std::max(body.inertia.minCoeff() * omega_ref * omega_ref, std::abs(h));
  const double mu = body.mu.norm();

  std::vector<State> canonical;  // of search.rotations, for matching
  auto find = [&](const State& x, double radius) {
    const State y = Canonical(spaces, x);
    const double tolerance = radius * (1.0 + y.head<3>().norm() / omega_ref);
    for (std::size_t k = 0; k < canonical.size(); ++k) {
      if ((canonical[k] - y).cwiseAbs().maxCoeff() <= tolerance) return static_cast<int>(k);
    }
    return -1;
  };
  auto add = [&](const Vec3& omega, const Vec3& gamma, int branch, double parameter,
                 bool representative) {
    const State x = MakeState(omega, gamma);
    if (find(x, options.dedup_tolerance) >= 0) return false;
    canonical.push_back(Canonical(spaces, x));
    search.rotations.push_back(MakeRotation(body, omega, gamma, branch, parameter, representative,
                                            options.stability_tolerance));
    return true;
  };

  // The equilibria: Ω = 0, Γ = ±μ/|μ| at H = ∓|μ| (any Γ at H = 0 for μ = 0).
  if (mu > 0) {
    for (double side : {1.0, -1.0}) {
      if (std::abs(h + side * mu) <= options.equilibrium_tolerance * energy_ref) {
        add(Vec3::Zero(), side * body.mu / mu, -1, side * kInf, false);
      }
    }
  } else if (std::abs(h) <= options.equilibrium_tolerance * energy_ref) {
    add(Vec3::Zero(), Vec3::UnitX(), -1, 0.0, true);
  }
  // The 1-D root count along every branch; both senses of rotation.
  for (std::size_t b = 0; b < branches.size(); ++b) {
    const StaudeBranch& branch = branches[b];
    std::vector<double> parameters;
    if (branch.type == StaudeBranchType::kPencil) {
      const BranchMap map = MapOf(body, branch);
      for (double u : PencilRoots(body, map, h, options.samples_per_branch, energy_ref)) {
        parameters.push_back(map.Parameter(u));
      }
    } else {
      parameters = EigenspaceRoots(body, branch, h);
    }
    for (double parameter : parameters) {
      const StaudePoint point = EvaluateStaudeBranch(body, branch, parameter);
      if (!(point.omega > 0)) continue;
      for (double sense : {1.0, -1.0}) {
        add(sense * point.omega * point.gamma, point.gamma, static_cast<int>(b), parameter,
            branch.continuum);
      }
    }
  }
  search.cone_roots = static_cast<int>(search.rotations.size());

  // The Ceres cross-check: the full system from seeded starts.
  BalanceCostFunctor residual;
  residual.body = body;
  residual.omega_ref = omega_ref;
  residual.energy_ref = energy_ref;
  residual.staude_weight = 1.0;
  residual.energy_weight = 1.0;
  residual.energy = h;
  // A Ceres solution is a cone root when within 10·√accept_tolerance: where
  // two branches of the family cross (e.g. the (2,2,1) tilted family meets
  // the axis e1 at θ = 0), the residual grows only quadratically with the
  // distance from the root, so a converged start is only √residual close.
  const double match_radius =
      std::max(options.dedup_tolerance, 10.0 * std::sqrt(options.accept_tolerance));
  std::vector<int> reached;
  for (int start = 0; start < options.num_starts; ++start) {
    // Γ and the direction of Ω uniform on S², Ω scaled onto H = h (the
    // legacy sampler's law); |Ω| = ω_ref where h + ⟨μ, Γ⟩ ≤ 0 leaves no
    // kinetic energy (the energy residual pulls the start onto the surface).
    SeededStream stream(options.seed, StreamPurpose::kSearchStarts,
                        static_cast<std::uint64_t>(start));
    const auto [gamma, direction] = DrawLegacyDirections(stream);
    const std::optional<State> on_surface = LegacyStateAt(body, h, gamma, direction);
    const Vec3 omega = on_surface ? Vec3(on_surface->head<3>()) : Vec3(omega_ref * direction);
    const internal::PolishedPoint point =
        internal::SolveBalanceFrom(residual, omega, gamma, /*max_iterations=*/100);
    if (!(point.max_residual <= options.accept_tolerance)) continue;
    State x = MakeState(point.omega, point.gamma);
    if (mu == 0 && point.omega.norm() <= 1e-8 * omega_ref) {
      x = MakeState(Vec3::Zero(), Vec3::UnitX());  // the free top's continuum of rest states
    }
    int index = find(x, match_radius);
    if (index < 0) {
      // Where branches cross, the residual grows like the cube of the
      // distance across the crossing, and Levenberg–Marquardt stalls within
      // accept_tolerance 2–5e-4 from any root: polish before believing it.
      const internal::PolishedPoint polished = internal::NewtonPolish(
          residual, point.omega, point.gamma, /*max_iterations=*/kPolishIterations);
      x = MakeState(polished.omega, polished.gamma);
      index = find(x, match_radius);
      if (index < 0) {
        if (!AtRoundOff(polished, omega_ref)) {
          ++search.multistart_dropped;
          continue;
        }
        // A true root the one-dimensional count missed (between two of its
        // samples, near a fold): kept, and the search is not consistent.
        ++search.multistart_unmatched;
        const State y = Canonical(spaces, x);
        add(y.head<3>(), y.tail<3>(), -1, 0.0, false);
        index = static_cast<int>(search.rotations.size()) - 1;
      }
    }
    if (std::find(reached.begin(), reached.end(), index) == reached.end()) reached.push_back(index);
  }
  search.multistart_found = static_cast<int>(reached.size());
  search.consistent = search.multistart_unmatched == 0;
  return search;
}

bool FamilyOptions::IsValid(std::string* error) const {
  if (samples_per_branch < 8) return Fail(error, "samples_per_branch must be at least 8");
  if (!std::isfinite(bisection_tolerance) || !(bisection_tolerance > 0)) {
    return Fail(error, "bisection_tolerance must be positive and finite");
  }
  if (!std::isfinite(stability_tolerance) || !(stability_tolerance > 0)) {
    return Fail(error, "stability_tolerance must be positive and finite");
  }
  return true;
}

StaudeFamily ContinueStaudeFamily(const Body& body, const FamilyOptions& options) {
  StaudeFamily family;
  family.branches = StaudeBranches(body);
  for (std::size_t b = 0; b < family.branches.size(); ++b) {
    const StaudeBranch& branch = family.branches[b];
    const BranchMap map = MapOf(body, branch);
    auto parameter_of = [&](double u) {
      return branch.type == StaudeBranchType::kPencil ? map.Parameter(u)
                                                      : branch.lower + map.scale * u / (1.0 - u);
    };
    auto evaluate = [&](double u, FamilyPoint* out) {
      out->branch = static_cast<int>(b);
      out->parameter = parameter_of(u);
      out->point = EvaluateStaudeBranch(body, branch, out->parameter);
      const Vec3 omega = out->point.omega * out->point.gamma;
      out->area = body.inertia.cwiseProduct(omega).dot(out->point.gamma);
      const LeafSpectrum spectrum = LinearStabilityOnLeaf(body, MakeState(omega, out->point.gamma),
                                                          options.stability_tolerance);
      out->verdict = spectrum.verdict;
      out->structure = spectrum.structure;
      out->max_abs_real = spectrum.max_abs_real;
    };
    const int n = options.samples_per_branch;
    // The last decided point of this branch: a change lies between decided points.
    std::optional<SpectralVerdict> last_verdict;
    double last_decided_u = 0.0;
    for (int k = 0; k < n; ++k) {
      const double u = 0.5 * (1.0 - std::cos(M_PI * (k + 0.5) / n));
      FamilyPoint point;
      evaluate(u, &point);
      const bool decided = point.verdict != SpectralVerdict::kUndecided;
      if (decided && last_verdict && point.verdict != *last_verdict) {
        // Bisection on u, keeping the verdict of each end; an undecided probe
        // is the collision itself and ends the search there.
        double lo = last_decided_u, hi = u;
        const SpectralVerdict verdict_lo = *last_verdict;
        for (int iteration = 0; iteration < 200; ++iteration) {
          const double mid = 0.5 * (lo + hi);
          const double width = std::abs(parameter_of(hi) - parameter_of(lo));
          if (width <= options.bisection_tolerance * (1.0 + std::abs(parameter_of(mid))) ||
              mid <= lo || mid >= hi) {
            break;
          }
          FamilyPoint probe;
          evaluate(mid, &probe);
          if (probe.verdict == SpectralVerdict::kUndecided) {
            lo = hi = mid;
            break;
          }
          (probe.verdict == verdict_lo ? lo : hi) = mid;
        }
        StabilityChange change;
        change.branch = static_cast<int>(b);
        change.parameter = parameter_of(0.5 * (lo + hi));
        change.point = EvaluateStaudeBranch(body, branch, change.parameter);
        change.stable_above = verdict_lo != SpectralVerdict::kStable;
        family.changes.push_back(change);
      }
      family.points.push_back(point);
      if (decided) {
        last_verdict = point.verdict;
        last_decided_u = u;
      }
    }
  }
  return family;
}

std::string StaudeFamilyCsv(const StaudeFamily& family) {
  std::string csv =
      "branch,type,parameter,omega,omega_1,omega_2,omega_3,gamma_1,gamma_2,gamma_3,"
      "energy,area,stable,max_abs_real_eigenvalue,verdict,structure\n";
  char row[512];  // 11 numbers of at most 24 characters and four short names
  for (const FamilyPoint& p : family.points) {
    const StaudeBranch& branch = family.branches[p.branch];
    const Vec3 omega = p.point.omega * p.point.gamma;
    const char* stable = p.verdict == SpectralVerdict::kStable     ? "1"
                         : p.verdict == SpectralVerdict::kUnstable ? "0"
                                                                   : "";
    std::snprintf(
        row, sizeof row,
        "%d,%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%s,%.17g,%s,%s\n",
        p.branch, branch.type == StaudeBranchType::kPencil ? "pencil" : "eigenspace", p.parameter,
        p.point.omega, omega[0], omega[1], omega[2], p.point.gamma[0], p.point.gamma[1],
        p.point.gamma[2], p.point.energy, p.area, stable, p.max_abs_real,
        SpectralVerdictName(p.verdict).data(), SpectrumStructureName(p.structure).data());
    csv += row;
  }
  return csv;
}

}  // namespace atlas
