#include "core/counter_rng.h"

#include <cmath>
#include <numbers>

namespace atlas {
namespace {

// The constants of Philox4x32 (Salmon et al. 2011, §5): the two multipliers
// and the Weyl increments of the key schedule (golden ratio and √3 − 1).
constexpr std::uint32_t kMultiplier0 = 0xD2511F53u;
constexpr std::uint32_t kMultiplier1 = 0xCD9E8D57u;
constexpr std::uint32_t kWeyl0 = 0x9E3779B9u;
constexpr std::uint32_t kWeyl1 = 0xBB67AE85u;
constexpr int kRounds = 10;

inline void MultiplyHighLow(std::uint32_t a, std::uint32_t b, std::uint32_t* high,
                            std::uint32_t* low) {
  const std::uint64_t product = static_cast<std::uint64_t>(a) * b;
  *high = static_cast<std::uint32_t>(product >> 32);
  *low = static_cast<std::uint32_t>(product);
}

}  // namespace

PhiloxCounter Philox4x32(PhiloxCounter c, PhiloxKey k) {
  for (int round = 0; round < kRounds; ++round) {
    // One round: (c0, c1, c2, c3) → (hi1 ⊕ c1 ⊕ k0, lo1, hi0 ⊕ c3 ⊕ k1, lo0)
    // with (hi0, lo0) = M0·c0 and (hi1, lo1) = M1·c2.
    std::uint32_t hi0, lo0, hi1, lo1;
    MultiplyHighLow(kMultiplier0, c[0], &hi0, &lo0);
    MultiplyHighLow(kMultiplier1, c[2], &hi1, &lo1);
    c = {hi1 ^ c[1] ^ k[0], lo1, hi0 ^ c[3] ^ k[1], lo0};
    k = {k[0] + kWeyl0, k[1] + kWeyl1};
  }
  return c;
}

Vec3 SphereFromUniforms(double u_z, double u_phi) {
  const double z = 2.0 * u_z - 1.0;
  const double phi = 2.0 * std::numbers::pi * u_phi;
  const double rho = std::sqrt(std::fmax(0.0, 1.0 - z * z));
  return Vec3(rho * std::cos(phi), rho * std::sin(phi), z);
}

PhiloxWordStream::PhiloxWordStream(std::uint64_t seed, std::uint32_t c0, std::uint32_t c1,
                                   std::uint32_t c2)
    // The 64-bit seed as the two words of the key, the low word first.
    : key_{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)},
      counter_{c0, c1, c2, 0} {}

std::uint64_t PhiloxWordStream::NextWord() {
  if (buffered_ == 0) {
    const PhiloxCounter block = Philox4x32(counter_, key_);
    ++counter_[3];
    buffer_ = {(static_cast<std::uint64_t>(block[0]) << 32) | block[1],
               (static_cast<std::uint64_t>(block[2]) << 32) | block[3]};
    buffered_ = 2;
  }
  return buffer_[2 - buffered_--];
}

Vec3 PhiloxWordStream::NextOnSphere() {
  const double u_z = NextUniform();
  const double u_phi = NextUniform();
  return SphereFromUniforms(u_z, u_phi);
}

std::uint32_t PhiloxWordStream::NextIndex(std::uint32_t n) {
  return static_cast<std::uint32_t>((static_cast<unsigned __int128>(NextWord()) * n) >> 64);
}

SampleStream::SampleStream(std::uint64_t seed, std::uint32_t i, std::uint32_t j,
                           std::uint32_t sample)
    : PhiloxWordStream(seed, i, j, sample) {}

SeededStream::SeededStream(std::uint64_t seed, StreamPurpose purpose, std::uint64_t index)
    : PhiloxWordStream(seed, static_cast<std::uint32_t>(index),
                       static_cast<std::uint32_t>(index >> 32),
                       kSeededStreamBase + static_cast<std::uint32_t>(purpose)) {}

BootstrapStream::BootstrapStream(std::uint64_t seed, std::uint32_t panel, std::uint32_t i,
                                 std::uint32_t j)
    : PhiloxWordStream(seed, i, j, kBootstrapStreamBase + panel) {}

}  // namespace atlas
