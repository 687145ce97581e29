// A counter-based random number generator: Philox4x32-10 (Salmon, Moraes,
// Dror and Shaw, "Parallel random numbers: as easy as 1, 2, 3", SC'11), the
// one generator of the atlas: the sweep's samples and bootstraps, the seeded
// starts of the balance and Staude searches and the pairs that RQA's sampled
// bracket looks at all draw from it, each from streams of their own
// (kBootstrapStreamBase has the layout).
//
// A counter-based generator is a pure function of (key, counter): the numbers
// of a sample depend only on (seed, i, j, sample), never on which thread,
// rank or shard drew them, nor on what was drawn before. That is what makes
// the sweep bitwise reproducible in any tile order and across resumes.
// The transforms to doubles, to the sphere and to indices are written here,
// once, so that no standard-library distribution (whose algorithms differ
// between library versions) touches the result.
//
//   atlas::SampleStream stream(/*seed=*/1, /*i=*/3, /*j=*/4, /*sample=*/0);
//   double u = stream.NextUniform();        // in [0, 1)
//   atlas::Vec3 n = stream.NextOnSphere();  // uniform on S²
//   atlas::BootstrapStream resamples(/*seed=*/1, /*panel=*/0, /*i=*/3, /*j=*/4);
//   std::uint32_t k = resamples.NextIndex(16);  // uniform on {0, …, 15}
//   atlas::SeededStream starts(/*seed=*/1, atlas::StreamPurpose::kSearchStarts, /*index=*/2);
//   atlas::Vec3 gamma = starts.NextOnSphere();  // start 2's Γ
#ifndef ATLAS_CORE_COUNTER_RNG_H_
#define ATLAS_CORE_COUNTER_RNG_H_

#include <array>
#include <cstdint>

#include "core/model.h"

namespace atlas {

using PhiloxKey = std::array<std::uint32_t, 2>;
using PhiloxCounter = std::array<std::uint32_t, 4>;

// Ten rounds of the Philox4x32 bijection of the counter under the key.
PhiloxCounter Philox4x32(PhiloxCounter counter, PhiloxKey key);

// The 53 high bits of a 64-bit word as a double in [0, 1): exact multiples
// of 2⁻⁵³, so every value is representable and the map is the same
// everywhere.
inline double UnitInterval(std::uint64_t bits) {
  return static_cast<double>(bits >> 11) * 0x1.0p-53;
}

// Γ uniform on S² by Archimedes' hat-box theorem: z uniform in [−1, 1] and an
// azimuth φ uniform in [0, 2π) give a uniform point
// (√(1−z²) cos φ, √(1−z²) sin φ, z). Two uniforms in, no rejection.
Vec3 SphereFromUniforms(double u_z, double u_phi);

// The 64-bit words of the Philox blocks at key = seed and counter = (c0, c1,
// c2, n), n counting the blocks drawn so far: each block gives two words,
// (c0, c1) of its output then (c2, c3), the first 32-bit word high. Every
// draw below takes whole words, so a stream's draws are the same bits
// whatever mix of them came before.
class PhiloxWordStream {
 public:
  PhiloxWordStream(std::uint64_t seed, std::uint32_t c0, std::uint32_t c1, std::uint32_t c2);

  std::uint64_t NextWord();
  double NextUniform() { return UnitInterval(NextWord()); }  // in [0, 1), one word
  // Uniform on S²: SphereFromUniforms of the next two uniforms, z's first.
  Vec3 NextOnSphere();
  // An index in {0, …, n − 1}: ⌊w·n / 2⁶⁴⌋ of the next 64-bit word w
  // (Lemire's multiply-shift), one word per index, no rejection. Each index
  // has ⌊2⁶⁴/n⌋ or ⌈2⁶⁴/n⌉ words, so its probability is within 2⁻⁶⁴ of 1/n.
  std::uint32_t NextIndex(std::uint32_t n);

 private:
  PhiloxKey key_;
  PhiloxCounter counter_;
  std::array<std::uint64_t, 2> buffer_{};
  int buffered_ = 0;
};

// The stream of one ensemble sample: key = seed, counter = (i, j, sample, n)
// with n counting the blocks drawn so far. Each block gives two doubles,
// UnitInterval of each word.
class SampleStream : public PhiloxWordStream {
 public:
  SampleStream(std::uint64_t seed, std::uint32_t i, std::uint32_t j, std::uint32_t sample);
};

// The counter layout. Every stream of the atlas is keyed by a seed and has
// the counter (c0, c1, c2, n), n its block; the third word c2 says whose the
// stream is, in ranges that do not overlap, so no two streams of one seed
// ever share a block:
//
//   c2                           c0, c1               the stream
//   [0, 2²⁰)                     i, j                 sample c2 of cell (i, j)   SampleStream
//   2³⁰ + purpose                index's low, high    a seeded stream            SeededStream
//   2³¹ + panel                  i, j                 a cell's bootstrap         BootstrapStream
//
// A sample's number is below 2²⁰, the bound of ensemble.samples; the
// purposes are the few of StreamPurpose, far below 2³⁰; the panels are below
// 2³¹ (an int). A cell's bootstrap is of one panel's values, so it has the
// panel; the samples' streams leave it out (every panel draws the same
// samples, common random numbers).
inline constexpr std::uint32_t kSeededStreamBase = 0x40000000u;
inline constexpr std::uint32_t kBootstrapStreamBase = 0x80000000u;

// What a seeded stream is for, its third counter word less kSeededStreamBase.
enum class StreamPurpose : std::uint32_t {
  kSearchStarts = 0,  // start `index` of a multi-start search (core/balance.h, core/staude.h)
  kRqaBracket = 1,    // the pairs RQA's sampled bracket looks at, `index` = n (core/rqa.h)
  kRqaStudy =
      2,  // the cells the RQA study picks and holds out, `index` = panel (bench/rqa_study.cc)
};

// A seeded stream: key = seed, counter = (index mod 2³², ⌊index / 2³²⌋,
// 2³⁰ + purpose, n) with n counting the blocks drawn so far. A pure function
// of (seed, purpose, index), for the searches that must find the same
// solutions in the same order on every run.
class SeededStream : public PhiloxWordStream {
 public:
  SeededStream(std::uint64_t seed, StreamPurpose purpose, std::uint64_t index);
};

// The stream of one cell's bootstrap resamples (sweep/evaluation/intervals.h): key =
// seed, counter = (i, j, 2³¹ + panel, n) with n counting the blocks drawn so
// far. Each block gives two 64-bit words, each word one index (NextIndex).
class BootstrapStream : public PhiloxWordStream {
 public:
  BootstrapStream(std::uint64_t seed, std::uint32_t panel, std::uint32_t i, std::uint32_t j);
};

}  // namespace atlas

#endif  // ATLAS_CORE_COUNTER_RNG_H_
