#include "core/rqa.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#if defined(__x86_64__) || defined(__SSE2__)
#include <immintrin.h>
#endif

namespace atlas {
namespace {

constexpr int kWordBits = 64;
// Radix selection: 16 bits of the distance's bit pattern per pass, and the
// candidates are collected for std::nth_element once at most this many remain.
constexpr int kRadixBits = 16;
constexpr std::size_t kMaxCandidates = std::size_t{1} << 16;

// From this many pairs on, the threshold search first brackets the quantile
// from a sample of M/32 pairs (within [2¹², 2¹⁶]): one pass instead of two
// or three, and none at all when the matrix is built in the same pass.
constexpr std::int64_t kBracketMinPairs = std::int64_t{1} << 14;
constexpr std::int64_t kMinSampledPairs = std::int64_t{1} << 12;
constexpr std::int64_t kMaxSampledPairs = std::int64_t{1} << 16;
// The pairs inside the bracket are split into this many buckets by value
// before the selection (SelectFromBracket).
constexpr int kBuckets = 1 << 12;

// Steele, Lea & Flood's SplitMix64 (OOPSLA 2014): a fixed sequence of pairs to sample.
struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t Next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
};

int WordsFor(int bits) { return (bits + kWordBits - 1) / kWordBits; }

// Non-negative doubles order like their bit patterns read as unsigned integers.
std::uint64_t Bits(double value) { return std::bit_cast<std::uint64_t>(value); }

// In-place transpose of a 64×64 bit block, bit c of a[r] being entry (r, c):
// swap the off-diagonal j×j sub-blocks of every 2j×2j block, j = 32, 16, …, 1
// (the recursive block swap of Warren, Hacker's Delight §7-3, written for
// least-significant-bit-first columns).
void TransposeBitBlock(std::uint64_t a[kWordBits]) {
  std::uint64_t mask = 0x00000000FFFFFFFFull;
  for (int j = 32; j != 0; j >>= 1, mask ^= mask << j) {
    for (int k = 0; k < kWordBits; k = ((k | j) + 1) & ~j) {
      // Row k's high half (columns c + j) trades places with row k + j's low half.
      const std::uint64_t t = ((a[k] >> j) ^ a[k | j]) & mask;
      a[k | j] ^= t;
      a[k] ^= t << j;
    }
  }
}

// Clears the bits [begin, end) of a word array.
void ClearBits(std::uint64_t* words, int begin, int end) {
  for (int c = begin; c < end;) {
    const int word = c / kWordBits;
    const int first = c % kWordBits;
    const int last = std::min(end - word * kWordBits, kWordBits);  // exclusive
    const std::uint64_t high = last == kWordBits ? ~0ull : (1ull << last) - 1;
    words[word] &= ~(high & (~0ull << first));
    c = word * kWordBits + last;
  }
}

// Adds the runs of consecutive ones of a row to `black` and the runs of
// zeros between two of them to `white` — except the gap that holds column
// `band`: the Theiler band around the line of identity is cleared and cut out
// of the column, so a gap across it is not a white line. Runs may cross word
// boundaries; the padding after the last column is zero. Starts and ends of
// runs are word operations (a start is a one after a zero, an end a one
// before a zero); only they are visited.
void CountRuns(const std::uint64_t* row, int words, int band, std::int64_t* black,
               std::int64_t* white) {
  int start = 0;      // first column of the run of ones in progress
  int last_end = -1;  // one past the last finished run of ones; −1: none yet
  for (int w = 0; w < words; ++w) {
    const std::uint64_t word = row[w];
    if (word == 0) continue;
    const std::uint64_t carry_in = w > 0 ? row[w - 1] >> 63 : 0;
    const std::uint64_t carry_out = w + 1 < words ? row[w + 1] << 63 : 0;
    std::uint64_t starts = word & ~((word << 1) | carry_in);
    std::uint64_t ends = word & ~((word >> 1) | carry_out);
    const int base = w * kWordBits;
    while ((starts | ends) != 0) {
      const int s = starts != 0 ? std::countr_zero(starts) : kWordBits;
      const int e = ends != 0 ? std::countr_zero(ends) : kWordBits;
      if (s <= e) {  // a run of one bit starts and ends at the same column: start first
        start = base + s;
        if (last_end >= 0 && !(last_end <= band && band < start)) ++white[start - last_end];
        starts &= starts - 1;
      } else {
        last_end = base + e + 1;
        ++black[last_end - start];
        ends &= ends - 1;
      }
    }
  }
}

// The squared distances from point i to the 64 points of word `word`
// (columns 64·word … 64·word + 63), each the sum over the coordinates in
// order of (x_j − x_i)²: the same operations in the same order in every pass,
// every instruction set and the scalar RecomputeSquaredDistance, so the
// selected ε² is bitwise the value every pair is compared against. No fused
// multiply-add (the build compiles with -ffp-contract=off). The padding
// columns after n hold NaN, so their distances compare false.
inline void WordSquaredDistances(const double* coordinates, std::size_t stride, int dim, int i,
                                 int word, double* out) {
  const std::size_t first = static_cast<std::size_t>(word) * kWordBits;
  const double* x = coordinates + first;
  const double xi = coordinates[i];
  for (int k = 0; k < kWordBits; ++k) {
    const double t = x[k] - xi;
    out[k] = t * t;
  }
  for (int c = 1; c < dim; ++c) {
    const double* xc = coordinates + c * stride + first;
    const double xci = coordinates[c * stride + i];
    for (int k = 0; k < kWordBits; ++k) {
      const double t = xc[k] - xci;
      out[k] += t * t;
    }
  }
}

double RecomputeSquaredDistance(const double* coordinates, std::size_t stride, int dim, int i,
                                int j) {
  double t = coordinates[j] - coordinates[i];
  double d = t * t;
  for (int c = 1; c < dim; ++c) {
    t = coordinates[c * stride + j] - coordinates[c * stride + i];
    d += t * t;
  }
  return d;
}

// Rows classified together by one call of ClassifyRows.
constexpr int kRowBlock = 8;

// One instance of core/rqa_row_kernel.inc per instruction set, each in its
// own namespace (internal linkage: nothing compiled for a wider set can be
// linked in place of the baseline).
namespace baseline {
#if defined(__SSE2__)
using Vector = __m128d;
constexpr int kLanes = 2;
inline Vector Load(const double* p) { return _mm_loadu_pd(p); }
inline Vector Broadcast(double x) { return _mm_set1_pd(x); }
inline Vector Sub(Vector a, Vector b) { return _mm_sub_pd(a, b); }
inline Vector Mul(Vector a, Vector b) { return _mm_mul_pd(a, b); }
inline Vector Add(Vector a, Vector b) { return _mm_add_pd(a, b); }
inline unsigned LessMask(Vector a, Vector b) { return _mm_movemask_pd(_mm_cmplt_pd(a, b)); }
inline unsigned LessEqualMask(Vector a, Vector b) { return _mm_movemask_pd(_mm_cmple_pd(a, b)); }
#else
using Vector = double;
constexpr int kLanes = 1;
inline Vector Load(const double* p) { return *p; }
inline Vector Broadcast(double x) { return x; }
inline Vector Sub(Vector a, Vector b) { return a - b; }
inline Vector Mul(Vector a, Vector b) { return a * b; }
inline Vector Add(Vector a, Vector b) { return a + b; }
inline unsigned LessMask(Vector a, Vector b) { return a < b; }
inline unsigned LessEqualMask(Vector a, Vector b) { return a <= b; }
#endif
#include "core/rqa_row_kernel.inc"
}  // namespace baseline

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define ATLAS_RQA_X86_LEVELS 1
#pragma GCC push_options
#pragma GCC target("avx2,popcnt")
namespace avx2 {
using Vector = __m256d;
constexpr int kLanes = 4;
inline Vector Load(const double* p) { return _mm256_loadu_pd(p); }
inline Vector Broadcast(double x) { return _mm256_set1_pd(x); }
inline Vector Sub(Vector a, Vector b) { return _mm256_sub_pd(a, b); }
inline Vector Mul(Vector a, Vector b) { return _mm256_mul_pd(a, b); }
inline Vector Add(Vector a, Vector b) { return _mm256_add_pd(a, b); }
inline unsigned LessMask(Vector a, Vector b) {
  return _mm256_movemask_pd(_mm256_cmp_pd(a, b, _CMP_LT_OQ));
}
inline unsigned LessEqualMask(Vector a, Vector b) {
  return _mm256_movemask_pd(_mm256_cmp_pd(a, b, _CMP_LE_OQ));
}
#include "core/rqa_row_kernel.inc"
}  // namespace avx2
#pragma GCC pop_options

#pragma GCC push_options
#pragma GCC target("avx512f,popcnt")
namespace avx512 {
using Vector = __m512d;
constexpr int kLanes = 8;
inline Vector Load(const double* p) { return _mm512_loadu_pd(p); }
inline Vector Broadcast(double x) { return _mm512_set1_pd(x); }
inline Vector Sub(Vector a, Vector b) { return _mm512_sub_pd(a, b); }
inline Vector Mul(Vector a, Vector b) { return _mm512_mul_pd(a, b); }
inline Vector Add(Vector a, Vector b) { return _mm512_add_pd(a, b); }
inline unsigned LessMask(Vector a, Vector b) { return _mm512_cmp_pd_mask(a, b, _CMP_LT_OQ); }
inline unsigned LessEqualMask(Vector a, Vector b) { return _mm512_cmp_pd_mask(a, b, _CMP_LE_OQ); }
#include "core/rqa_row_kernel.inc"
}  // namespace avx512
#pragma GCC pop_options
#endif

using ClassifyRowsFunction = void (*)(const double*, std::size_t, int, int, int, int, int,
                                      double, double, std::uint64_t* const*,
                                      std::uint64_t* const*, std::int64_t*);

// The row classifier of a level, or null where this CPU or build lacks it.
ClassifyRowsFunction ClassifierOf(IsaLevel level) {
  switch (level) {
    case IsaLevel::kBaseline:
      return baseline::ClassifyRows;
#ifdef ATLAS_RQA_X86_LEVELS
    case IsaLevel::kAvx2:
      return CpuRunsIsaLevel(level) ? avx2::ClassifyRows : nullptr;
    case IsaLevel::kAvx512:
      return CpuRunsIsaLevel(level) ? avx512::ClassifyRows : nullptr;
#endif
    default:
      return nullptr;
  }
}

}  // namespace

bool RqaLevelAvailable(IsaLevel level) { return ClassifierOf(level) != nullptr; }

IsaLevel BestRqaLevel() {
  for (IsaLevel level : {IsaLevel::kAvx512, IsaLevel::kAvx2}) {
    if (RqaLevelAvailable(level)) return level;
  }
  return IsaLevel::kBaseline;
}

RqaAnalyzer::RqaAnalyzer() : RqaAnalyzer(BestRqaLevel()) {}

RqaAnalyzer::RqaAnalyzer(IsaLevel level) : level_(level), classify_(ClassifierOf(level)) {
  if (classify_ == nullptr) {
    throw std::invalid_argument("rqa: this CPU cannot run the requested kernel level");
  }
}

bool RqaOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = "rqa: " + message;
    return false;
  };
  if (threshold == Threshold::kFixed && !(std::isfinite(epsilon) && epsilon >= 0)) {
    return fail("epsilon must be finite and ≥ 0");
  }
  if (threshold == Threshold::kRecurrenceRate && !(recurrence_rate > 0 && recurrence_rate <= 1)) {
    return fail("recurrence_rate must lie in (0, 1]");
  }
  if (theiler_window < 1) return fail("theiler_window must be ≥ 1 (1 excludes the diagonal)");
  if (min_diagonal < 1) return fail("min_diagonal (l_min) must be ≥ 1");
  if (min_vertical < 1) return fail("min_vertical (v_min) must be ≥ 1");
  if (min_white < 1) return fail("min_white (the shortest recurrence time of rte) must be ≥ 1");
  if (!(std::isfinite(sample_interval) && sample_interval > 0)) {
    return fail("sample_interval must be finite and > 0");
  }
  if (max_samples < 2 || max_samples > 100000) {
    return fail(
        "max_samples must lie in [2, 100000] (the matrix takes n²/8 bytes: 1.25 GB at the cap)");
  }
  return true;
}

void RecurrenceMatrix::Resize(int n) {
  n_ = n;
  words_per_row_ = WordsFor(n);
  // Rows padded to a multiple of 64 so that SymmetrizeFromUpper works on whole blocks.
  bits_.assign(static_cast<std::size_t>(words_per_row_) * kWordBits * words_per_row_, 0);
}

void RecurrenceMatrix::SymmetrizeFromUpper() {
  std::uint64_t block[kWordBits];
  for (int bi = 0; bi < words_per_row_; ++bi) {
    for (int bj = bi; bj < words_per_row_; ++bj) {
      for (int r = 0; r < kWordBits; ++r) block[r] = Row(bi * kWordBits + r)[bj];
      TransposeBitBlock(block);
      // Entry (64bi + c, 64bj + r) of the upper block is (64bj + r, 64bi + c) below.
      for (int r = 0; r < kWordBits; ++r) {
        std::uint64_t& target = Row(bj * kWordBits + r)[bi];
        target = bi == bj ? (target | block[r]) : block[r];
      }
    }
  }
}

void CountRecurrenceLines(const RecurrenceMatrix& matrix, int theiler_window,
                          RecurrenceLines* lines) {
  const int n = matrix.size();
  const int words = matrix.words_per_row();
  const int w = std::max(theiler_window, 1);
  lines->diagonal.assign(n + 1, 0);
  lines->vertical.assign(n + 1, 0);
  lines->white.assign(n + 1, 0);
  lines->recurrences = 0;
  const std::int64_t off_window = std::max(n - w, 0);
  lines->admissible_pairs = off_window * (off_window + 1) / 2;  // Σ_{k=w}^{n−1} (n − k)
  if (n == 0) return;

  // Masked copies of rows i−1, i, i+1: the Theiler band |c − i| < w cleared.
  std::vector<std::uint64_t> buffer(3 * static_cast<std::size_t>(words), 0);
  std::uint64_t* previous = buffer.data();
  std::uint64_t* current = previous + words;
  std::uint64_t* next = current + words;
  auto load = [&](int i, std::uint64_t* out) {
    std::memcpy(out, matrix.Row(i), sizeof(std::uint64_t) * words);
    ClearBits(out, std::max(i - w + 1, 0), std::min(i + w, n));
  };
  load(0, next);
  // start_row[k]: the row where the line now running on diagonal j − i = k began.
  std::vector<int> start_row(n, 0);
  std::int64_t* diagonal = lines->diagonal.data();

  for (int i = 0; i < n; ++i) {
    std::swap(previous, current);  // previous ← row i−1 (still zero for i = 0)
    std::swap(current, next);      // current ← row i
    if (i + 1 < n) {
      load(i + 1, next);
    } else {
      std::fill(next, next + words, 0);
    }

    CountRuns(current, words, i, lines->vertical.data(), lines->white.data());

    // Upper triangle: columns j > i (the band has removed j < i + w).
    const int first = i + 1;
    if (first >= n) continue;
    for (int wd = first / kWordBits; wd < words; ++wd) {
      const std::uint64_t upper = wd == first / kWordBits ? ~0ull << (first % kWordBits) : ~0ull;
      const std::uint64_t here = current[wd] & upper;
      if (here == 0) continue;
      // Bit j of `before` is R_{i−1, j−1}, of `after` R_{i+1, j+1}.
      const std::uint64_t before = (previous[wd] << 1) | (wd > 0 ? previous[wd - 1] >> 63 : 0);
      const std::uint64_t after = (next[wd] >> 1) | (wd + 1 < words ? next[wd + 1] << 63 : 0);
      const std::uint64_t starts = here & ~before;
      const std::uint64_t ends = here & ~after;
      lines->recurrences += std::popcount(here);
      diagonal[1] += std::popcount(starts & ends);  // isolated points
      for (std::uint64_t s = starts & ~ends; s != 0; s &= s - 1) {
        const int j = wd * kWordBits + std::countr_zero(s);
        start_row[j - i] = i;
      }
      for (std::uint64_t e = ends & ~starts; e != 0; e &= e - 1) {
        const int j = wd * kWordBits + std::countr_zero(e);
        ++diagonal[i - start_row[j - i] + 1];
      }
    }
  }
}

RqaResult RqaMeasures(const RecurrenceLines& lines, int min_diagonal, int min_vertical,
                      int min_white) {
  RqaResult result;
  result.samples = static_cast<int>(lines.diagonal.empty() ? 0 : lines.diagonal.size() - 1);
  if (lines.admissible_pairs > 0) {
    result.rr =
        static_cast<double>(lines.recurrences) / static_cast<double>(lines.admissible_pairs);
  }
  std::int64_t points = 0, long_points = 0, long_lines = 0;
  for (std::size_t l = 1; l < lines.diagonal.size(); ++l) {
    const std::int64_t count = lines.diagonal[l];
    if (count == 0) continue;
    points += static_cast<std::int64_t>(l) * count;
    result.l_max = static_cast<int>(l);
    if (static_cast<int>(l) >= min_diagonal) {
      long_points += static_cast<std::int64_t>(l) * count;
      long_lines += count;
    }
  }
  if (points > 0) result.det = static_cast<double>(long_points) / static_cast<double>(points);
  if (long_lines > 0) {
    result.l_mean = static_cast<double>(long_points) / static_cast<double>(long_lines);
    for (std::size_t l = std::max(min_diagonal, 1); l < lines.diagonal.size(); ++l) {
      if (lines.diagonal[l] == 0) continue;
      const double p = static_cast<double>(lines.diagonal[l]) / static_cast<double>(long_lines);
      result.entr -= p * std::log(p);
    }
  }
  std::int64_t vertical_points = 0, long_vertical_points = 0, long_vertical_lines = 0;
  for (std::size_t v = 1; v < lines.vertical.size(); ++v) {
    const std::int64_t count = lines.vertical[v];
    vertical_points += static_cast<std::int64_t>(v) * count;
    if (static_cast<int>(v) >= min_vertical) {
      long_vertical_points += static_cast<std::int64_t>(v) * count;
      long_vertical_lines += count;
    }
  }
  if (vertical_points > 0) {
    result.lam = static_cast<double>(long_vertical_points) / static_cast<double>(vertical_points);
  }
  if (long_vertical_lines > 0) {
    result.tt =
        static_cast<double>(long_vertical_points) / static_cast<double>(long_vertical_lines);
  }
  std::int64_t white_lines = 0;
  for (std::size_t t = std::max(min_white, 1); t < lines.white.size(); ++t) {
    white_lines += lines.white[t];
  }
  for (std::size_t t = std::max(min_white, 1); t < lines.white.size() && white_lines > 0; ++t) {
    if (lines.white[t] == 0) continue;
    const double p = static_cast<double>(lines.white[t]) / static_cast<double>(white_lines);
    result.rte -= p * std::log(p);
  }
  return result;
}

void RqaAnalyzer::LoadPoints(const Eigen::Ref<const Eigen::MatrixXd>& points) {
  dim_ = static_cast<int>(points.rows());
  n_ = static_cast<int>(points.cols());
  if (dim_ < 1 || n_ < 2)
    throw std::invalid_argument("rqa: need at least 2 points of dimension ≥ 1");
  if (!points.allFinite()) throw std::invalid_argument("rqa: the points must be finite");
  // Each coordinate padded to whole words with NaN: a padding column's
  // distance is NaN and compares false with every bound.
  stride_ = static_cast<std::size_t>(WordsFor(n_)) * kWordBits;
  coordinates_.assign(static_cast<std::size_t>(dim_) * stride_,
                      std::numeric_limits<double>::quiet_NaN());
  for (int c = 0; c < dim_; ++c) {
    for (int j = 0; j < n_; ++j) coordinates_[c * stride_ + j] = points(c, j);
  }
  below_.resize(static_cast<std::size_t>(kRowBlock) * WordsFor(n_));
  not_above_.resize(static_cast<std::size_t>(kRowBlock) * WordsFor(n_));
}

int RqaAnalyzer::ClassifyBlock(int i0, int rows, int w, double low, double high,
                               std::uint64_t* const* below, std::uint64_t* const* not_above,
                               std::int64_t* below_counts) {
  const int first_word = (i0 + w) / kWordBits;
  classify_(coordinates_.data(), stride_, dim_, i0, rows, first_word, WordsFor(n_), low, high,
            below, not_above, below_counts);
  // Each row's columns before its i + w are not admissible: cleared.
  for (int r = 0; r < rows; ++r) {
    const int begin = i0 + r + w;
    for (int word = first_word; word <= begin / kWordBits; ++word) {
      const int columns = std::min(begin - word * kWordBits, kWordBits);  // cleared in this word
      const std::uint64_t cleared = columns == kWordBits ? ~0ull : (1ull << columns) - 1;
      below_counts[r] -= std::popcount(below[r][word] & cleared);
      below[r][word] &= ~cleared;
      not_above[r][word] &= ~cleared;
    }
  }
  return first_word;
}

double RqaAnalyzer::SquaredDistance(int i, int j) const {
  return RecomputeSquaredDistance(coordinates_.data(), stride_, dim_, i, j);
}

template <typename Visit>
void RqaAnalyzer::ForEachInside(int i, int first_word, const std::uint64_t* below,
                                const std::uint64_t* not_above, Visit&& visit) const {
  for (int w = first_word; w < WordsFor(n_); ++w) {
    for (std::uint64_t in = not_above[w] & ~below[w]; in != 0; in &= in - 1) {
      const int j = w * kWordBits + std::countr_zero(in);
      visit(j, SquaredDistance(i, j));
    }
  }
}

double RqaAnalyzer::RecurrenceRateThreshold(const Eigen::Ref<const Eigen::MatrixXd>& points,
                                            double rate, int theiler_window) {
  LoadPoints(points);
  return std::sqrt(SquaredThresholdForRate(rate, theiler_window, true));
}

std::int64_t RqaAnalyzer::TargetRank(double rate, int w, std::int64_t* m) const {
  if (n_ <= w) throw std::invalid_argument("rqa: no pairs outside the Theiler window");
  *m = static_cast<std::int64_t>(n_ - w) * (n_ - w + 1) / 2;
  const auto k = static_cast<std::int64_t>(std::ceil(rate * static_cast<double>(*m)));
  return std::clamp<std::int64_t>(k, 1, *m) - 1;
}

bool RqaAnalyzer::SampledBracket(int w, std::int64_t m, std::int64_t rank, double* low,
                                 double* high) {
  if (m < kBracketMinPairs) return false;  // a direct selection is as cheap
  // S pairs drawn uniformly from the admissible ones by a fixed sequence.
  const std::int64_t samples = std::clamp<std::int64_t>(m / 32, kMinSampledPairs, kMaxSampledPairs);
  SplitMix64 random{0x5EEDull ^ static_cast<std::uint64_t>(n_)};
  auto index = [&] {  // uniform in [0, n) by Lemire's multiply-shift
    return static_cast<int>(((random.Next() >> 32) * static_cast<std::uint64_t>(n_)) >> 32);
  };
  candidates_.resize(samples);
  for (double& d : candidates_) {
    int i = 0, j = 0;
    do {
      i = index();
      j = index();
    } while (std::abs(i - j) < w);
    d = SquaredDistance(std::min(i, j), std::max(i, j));
  }
  // The sample's count below the true quantile is binomial(S, q): ±6σ (plus
  // one for rounding) misses with probability ~1e-9, and a miss only costs
  // the fallback.
  const double s = static_cast<double>(samples);
  const double q = static_cast<double>(rank) / static_cast<double>(m);
  const double spread = 6 * std::sqrt(s * q * (1 - q)) + 1;
  const auto low_rank = static_cast<std::int64_t>(std::floor(s * q - spread));
  const auto high_rank = static_cast<std::int64_t>(std::ceil(s * q + spread));
  *low = -1.0;  // below every distance
  *high = std::numeric_limits<double>::infinity();
  if (low_rank >= 0) {
    std::nth_element(candidates_.begin(), candidates_.begin() + low_rank, candidates_.end());
    *low = candidates_[low_rank];
  }
  if (high_rank < samples) {
    std::nth_element(candidates_.begin() + std::max<std::int64_t>(low_rank, 0),
                     candidates_.begin() + high_rank, candidates_.end());
    *high = candidates_[high_rank];
  }
  return true;
}

std::size_t RqaAnalyzer::BracketCap(std::int64_t m) {
  return std::max<std::size_t>(kMaxCandidates, static_cast<std::size_t>(m / 64));
}

double RqaAnalyzer::SquaredThresholdForRate(double rate, int theiler_window, bool try_bracket) {
  const int w = std::max(theiler_window, 1);
  std::int64_t m = 0;
  std::int64_t rank = TargetRank(rate, w, &m);

  double low = 0, high = 0;
  if (try_bracket && SampledBracket(w, m, rank, &low, &high)) {
    // One pass: count the distances below the bracket, keep those inside.
    const std::size_t cap = BracketCap(m);
    candidates_.clear();
    std::int64_t below = 0;
    for (int i0 = 0; i0 + w < n_ && candidates_.size() <= cap; i0 += kRowBlock) {
      const int rows = std::min(kRowBlock, n_ - w - i0);
      std::uint64_t* below_rows[kRowBlock];
      std::uint64_t* not_above_rows[kRowBlock];
      for (int r = 0; r < rows; ++r) {
        below_rows[r] = below_.data() + static_cast<std::size_t>(r) * WordsFor(n_);
        not_above_rows[r] = not_above_.data() + static_cast<std::size_t>(r) * WordsFor(n_);
      }
      std::int64_t counts[kRowBlock];
      const int first_word = ClassifyBlock(i0, rows, w, low, high, below_rows, not_above_rows, counts);
      for (int r = 0; r < rows; ++r) {
        below += counts[r];
        ForEachInside(i0 + r, first_word, below_rows[r], not_above_rows[r],
                      [&](int, double d) { candidates_.push_back(d); });
      }
    }
    // Ties crowd the bracket (more than `cap` inside): the radix route.
    const bool crowded = candidates_.size() > cap;
    const auto inside = static_cast<std::int64_t>(candidates_.size());
    if (!crowded && rank >= below && rank < below + inside) {
      std::nth_element(candidates_.begin(), candidates_.begin() + (rank - below),
                       candidates_.end());
      return candidates_[rank - below];
    }
  }

  // Radix selection on the 64-bit patterns, most significant 16 bits first:
  // `prefix` holds the `known` leading bits of the answer, `rank` its 0-based
  // rank among the `count` admissible distances that share them.
  std::uint64_t prefix = 0;
  int known = 0;
  std::int64_t count = m;
  auto matches = [&](std::uint64_t bits) { return known == 0 || (bits >> (64 - known)) == prefix; };
  alignas(64) double row[kWordBits];
  auto for_each_distance = [&](auto&& visit) {
    for (int i = 0; i + w < n_; ++i) {
      for (int j = i + w; j < n_;) {
        const int word = j / kWordBits;
        WordSquaredDistances(coordinates_.data(), stride_, dim_, i, word, row);
        for (const int end = std::min(n_, (word + 1) * kWordBits); j < end; ++j) {
          visit(row[j % kWordBits]);
        }
      }
    }
  };
  histogram_.resize(std::size_t{1} << kRadixBits);
  while (known < 64) {
    if (static_cast<std::size_t>(count) <= kMaxCandidates) {
      candidates_.clear();
      for_each_distance([&](double d) {
        if (matches(Bits(d))) candidates_.push_back(d);
      });
      std::nth_element(candidates_.begin(), candidates_.begin() + rank, candidates_.end());
      return candidates_[rank];
    }
    std::fill(histogram_.begin(), histogram_.end(), 0);
    const int shift = 64 - known - kRadixBits;
    for_each_distance([&](double d) {
      const std::uint64_t bits = Bits(d);
      if (matches(bits)) ++histogram_[(bits >> shift) & ((1u << kRadixBits) - 1)];
    });
    std::uint64_t bin = 0;
    while (rank >= static_cast<std::int64_t>(histogram_[bin])) {
      rank -= static_cast<std::int64_t>(histogram_[bin++]);
    }
    prefix = (prefix << kRadixBits) | bin;
    known += kRadixBits;
    count = static_cast<std::int64_t>(histogram_[bin]);
  }
  // All 64 bits fixed: `count` equal distances, and the answer is that value.
  return std::bit_cast<double>(prefix);
}

double RqaAnalyzer::SelectFromBracket(double low, double high, std::int64_t rank) {
  // The candidates into kBuckets equal parts of [low, high] by a map that
  // never decreases with d (each step rounds monotonically), so the bucket
  // where the counts pass `rank` holds the answer, and only it is selected.
  const double scale = kBuckets / (high - low);
  if (!(std::isfinite(scale) && scale > 0)) {  // an open or empty bracket: select directly
    selection_ = candidates_;
    std::nth_element(selection_.begin(), selection_.begin() + rank, selection_.end());
    return selection_[rank];
  }
  auto bucket = [&](double d) {
    return std::min(static_cast<int>((d - low) * scale), kBuckets - 1);  // d ≥ low: ≥ 0
  };
  histogram_.assign(kBuckets, 0);
  for (double d : candidates_) ++histogram_[bucket(d)];
  int target = 0;
  while (rank >= static_cast<std::int64_t>(histogram_[target])) {
    rank -= static_cast<std::int64_t>(histogram_[target++]);
  }
  selection_.clear();
  for (double d : candidates_) {
    if (bucket(d) == target) selection_.push_back(d);
  }
  std::nth_element(selection_.begin(), selection_.begin() + rank, selection_.end());
  return selection_[rank];
}

bool RqaAnalyzer::BuildMatrixAtRate(double rate, int theiler_window, RecurrenceMatrix* matrix,
                                    double* epsilon2) {
  const int w = std::max(theiler_window, 1);
  std::int64_t m = 0;
  const std::int64_t rank = TargetRank(rate, w, &m);
  double low = 0, high = 0;
  if (!SampledBracket(w, m, rank, &low, &high)) return false;
  // One pass: below the bracket a pair is a recurrence whatever ε is; inside
  // it, the pair and its distance wait for the exact ε; above, it is not.
  const std::size_t cap = BracketCap(m);
  candidates_.clear();
  bracket_pairs_.clear();
  matrix->Resize(n_);
  std::int64_t below = 0;
  for (int i0 = 0; i0 + w < n_; i0 += kRowBlock) {
    const int rows = std::min(kRowBlock, n_ - w - i0);
    // The pairs below the bracket go straight into the rows.
    std::uint64_t* below_rows[kRowBlock];
    std::uint64_t* not_above_rows[kRowBlock];
    for (int r = 0; r < rows; ++r) {
      below_rows[r] = matrix->Row(i0 + r);
      not_above_rows[r] = not_above_.data() + static_cast<std::size_t>(r) * WordsFor(n_);
    }
    std::int64_t counts[kRowBlock];
    const int first_word = ClassifyBlock(i0, rows, w, low, high, below_rows, not_above_rows, counts);
    for (int r = 0; r < rows; ++r) {
      const int i = i0 + r;
      below += counts[r];
      ForEachInside(i, first_word, below_rows[r], not_above_rows[r], [&](int j, double d) {
        candidates_.push_back(d);
        bracket_pairs_.push_back((static_cast<std::uint64_t>(i) << 32) |
                                 static_cast<std::uint32_t>(j));
      });
    }
    if (candidates_.size() > cap) return false;
  }
  const auto inside = static_cast<std::int64_t>(candidates_.size());
  if (rank < below || rank >= below + inside) return false;
  *epsilon2 = SelectFromBracket(low, high, rank - below);
  for (std::size_t p = 0; p < bracket_pairs_.size(); ++p) {
    if (candidates_[p] <= *epsilon2) {
      const int i = static_cast<int>(bracket_pairs_[p] >> 32);
      const int j = static_cast<int>(bracket_pairs_[p] & 0xFFFFFFFFu);
      matrix->Row(i)[j / kWordBits] |= std::uint64_t{1} << (j % kWordBits);
    }
  }
  matrix->SymmetrizeFromUpper();
  return true;
}

void RqaAnalyzer::BuildMatrix(const Eigen::Ref<const Eigen::MatrixXd>& points, double epsilon,
                              int theiler_window, RecurrenceMatrix* matrix) {
  LoadPoints(points);
  BuildMatrixFromSquared(epsilon * epsilon, theiler_window, matrix);
}

void RqaAnalyzer::BuildMatrixFromSquared(double epsilon2, int theiler_window,
                                         RecurrenceMatrix* matrix) {
  const int w = std::max(theiler_window, 1);
  matrix->Resize(n_);
  for (int i0 = 0; i0 + w < n_; i0 += kRowBlock) {
    const int rows = std::min(kRowBlock, n_ - w - i0);
    std::uint64_t* below_rows[kRowBlock];
    std::uint64_t* matrix_rows[kRowBlock];
    for (int r = 0; r < rows; ++r) {
      below_rows[r] = below_.data() + static_cast<std::size_t>(r) * WordsFor(n_);
      matrix_rows[r] = matrix->Row(i0 + r);
    }
    std::int64_t counts[kRowBlock];
    ClassifyBlock(i0, rows, w, epsilon2, epsilon2, below_rows, matrix_rows, counts);
  }
  matrix->SymmetrizeFromUpper();
}

RqaResult RqaAnalyzer::Analyze(const Eigen::Ref<const Eigen::MatrixXd>& points,
                               const RqaOptions& options) {
  LoadPoints(points);
  if (n_ <= options.theiler_window) {
    throw std::invalid_argument("rqa: no pairs outside the Theiler window");
  }
  // The selected ε² is compared as it is: squaring a square root could move it by an ulp.
  double epsilon2 = options.epsilon * options.epsilon;
  if (options.threshold == RqaOptions::Threshold::kRecurrenceRate) {
    if (!BuildMatrixAtRate(options.recurrence_rate, options.theiler_window, &matrix_, &epsilon2)) {
      // The same bracket would miss again: straight to the radix selection.
      epsilon2 = SquaredThresholdForRate(options.recurrence_rate, options.theiler_window, false);
      BuildMatrixFromSquared(epsilon2, options.theiler_window, &matrix_);
    }
  } else {
    BuildMatrixFromSquared(epsilon2, options.theiler_window, &matrix_);
  }
  CountRecurrenceLines(matrix_, options.theiler_window, &lines_);
  RqaResult result =
      RqaMeasures(lines_, options.min_diagonal, options.min_vertical, options.min_white);
  result.epsilon = options.threshold == RqaOptions::Threshold::kRecurrenceRate ? std::sqrt(epsilon2)
                                                                               : options.epsilon;
  return result;
}

}  // namespace atlas
