#include "core/invariants.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace atlas {
namespace {

constexpr std::array<Invariant, 7> kAll = {
    Invariant::kEnergy,   Invariant::kCasimir,      Invariant::kArea,
    Invariant::kEuler,    Invariant::kLagrange,     Invariant::kKovalevskaya,
    Invariant::kGoryachevChaplygin};

bool Near(double a, double b, double tolerance) {
  return std::abs(a - b) <= tolerance * std::max(std::abs(a), std::abs(b));
}

// I1 = I2 = k·I3.
bool EquatorialRatio(const Vec3& I, double k, double tolerance) {
  return Near(I[0], I[1], tolerance) && Near(I[0], k * I[2], tolerance);
}

bool MuIsZero(const Body& body) { return body.mu.isZero(0.0); }

// μ ∥ e_axis, and not zero.
bool MuAlong(const Body& body, int axis, double tolerance) {
  const double norm = body.mu.norm();
  if (norm == 0) return false;
  for (int i = 0; i < 3; ++i) {
    if (i != axis && std::abs(body.mu[i]) > tolerance * norm) return false;
  }
  return true;
}

bool IsKovalevskaya(const Body& body, double tolerance) {
  return EquatorialRatio(body.inertia, 2.0, tolerance) && MuAlong(body, 0, tolerance);
}

bool IsGoryachevChaplyginBody(const Body& body, double tolerance) {
  return EquatorialRatio(body.inertia, 4.0, tolerance) && MuAlong(body, 0, tolerance);
}

bool IsLagrange(const Body& body, double tolerance) {
  return Near(body.inertia[0], body.inertia[1], tolerance) && MuAlong(body, 2, tolerance);
}

}  // namespace

std::span<const Invariant> AllInvariants() { return kAll; }

std::string_view InvariantName(Invariant invariant) {
  switch (invariant) {
    case Invariant::kEnergy: return "energy";
    case Invariant::kCasimir: return "casimir";
    case Invariant::kArea: return "area";
    case Invariant::kEuler: return "euler";
    case Invariant::kLagrange: return "lagrange";
    case Invariant::kKovalevskaya: return "kovalevskaya";
    case Invariant::kGoryachevChaplygin: return "goryachev_chaplygin";
  }
  return "?";
}

double EvaluateInvariant(Invariant invariant, const Body& body, const State& x) {
  const Vec3 omega = x.head<3>(), gamma = x.tail<3>();
  const Vec3 m = body.inertia.cwiseProduct(omega);
  const double c_over_i3 = body.mu[0] / body.inertia[2];
  switch (invariant) {
    case Invariant::kEnergy: return Energy(body, x.data());
    case Invariant::kCasimir: return gamma.squaredNorm();
    case Invariant::kArea: return m.dot(gamma);
    case Invariant::kEuler: return m.squaredNorm();
    case Invariant::kLagrange: return omega[2];
    case Invariant::kKovalevskaya: {
      // ξ = (ω1 + iω2)² + (c/I3)(γ1 + iγ2); the integral is |ξ|².
      const double re = omega[0] * omega[0] - omega[1] * omega[1] + c_over_i3 * gamma[0];
      const double im = 2 * omega[0] * omega[1] + c_over_i3 * gamma[1];
      return re * re + im * im;
    }
    case Invariant::kGoryachevChaplygin:
      return omega[2] * (omega[0] * omega[0] + omega[1] * omega[1]) +
             c_over_i3 * omega[0] * gamma[2];
  }
  return 0;
}

bool InvariantHolds(Invariant invariant, const Body& body, const State& x, double tolerance) {
  switch (invariant) {
    case Invariant::kEnergy:
    case Invariant::kCasimir:
    case Invariant::kArea: return true;
    case Invariant::kEuler: return MuIsZero(body);
    case Invariant::kLagrange: return IsLagrange(body, tolerance);
    case Invariant::kKovalevskaya: return IsKovalevskaya(body, tolerance);
    case Invariant::kGoryachevChaplygin: {
      // d/dt of the G–C quantity is (c/I1) ω2 ⟨IΩ,Γ⟩: it needs area 0.
      const Vec3 m = body.inertia.cwiseProduct(x.head<3>());
      const double area = m.dot(x.tail<3>());
      return IsGoryachevChaplyginBody(body, tolerance) &&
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

std::string_view Regime(const Body& body, double tolerance) {
  const Vec3& I = body.inertia;
  if (Near(I[0], I[1], tolerance) && Near(I[1], I[2], tolerance)) return "spherical";
  if (MuIsZero(body)) return "euler";
  if (IsKovalevskaya(body, tolerance)) return "kovalevskaya";
  if (IsGoryachevChaplyginBody(body, tolerance)) return "goryachev_chaplygin";
  if (IsLagrange(body, tolerance)) return "lagrange";
  return "generic";
}

InvariantMonitor::InvariantMonitor(const Body& body, const State& x0, double tolerance)
    : body_(body) {
  for (Invariant invariant : HoldingInvariants(body, x0, tolerance)) {
    const double value = EvaluateInvariant(invariant, body, x0);
    tracks_.push_back({invariant, value, value, 0.0});
  }
}

void InvariantMonitor::Observe(const State& x) {
  for (Track& track : tracks_) {
    track.final = EvaluateInvariant(track.invariant, body_, x);
    track.max_abs_drift = std::max(track.max_abs_drift, std::abs(track.final - track.initial));
  }
}

bool IsPhysical(const Vec3& I) {
  return I[0] <= I[1] + I[2] && I[1] <= I[0] + I[2] && I[2] <= I[0] + I[1];
}

}  // namespace atlas
