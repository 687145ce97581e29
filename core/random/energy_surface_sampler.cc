#include "core/energy_surface_sampler.h"

#include <cmath>
#include <numbers>

#include "core/counter_rng.h"

namespace atlas {
namespace {

constexpr std::string_view kMeasureNames[] = {"microcanonical", "leaf", "legacy"};

// The sampler the atlas used before the invariant ones: Γ and a direction d,
// each uniform on S², drawn again while h + ⟨μ,Γ⟩ ≤ 0 or `place` finds no
// state at them; `place(Γ, d, K)`, K = h + ⟨μ,Γ⟩ > 0, gives the draw's state
// or nothing.
template <class Place>
std::optional<State> DrawLegacyPlaced(const Body& body, double energy, SampleStream& stream,
                                      Place place) {
  for (int attempt = 0; attempt < kMaxDrawAttempts; ++attempt) {
    const auto [gamma, direction] = DrawLegacyDirections(stream);
    // ½⟨IΩ,Ω⟩ = h + ⟨μ,Γ⟩ on the energy surface H = h.
    const double kinetic = energy + body.mu.dot(gamma);
    if (!(kinetic > 0)) continue;
    if (std::optional<State> x = place(gamma, direction, kinetic)) return x;
  }
  return std::nullopt;
}

// The legacy sampler itself: each draw placed by LegacyStateAt.
std::optional<State> DrawLegacy(const Body& body, double energy, SampleStream& stream) {
  return DrawLegacyPlaced(body, energy, stream,
                          [&](const Vec3& gamma, const Vec3& direction, double /*kinetic*/) {
                            return LegacyStateAt(body, energy, gamma, direction);
                          });
}

// The plane ⟨M,Γ⟩ = ℓ at Γ (|Γ| = 1) where the kinetic energy is K =
// h + ⟨μ,Γ⟩: its least kinetic energy is ℓ²/(2⟨IΓ,Γ⟩), at M* = ℓ IΓ/⟨IΓ,Γ⟩,
// and `spare` is what is left of K above it (negative: the leaf misses the
// energy surface at this Γ).
struct LeafPlane {
  Vec3 inertia_gamma;  // IΓ
  double g;            // ⟨IΓ,Γ⟩
  double spare;        // K − ℓ²/(2⟨IΓ,Γ⟩)
};
LeafPlane LeafPlaneAt(const Body& body, double kinetic, double area, const Vec3& gamma) {
  LeafPlane plane;
  plane.inertia_gamma = body.inertia.cwiseProduct(gamma);
  plane.g = gamma.dot(plane.inertia_gamma);
  plane.spare = kinetic - area * area / (2.0 * plane.g);
  return plane;
}

// The leaf measure by rejection from Γ uniform on S²: accept with
// probability √(I_min/⟨IΓ,Γ⟩) ≤ 1 (the density ∝ ⟨IΓ,Γ⟩^{−1/2} over its
// largest value) where Γ is in the leaf's region. Each attempt takes four
// uniforms, the angle's among them, whether it is accepted or not: which
// attempt is accepted depends on h only through the region.
std::optional<State> DrawLeaf(const Body& body, double energy, double area, SampleStream& stream) {
  const double smallest_moment = body.inertia.minCoeff();
  for (int attempt = 0; attempt < kMaxDrawAttempts; ++attempt) {
    const Vec3 gamma = stream.NextOnSphere();
    const double u_accept = stream.NextUniform();
    const double u_angle = stream.NextUniform();
    const double inertia_along = gamma.dot(body.inertia.cwiseProduct(gamma));  // ⟨IΓ,Γ⟩
    if (!(u_accept * u_accept * inertia_along < smallest_moment)) continue;  // u < √(I_min/⟨IΓ,Γ⟩)
    if (std::optional<State> x = LeafStateAt(body, energy, area, gamma, u_angle)) return x;
  }
  return std::nullopt;
}

}  // namespace

std::vector<std::string> EnsembleMeasureNames() {
  return {std::begin(kMeasureNames), std::end(kMeasureNames)};
}

std::string_view EnsembleMeasureName(EnsembleMeasure measure) {
  return kMeasureNames[static_cast<int>(measure)];
}

std::optional<EnsembleMeasure> EnsembleMeasureFromName(std::string_view name) {
  for (int k = 0; k < 3; ++k) {
    if (kMeasureNames[k] == name) return static_cast<EnsembleMeasure>(k);
  }
  return std::nullopt;
}

std::array<Vec3, 2> CompleteFrame(const Vec3& axis) {
  // Start from the coordinate axis least aligned with `axis` (the first of
  // a tie), so that its part normal to `axis` is far from zero.
  int least = 0;
  for (int k = 1; k < 3; ++k) {
    if (std::fabs(axis[k]) < std::fabs(axis[least])) least = k;
  }
  Vec3 a = -axis[least] * axis;
  a[least] += 1.0;
  a.normalize();
  return {a, axis.cross(a)};
}

State MicrocanonicalState(const Body& body, double energy, const std::array<double, 4>& u) {
  const double h = energy;
  const double c = body.mu.norm();
  // s = ⟨μ̂,Γ⟩ has the density ∝ √(h + c s) on [s_min, 1], s_min = max(−1, −h/c):
  // the energy surface's area over each Γ (docs/model.md). With K = h + c s
  // (the kinetic energy) its CDF is (K^{3/2} − b^{3/2})/(a^{3/2} − b^{3/2}),
  // a = h + c and b = h + c s_min, so K = (b^{3/2} + u (a^{3/2} − b^{3/2}))^{2/3}.
  // Written as below, K and 1 + s keep their relative precision everywhere:
  // K − b near s_min, and the whole range when c ≪ h. 1 − s does not: it is
  // a difference, (a − K)/c or 2 − (1 + s), that cancels as u → 1 (s → 1),
  // to an absolute precision of about an ulp of a/c or of 2.
  Vec3 gamma;
  double kinetic = h;  // K
  if (c == 0) {
    gamma = SphereFromUniforms(u[0], u[1]);  // no field: Γ uniform
  } else {
    double one_plus_s, one_minus_s;
    if (h <= c) {
      // b = 0 (s_min = −h/c): K = a u^{2/3}.
      const double a = h + c;
      kinetic = a * std::cbrt(u[0] * u[0]);
      one_plus_s = (kinetic + (c - h)) / c;
      one_minus_s = (a - kinetic) / c;
    } else {
      // s_min = −1, b = h − c > 0: with r = (a − b)/b = 2c/b,
      // a^{3/2}/b^{3/2} − 1 = expm1(3/2 · log1p(r)) =: w and
      // K − b = b · expm1(2/3 · log1p(u w)).
      const double b = h - c;
      const double w = std::expm1(1.5 * std::log1p(2.0 * c / b));
      const double above = b * std::expm1(std::log1p(u[0] * w) / 1.5);  // K − b = c (1 + s)
      kinetic = b + above;
      one_plus_s = above / c;
      one_minus_s = 2.0 - one_plus_s;
    }
    const double s = 0.5 * (one_plus_s - one_minus_s);
    const double rho = std::sqrt(std::fmax(0.0, one_plus_s * one_minus_s));  // √(1 − s²)
    const double phi = 2.0 * std::numbers::pi * u[1];
    const Vec3 axis = body.mu / c;
    const std::array<Vec3, 2> frame = CompleteFrame(axis);
    gamma = s * axis + rho * (std::cos(phi) * frame[0] + std::sin(phi) * frame[1]);
  }
  // M = √(2K) I^{1/2} n, so Ω = I⁻¹M = √(2K) I^{−1/2} n and ½⟨IΩ,Ω⟩ = K.
  const Vec3 n = SphereFromUniforms(u[2], u[3]);
  const Vec3 omega = std::sqrt(2.0 * kinetic) * n.cwiseQuotient(body.inertia.cwiseSqrt());
  return MakeState(omega, gamma);
}

LegacyDirections DrawLegacyDirections(PhiloxWordStream& stream) {
  const Vec3 gamma = stream.NextOnSphere();
  return {gamma, stream.NextOnSphere()};
}

std::optional<State> LegacyStateAt(const Body& body, double energy, const Vec3& gamma,
                                   const Vec3& direction) {
  // ½⟨IΩ,Ω⟩ = h + ⟨μ,Γ⟩ on the energy surface H = h. The arithmetic is that
  // of the old DrawSample, operation for operation: old results reproduce
  // bit for bit.
  const double kinetic = energy + body.mu.dot(gamma);
  if (!(kinetic > 0)) return std::nullopt;
  const double inertia_along = direction.dot(body.inertia.cwiseProduct(direction));
  const double speed = std::sqrt(2.0 * kinetic / inertia_along);
  return MakeState(speed * direction, gamma);
}

std::optional<State> LeafStateAt(const Body& body, double energy, double area, const Vec3& gamma,
                                 double u_angle) {
  const Vec3& inertia = body.inertia;
  // About M* the plane's kinetic energy is ½⟨I⁻¹v,v⟩: ½|w|² = spare.
  const LeafPlane plane = LeafPlaneAt(body, energy + body.mu.dot(gamma), area, gamma);
  const Vec3& inertia_gamma = plane.inertia_gamma;
  const double g = plane.g, spare = plane.spare;
  if (!(spare >= 0)) return std::nullopt;
  // The plane's metric ⟨I⁻¹v,v⟩ in the frame (e_a, e_b) of Γ^⊥ is G = L Lᵀ
  // (Cholesky); v = c_a e_a + c_b e_b with Lᵀc = w makes ½⟨I⁻¹v,v⟩ = ½|w|².
  const std::array<Vec3, 2> e = CompleteFrame(gamma);
  const Vec3 inverse = inertia.cwiseInverse();
  const double g_aa = e[0].dot(inverse.cwiseProduct(e[0]));
  const double g_ab = e[0].dot(inverse.cwiseProduct(e[1]));
  const double g_bb = e[1].dot(inverse.cwiseProduct(e[1]));
  const double l_aa = std::sqrt(g_aa);
  const double l_ba = g_ab / l_aa;
  const double l_bb = std::sqrt(g_bb - l_ba * l_ba);
  const double radius = std::sqrt(2.0 * spare);
  const double psi = 2.0 * std::numbers::pi * u_angle;
  const double c_b = radius * std::sin(psi) / l_bb;
  const double c_a = (radius * std::cos(psi) - l_ba * c_b) / l_aa;
  const Vec3 m = (area / g) * inertia_gamma + c_a * e[0] + c_b * e[1];
  return MakeState(m.cwiseProduct(inverse), gamma);
}

std::optional<State> DrawLegacyOnLeaf(const Body& body, double energy, double area,
                                      std::uint64_t seed, int i, int j, int sample) {
  SampleStream stream(seed, static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j),
                      static_cast<std::uint32_t>(sample));
  return DrawLegacyPlaced(
      body, energy, stream,
      [&](const Vec3& gamma, const Vec3& direction, double kinetic) -> std::optional<State> {
        const LeafPlane plane = LeafPlaneAt(body, kinetic, area, gamma);
        if (!(plane.spare >= 0)) return std::nullopt;
        // w: d's part I-orthogonal to Γ, scaled to |w|²_I = 2·spare.
        const Vec3 w = direction - (direction.dot(plane.inertia_gamma) / plane.g) * gamma;
        const double w_norm2 = w.dot(body.inertia.cwiseProduct(w));  // |w|²_I before the scaling
        if (!(w_norm2 > 0)) return std::nullopt;
        return MakeState((area / plane.g) * gamma + std::sqrt(2.0 * plane.spare / w_norm2) * w,
                         gamma);
      });
}

std::optional<State> EnsembleSampler::Draw(const Body& body, std::uint64_t seed, int i, int j,
                                           int sample) const {
  SampleStream stream(seed, static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j),
                      static_cast<std::uint32_t>(sample));
  switch (measure) {
    case EnsembleMeasure::kLegacy:
      return DrawLegacy(body, energy, stream);
    case EnsembleMeasure::kLeaf:
      return DrawLeaf(body, energy, area, stream);
    case EnsembleMeasure::kMicrocanonical:
      break;
  }
  // The uniforms first, then anything that depends on the energy: the same
  // four at every h (common random numbers along an energy axis).
  std::array<double, 4> u;
  for (double& value : u) value = stream.NextUniform();
  if (!(energy > -body.mu.norm())) return std::nullopt;  // the surface is empty
  return MicrocanonicalState(body, energy, u);
}

}  // namespace atlas
