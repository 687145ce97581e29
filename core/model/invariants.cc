#include "core/invariants.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace atlas {
namespace {

constexpr std::array<Invariant, 7> kAll = {Invariant::kEnergy,
                                           Invariant::kCasimir,
                                           Invariant::kArea,
                                           Invariant::kEuler,
                                           Invariant::kLagrange,
                                           Invariant::kKovalevskaya,
                                           Invariant::kGoryachevChaplygin};

// The frame `invariant` is evaluated in for this body: its case's frame if the
// body is that case, else the body frame with c = μ1 (μ3 for Lagrange).
CaseFrame EvaluationFrame(Invariant invariant, const Body& body, double tolerance) {
  if (auto frame = FindCaseFrame(CaseOf(invariant), body, tolerance)) return *frame;
  CaseFrame frame;
  frame.inertia_3 = body.inertia[2];
  frame.mu_on_axis = invariant == Invariant::kLagrange ? body.mu[2] : body.mu[0];
  return frame;
}

double EvaluateInFrame(Invariant invariant, const Body& body, const CaseFrame& frame,
                       const State& x) {
  const Vec3 omega = x.head<3>(), gamma = x.tail<3>();
  const Vec3 m = body.inertia.cwiseProduct(omega);
  switch (invariant) {
    case Invariant::kEnergy:
      return Energy(body, x.data());
    case Invariant::kCasimir:
      return gamma.squaredNorm();
    case Invariant::kArea:
      return m.dot(gamma);
    case Invariant::kEuler:
      return m.squaredNorm();
    default:
      break;
  }
  const Vec3 w = frame.rotation * omega, g = frame.rotation * gamma;
  const double c_over_i3 = frame.mu_on_axis / frame.inertia_3;
  switch (invariant) {
    case Invariant::kLagrange:
      return w[2];
    case Invariant::kKovalevskaya: {
      // ξ = (ω1 + iω2)² + (c/I3)(γ1 + iγ2); the integral is |ξ|².
      const double re = w[0] * w[0] - w[1] * w[1] + c_over_i3 * g[0];
      const double im = 2 * w[0] * w[1] + c_over_i3 * g[1];
      return re * re + im * im;
    }
    case Invariant::kGoryachevChaplygin:
      return w[2] * (w[0] * w[0] + w[1] * w[1]) + c_over_i3 * w[0] * g[2];
    default:
      return 0;
  }
}

}  // namespace

std::span<const Invariant> AllInvariants() { return kAll; }

std::string_view InvariantName(Invariant invariant) {
  switch (invariant) {
    case Invariant::kEnergy:
      return "energy";
    case Invariant::kCasimir:
      return "casimir";
    case Invariant::kArea:
      return "area";
    case Invariant::kEuler:
      return "euler";
    case Invariant::kLagrange:
      return "lagrange";
    case Invariant::kKovalevskaya:
      return "kovalevskaya";
    case Invariant::kGoryachevChaplygin:
      return "goryachev_chaplygin";
  }
  return "?";
}

IntegrableCase CaseOf(Invariant invariant) {
  switch (invariant) {
    case Invariant::kEuler:
      return IntegrableCase::kEuler;
    case Invariant::kLagrange:
      return IntegrableCase::kLagrange;
    case Invariant::kKovalevskaya:
      return IntegrableCase::kKovalevskaya;
    case Invariant::kGoryachevChaplygin:
      return IntegrableCase::kGoryachevChaplygin;
    default:
      return IntegrableCase::kGeneric;
  }
}

double EvaluateInvariant(Invariant invariant, const Body& body, const State& x, double tolerance) {
  return EvaluateInFrame(invariant, body, EvaluationFrame(invariant, body, tolerance), x);
}

bool InvariantHolds(Invariant invariant, const Body& body, const State& x, double tolerance) {
  switch (invariant) {
    case Invariant::kEnergy:
    case Invariant::kCasimir:
    case Invariant::kArea:
      return true;
    case Invariant::kEuler:
      return body.mu.isZero(0.0);
    case Invariant::kLagrange:
    case Invariant::kKovalevskaya:
      return FindCaseFrame(CaseOf(invariant), body, tolerance).has_value();
    case Invariant::kGoryachevChaplygin: {
      // d/dt of the G–C quantity is (c/I1) ω2 ⟨IΩ,Γ⟩ (case frame): it needs area 0.
      const Vec3 m = body.inertia.cwiseProduct(x.head<3>());
      const double area = m.dot(x.tail<3>());
      return FindCaseFrame(IntegrableCase::kGoryachevChaplygin, body, tolerance).has_value() &&
             std::abs(area) <= tolerance * std::max(1.0, m.norm());
    }
  }
  return false;
}

std::vector<Invariant> HoldingInvariants(const Body& body, const State& x, double tolerance) {
  std::vector<Invariant> holding;
  for (Invariant invariant : kAll) {
    if (InvariantHolds(invariant, body, x, tolerance)) holding.push_back(invariant);
  }
  return holding;
}

InvariantMonitor::InvariantMonitor(const Body& body, const State& x0, double tolerance)
    : body_(body) {
  for (Invariant invariant : HoldingInvariants(body, x0, tolerance)) {
    frames_.push_back(EvaluationFrame(invariant, body, tolerance));
    const double value = EvaluateInFrame(invariant, body, frames_.back(), x0);
    tracks_.push_back({invariant, value, value, 0.0});
  }
}

void InvariantMonitor::Observe(const State& x) {
  for (std::size_t k = 0; k < tracks_.size(); ++k) {
    Track& track = tracks_[k];
    track.final = EvaluateInFrame(track.invariant, body_, frames_[k], x);
    track.max_abs_drift = std::max(track.max_abs_drift, std::abs(track.final - track.initial));
  }
}

bool IsPhysical(const Vec3& I) {
  // A body on the boundary I_i = I_j + I_k (a flat one) is physical, but its
  // moments are decimals rounded to doubles (½ ulp each) and the sum rounds
  // once more: together ≤ ε·ΣI off, so the boundary is allowed 4ε·ΣI.
  const double slack = 4 * std::numeric_limits<double>::epsilon() * (I[0] + I[1] + I[2]);
  return I[0] <= I[1] + I[2] + slack && I[1] <= I[0] + I[2] + slack && I[2] <= I[0] + I[1] + slack;
}

}  // namespace atlas
