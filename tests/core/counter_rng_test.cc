#include "core/counter_rng.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>

namespace atlas {
namespace {

// Known-answer vectors of Philox4x32-10 from the Random123 distribution
// (kat_vectors, Salmon et al. 2011): zero, all-ones and the digits of π.
TEST(Philox4x32, MatchesRandom123KnownAnswers) {
  EXPECT_EQ(Philox4x32({0, 0, 0, 0}, {0, 0}),
            (PhiloxCounter{0x6627e8d5u, 0xe169c58du, 0xbc57ac4cu, 0x9b00dbd8u}));
  EXPECT_EQ(
      Philox4x32({0xffffffffu, 0xffffffffu, 0xffffffffu, 0xffffffffu}, {0xffffffffu, 0xffffffffu}),
      (PhiloxCounter{0x408f276du, 0x41c83b0eu, 0xa20bc7c6u, 0x6d5451fdu}));
  EXPECT_EQ(
      Philox4x32({0x243f6a88u, 0x85a308d3u, 0x13198a2eu, 0x03707344u}, {0xa4093822u, 0x299f31d0u}),
      (PhiloxCounter{0xd16cfe09u, 0x94fdccebu, 0x5001e420u, 0x24126ea1u}));
}

TEST(SampleStream, IsAPureFunctionOfSeedCellAndSample) {
  SampleStream a(7, 3, 4, 5), b(7, 3, 4, 5);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(a.NextUniform(), b.NextUniform());
  // Changing any one coordinate of the key changes the stream.
  const double first = SampleStream(7, 3, 4, 5).NextUniform();
  EXPECT_NE(first, SampleStream(8, 3, 4, 5).NextUniform());
  EXPECT_NE(first, SampleStream(7, 4, 4, 5).NextUniform());
  EXPECT_NE(first, SampleStream(7, 3, 5, 5).NextUniform());
  EXPECT_NE(first, SampleStream(7, 3, 4, 6).NextUniform());
  // The high word of a 64-bit seed matters too.
  EXPECT_NE(first, SampleStream(7 + (1ull << 32), 3, 4, 5).NextUniform());
}

TEST(UnitInterval, CoversZeroToJustBelowOne) {
  EXPECT_EQ(UnitInterval(0), 0.0);
  // All 53 bits set: 1 − 2⁻⁵³, the largest double below 1.
  EXPECT_EQ(UnitInterval(~0ull), 1.0 - 0x1.0p-53);
}

// Moments of the uniform distribution on S²: E[n] = 0, E[n nᵀ] = 1/3·Id.
// With N samples the standard error of a component mean is √(1/(3N)); of a
// mean of z², √((E z⁴ − 1/9)/N) = √((1/5 − 1/9)/N) = √(4/(45N)); of a mean
// of xy, √(E x²y²/N) = √(1/(15N)). Five standard errors: a false alarm has
// probability below 10⁻⁵ per moment (and the stream is fixed anyway).
TEST(SampleStream, IsUniformOnTheSphereByItsMoments) {
  const int n = 200000;
  Vec3 mean = Vec3::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  double max_norm_error = 0;
  for (int k = 0; k < n; ++k) {
    const Vec3 v =
        SampleStream(1, static_cast<std::uint32_t>(k % 100), static_cast<std::uint32_t>(k / 100), 0)
            .NextOnSphere();
    max_norm_error = std::fmax(max_norm_error, std::fabs(v.norm() - 1.0));
    mean += v;
    second += v * v.transpose();
  }
  mean /= n;
  second /= n;
  EXPECT_LT(max_norm_error, 1e-15);  // a few ulps of 1
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(mean[a], 0.0, 5 * std::sqrt(1.0 / (3.0 * n))) << "component " << a;
    EXPECT_NEAR(second(a, a), 1.0 / 3.0, 5 * std::sqrt(4.0 / (45.0 * n))) << "component " << a;
    for (int b = a + 1; b < 3; ++b) {
      EXPECT_NEAR(second(a, b), 0.0, 5 * std::sqrt(1.0 / (15.0 * n))) << a << "," << b;
    }
  }
}

// Archimedes: the area of a zone of S² is proportional to its height, so
// the fraction of points with z in the top tenth [0.8, 1] is 1/10, with
// binomial standard error √(0.1·0.9/N).
TEST(SampleStream, PutsAreaProportionalShareInAPolarCap) {
  const int n = 100000;
  int in_cap = 0;
  for (int k = 0; k < n; ++k) {
    SampleStream stream(3, 0, 0, static_cast<std::uint32_t>(k));
    if (stream.NextOnSphere()[2] >= 0.8) ++in_cap;
  }
  EXPECT_NEAR(static_cast<double>(in_cap) / n, 0.1, 5 * std::sqrt(0.09 / n));
}

// --- The counter layout: the streams of one seed never share a block. -------

// The first block of a stream as its two 64-bit words, the first high.
std::array<std::uint64_t, 2> FirstWords(PhiloxWordStream stream) {
  const std::uint64_t a = stream.NextWord();
  return {a, stream.NextWord()};
}

// The documented counter of a seeded stream: key (seed low word, seed high
// word), counter (index low word, index high word, 2³⁰ + purpose, block).
TEST(SeededStream, IsThePhiloxBlockOfItsDocumentedCounter) {
  const std::uint64_t seed = 0x0000000500000007ull;   // both key words non-zero
  const std::uint64_t index = 0x0000000900000002ull;  // both index words non-zero
  SeededStream stream(seed, StreamPurpose::kRqaBracket, index);
  for (std::uint32_t block = 0; block < 3; ++block) {
    // kRqaBracket is purpose 1: the third word is 2³⁰ + 1.
    const PhiloxCounter words = Philox4x32({2, 9, 0x40000001u, block}, {7, 5});
    EXPECT_EQ(stream.NextWord(), (static_cast<std::uint64_t>(words[0]) << 32) | words[1]) << block;
    EXPECT_EQ(stream.NextWord(), (static_cast<std::uint64_t>(words[2]) << 32) | words[3]) << block;
  }
}

TEST(SeededStream, IsAPureFunctionOfSeedPurposeAndIndex) {
  auto first = [](std::uint64_t seed, StreamPurpose purpose, std::uint64_t index) {
    return FirstWords(SeededStream(seed, purpose, index));
  };
  const auto base = first(7, StreamPurpose::kSearchStarts, 3);
  EXPECT_EQ(base, first(7, StreamPurpose::kSearchStarts, 3));
  // Every part of the key and the counter matters, the high words too.
  EXPECT_NE(base, first(8, StreamPurpose::kSearchStarts, 3));
  EXPECT_NE(base, first(7 + (1ull << 32), StreamPurpose::kSearchStarts, 3));
  EXPECT_NE(base, first(7, StreamPurpose::kRqaBracket, 3));
  EXPECT_NE(base, first(7, StreamPurpose::kSearchStarts, 4));
  EXPECT_NE(base, first(7, StreamPurpose::kSearchStarts, 3 + (1ull << 32)));
}

// A start stream whose first two counter words are a cell's (i, j) = (3, 4)
// (index 4·2³² + 3) against that cell's samples and bootstraps of the same
// seed: only the third word tells them apart, and Philox is a bijection of
// the counter under one key, so distinct blocks mean distinct third words.
// The samples at the ends of their range, 0 and 2²⁰ − 1, and the first
// panels' bootstraps; every purpose.
TEST(SeededStream, SharesNoBlockWithTheSamplesAndBootstrapsOfACell) {
  const std::uint64_t seed = 1;
  const std::uint64_t index = (std::uint64_t{4} << 32) | 3;
  for (StreamPurpose purpose : {StreamPurpose::kSearchStarts, StreamPurpose::kRqaBracket}) {
    const auto start = FirstWords(SeededStream(seed, purpose, index));
    for (std::uint32_t sample : {0u, 1u, (1u << 20) - 1}) {
      EXPECT_NE(start, FirstWords(SampleStream(seed, 3, 4, sample))) << sample;
    }
    for (std::uint32_t panel : {0u, 1u, 2u}) {
      EXPECT_NE(start, FirstWords(BootstrapStream(seed, panel, 3, 4))) << panel;
    }
  }
  // The ranges of the third word: samples [0, 2²⁰), seeded streams from
  // 2³⁰ (a purpose each), bootstraps from 2³¹.
  EXPECT_GT(kSeededStreamBase, (1u << 20) - 1);
  EXPECT_LT(kSeededStreamBase + static_cast<std::uint32_t>(StreamPurpose::kRqaBracket),
            kBootstrapStreamBase);
}

// The draws are made of whole words: a uniform is UnitInterval of a word, a
// point of S² is SphereFromUniforms of two, z's first, whatever the stream.
TEST(SeededStream, DrawsAreThoseOfItsWords) {
  SeededStream draws(5, StreamPurpose::kSearchStarts, 0);
  SeededStream words(5, StreamPurpose::kSearchStarts, 0);
  EXPECT_EQ(draws.NextUniform(), UnitInterval(words.NextWord()));
  const double u_z = UnitInterval(words.NextWord());
  const double u_phi = UnitInterval(words.NextWord());
  EXPECT_EQ(draws.NextOnSphere(), SphereFromUniforms(u_z, u_phi));
  // ⌊w·2³¹/2⁶⁴⌋: the next word's top 31 bits.
  EXPECT_EQ(draws.NextIndex(0x80000000u), static_cast<std::uint32_t>(words.NextWord() >> 33));
}

}  // namespace
}  // namespace atlas
