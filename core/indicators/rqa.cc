#include "core/rqa.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>

#include "core/counter_rng.h"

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

// The key of the sampled bracket's pairs: with the point count n as the
// stream's index (StreamPurpose::kRqaBracket), a fixed sequence for each n.
constexpr std::uint64_t kBracketSeed = 0x5EED;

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

// Where ClassifyRows appends the pairs inside a bracket: d² and (i << 32) | j.
// AppendInside hands them out kAppendLanes columns at a time, and may write
// that many slots past the last pair.
constexpr int kAppendLanes = 8;
struct InsidePairs {
  double* distances;
  std::uint64_t* pairs;
  std::size_t count;
};

// The row kernel's AppendLanes where a level has no compress instruction:
// appends the lanes of `mask` (bit k: lane k of kAppendLanes) of d, with
// the pair index first_pair + k, to out_*; returns their number. It may
// write all kAppendLanes slots (the room has that much slack).
inline int AppendLanesOneByOne(const double* d, std::uint64_t first_pair, unsigned mask,
                               double* out_d, std::uint64_t* out_p) {
  int count = 0;
  for (; mask != 0; mask &= mask - 1, ++count) {
    const int lane = __builtin_ctz(mask);
    out_d[count] = d[lane];
    out_p[count] = first_pair + static_cast<std::uint64_t>(lane);
  }
  return count;
}

// The points in groups of kGroupPoints consecutive ones (group a: points
// 4a … 4a + 3), each with a centre c_a and a radius R_a ≥ ‖x_j − c_a‖ for
// its points. By the triangle inequality every pair (i, j) of groups a, b
// has ‖x_i − x_j‖ ≥ ‖c_a − c_b‖ − R_a − R_b, so where that exceeds
// √high (by kSkipMargin, far beyond the few ulps of rounding in any of these
// sums) every computed d_ij² exceeds `high`: ClassifyRows writes those bits
// zero without computing them. The bits are those of the full computation;
// only the work changes. Along a sampled orbit consecutive points are close,
// and at a 5 % recurrence rate most groups are far apart.
constexpr int kGroupPoints = 4;
constexpr double kSkipMargin = 1e-8;
struct SkipBounds {
  const double* centers;  // dim × stride, coordinate-major, NaN where a group has no point
  std::size_t stride;
  const double* radii;
  double reach;          // √high · (1 + kSkipMargin)
  std::int64_t skipped;  // column groups of kLanes columns (all rows of a block) skipped
};

// One instance of core/rqa_row_kernel.inc per instruction set, each in its
// own namespace (internal linkage: nothing compiled for a wider set can be
// linked in place of the baseline).
namespace baseline {
#if defined(__SSE2__)
using Vector = __m128d;
constexpr int kLanes = 2;
inline Vector Load(const double* p) { return _mm_loadu_pd(p); }
inline void Store(double* p, Vector v) { _mm_storeu_pd(p, v); }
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
inline void Store(double* p, Vector v) { *p = v; }
inline Vector Broadcast(double x) { return x; }
inline Vector Sub(Vector a, Vector b) { return a - b; }
inline Vector Mul(Vector a, Vector b) { return a * b; }
inline Vector Add(Vector a, Vector b) { return a + b; }
inline unsigned LessMask(Vector a, Vector b) { return a < b; }
inline unsigned LessEqualMask(Vector a, Vector b) { return a <= b; }
#endif
inline constexpr auto& AppendLanes = AppendLanesOneByOne;
#include "core/rqa_line_kernel.inc"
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
inline void Store(double* p, Vector v) { _mm256_storeu_pd(p, v); }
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
inline constexpr auto& AppendLanes = AppendLanesOneByOne;
#include "core/rqa_line_kernel.inc"
#include "core/rqa_row_kernel.inc"
}  // namespace avx2
#pragma GCC pop_options

#pragma GCC push_options
#pragma GCC target("avx512f,popcnt")
namespace avx512 {
using Vector = __m512d;
constexpr int kLanes = 8;
inline Vector Load(const double* p) { return _mm512_loadu_pd(p); }
inline void Store(double* p, Vector v) { _mm512_storeu_pd(p, v); }
inline Vector Broadcast(double x) { return _mm512_set1_pd(x); }
inline Vector Sub(Vector a, Vector b) { return _mm512_sub_pd(a, b); }
inline Vector Mul(Vector a, Vector b) { return _mm512_mul_pd(a, b); }
inline Vector Add(Vector a, Vector b) { return _mm512_add_pd(a, b); }
inline unsigned LessMask(Vector a, Vector b) { return _mm512_cmp_pd_mask(a, b, _CMP_LT_OQ); }
inline unsigned LessEqualMask(Vector a, Vector b) { return _mm512_cmp_pd_mask(a, b, _CMP_LE_OQ); }
// AppendLanes (see the baseline's) by compressing the 8 lanes in registers
// and storing all 8: no loop over the bits.
inline int AppendLanes(const double* d, std::uint64_t first_pair, unsigned mask, double* out_d,
                       std::uint64_t* out_p) {
  const auto k = static_cast<__mmask8>(mask);
  _mm512_storeu_pd(out_d, _mm512_maskz_compress_pd(k, _mm512_loadu_pd(d)));
  const __m512i pairs = _mm512_add_epi64(_mm512_set1_epi64(static_cast<long long>(first_pair)),
                                         _mm512_set_epi64(7, 6, 5, 4, 3, 2, 1, 0));
  _mm512_storeu_si512(out_p, _mm512_maskz_compress_epi64(k, pairs));
  return __builtin_popcount(mask);
}
#include "core/rqa_line_kernel.inc"
#include "core/rqa_row_kernel.inc"
}  // namespace avx512
#pragma GCC pop_options
#endif

using ClassifyRowsFunction = void (*)(const double*, std::size_t, int, int, int, int, int, int,
                                      double, double, std::uint64_t* const*, std::uint64_t* const*,
                                      std::int64_t*, InsidePairs*, SkipBounds*);
using CountUpperLinesFunction = void (*)(const std::uint64_t*, std::size_t, int, int, std::int64_t*,
                                         std::int64_t*, std::int64_t*, int*, int*, int*,
                                         std::int64_t*);

}  // namespace

// The kernels of one instruction-set level.
struct internal::RqaKernels {
  ClassifyRowsFunction classify_rows;
  CountUpperLinesFunction count_upper_lines;
};

namespace {

constexpr internal::RqaKernels kBaselineKernels{baseline::ClassifyRows, baseline::CountUpperLines};
#ifdef ATLAS_RQA_X86_LEVELS
constexpr internal::RqaKernels kAvx2Kernels{avx2::ClassifyRows, avx2::CountUpperLines};
constexpr internal::RqaKernels kAvx512Kernels{avx512::ClassifyRows, avx512::CountUpperLines};
#endif

// The kernels of a level, or null where this CPU or build lacks it.
const internal::RqaKernels* KernelsOf(IsaLevel level) {
  switch (level) {
    case IsaLevel::kBaseline:
      return &kBaselineKernels;
#ifdef ATLAS_RQA_X86_LEVELS
    case IsaLevel::kAvx2:
      return CpuRunsIsaLevel(level) ? &kAvx2Kernels : nullptr;
    case IsaLevel::kAvx512:
      return CpuRunsIsaLevel(level) ? &kAvx512Kernels : nullptr;
#endif
    default:
      return nullptr;
  }
}

}  // namespace

bool RqaLevelAvailable(IsaLevel level) { return KernelsOf(level) != nullptr; }

IsaLevel BestRqaLevel() {
  for (IsaLevel level : {IsaLevel::kAvx512, IsaLevel::kAvx2}) {
    if (RqaLevelAvailable(level)) return level;
  }
  return IsaLevel::kBaseline;
}

RqaAnalyzer::RqaAnalyzer() : RqaAnalyzer(BestRqaLevel()) {}

RqaAnalyzer::RqaAnalyzer(IsaLevel level) : level_(level), kernels_(KernelsOf(level)) {
  if (kernels_ == nullptr) {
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
  ResizeForOverwrite(n);
  std::fill(bits_.begin(), bits_.end(), 0);
}

void RecurrenceMatrix::ResizeForOverwrite(int n) {
  n_ = n;
  words_per_row_ = WordsFor(n);
  // Rows padded to a multiple of 64 so that SymmetrizeFromUpper works on whole blocks.
  bits_.resize(static_cast<std::size_t>(words_per_row_) * kWordBits * words_per_row_);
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

namespace {

// The histograms of `matrix` by the kernels' CountUpperLines; `scratch` is
// resized to its 3n ints.
void CountLinesWith(const internal::RqaKernels& kernels, const RecurrenceMatrix& matrix,
                    int theiler_window, RecurrenceLines* lines, std::vector<int>* scratch) {
  const int n = matrix.size();
  const int w = std::max(theiler_window, 1);
  lines->diagonal.assign(n + 1, 0);
  lines->vertical.assign(n + 1, 0);
  lines->white.assign(n + 1, 0);
  lines->recurrences = 0;
  const std::int64_t off_window = std::max(n - w, 0);
  lines->admissible_pairs = off_window * (off_window + 1) / 2;  // Σ_{k=w}^{n−1} (n − k)
  if (n == 0) return;
  scratch->resize(3 * static_cast<std::size_t>(n));
  int* s = scratch->data();
  kernels.count_upper_lines(matrix.Row(0), static_cast<std::size_t>(matrix.words_per_row()), n, w,
                            lines->diagonal.data(), lines->vertical.data(), lines->white.data(), s,
                            s + n, s + 2 * n, &lines->recurrences);
}

}  // namespace

void CountRecurrenceLines(const RecurrenceMatrix& matrix, int theiler_window,
                          RecurrenceLines* lines) {
  CountRecurrenceLines(matrix, theiler_window, BestRqaLevel(), lines);
}

void CountRecurrenceLines(const RecurrenceMatrix& matrix, int theiler_window, IsaLevel level,
                          RecurrenceLines* lines) {
  const internal::RqaKernels* kernels = KernelsOf(level);
  if (kernels == nullptr) {
    throw std::invalid_argument("rqa: this CPU cannot run the requested kernel level");
  }
  std::vector<int> scratch;
  CountLinesWith(*kernels, matrix, theiler_window, lines, &scratch);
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
  skipped_lane_groups_ = 0;
  // Each coordinate padded to whole words with NaN: a padding column's
  // distance is NaN and compares false with every bound.
  stride_ = static_cast<std::size_t>(WordsFor(n_)) * kWordBits;
  coordinates_.assign(static_cast<std::size_t>(dim_) * stride_,
                      std::numeric_limits<double>::quiet_NaN());
  for (int c = 0; c < dim_; ++c) {
    for (int j = 0; j < n_; ++j) coordinates_[c * stride_ + j] = points(c, j);
  }
  // The groups of SkipBounds: centre the middle of the group's bounding box,
  // radius the largest distance to it, enlarged by the margin (relative,
  // for rounding) and 1e-150 (absolute, for squares that underflow). Only
  // for coordinates below 1e100, where no square or sum overflows.
  const double largest = points.cwiseAbs().maxCoeff();
  bounds_usable_ = largest < 1e100;
  const std::size_t groups = stride_ / kGroupPoints;
  group_centers_.assign(static_cast<std::size_t>(dim_) * groups,
                        std::numeric_limits<double>::quiet_NaN());
  group_radii_.assign(groups, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t a = 0; a * kGroupPoints < static_cast<std::size_t>(n_); ++a) {
    const int first = static_cast<int>(a) * kGroupPoints;
    const int last = std::min(first + kGroupPoints, n_);  // exclusive
    for (int c = 0; c < dim_; ++c) {
      const double* x = coordinates_.data() + c * stride_;
      const auto [low, high] = std::minmax_element(x + first, x + last);
      group_centers_[c * groups + a] = *low + (*high - *low) / 2;
    }
    double radius2 = 0;
    for (int j = first; j < last; ++j) {
      double r2 = 0;
      for (int c = 0; c < dim_; ++c) {
        const double t = coordinates_[c * stride_ + j] - group_centers_[c * groups + a];
        r2 += t * t;
      }
      radius2 = std::max(radius2, r2);
    }
    group_radii_[a] = std::sqrt(radius2) * (1 + kSkipMargin) + 1e-150;
  }
}

int RqaAnalyzer::ClassifyBlock(int i0, int rows, int w, double low, double high,
                               std::uint64_t* const* below, std::uint64_t* const* not_above,
                               std::int64_t* below_counts, bool keep_inside) {
  const int first_word = (i0 + w) / kWordBits;
  InsidePairs inside{nullptr, nullptr, inside_count_};
  if (keep_inside) {
    // Room for every pair of the block, and AppendInside's slack.
    const std::size_t room = inside_count_ + kAppendLanes +
                             static_cast<std::size_t>(rows) * kWordBits *
                                 static_cast<std::size_t>(WordsFor(n_) - first_word);
    if (inside_distances_.size() < room) {
      inside_distances_.resize(room);
      inside_pairs_.resize(room);
    }
    inside.distances = inside_distances_.data();
    inside.pairs = inside_pairs_.data();
  }
  // The bounds where √high is a normal number whose square is far from
  // overflow (an open bracket, high = ∞, has none).
  SkipBounds bounds{group_centers_.data(), stride_ / kGroupPoints, group_radii_.data(),
                    std::sqrt(high) * (1 + kSkipMargin), 0};
  const bool bounded = distance_bounds_ && bounds_usable_ && high >= 1e-200 && high <= 1e200;
  kernels_->classify_rows(coordinates_.data(), stride_, dim_, i0, rows, w, first_word, WordsFor(n_),
                          low, high, below, not_above, below_counts,
                          keep_inside ? &inside : nullptr, bounded ? &bounds : nullptr);
  inside_count_ = inside.count;
  skipped_lane_groups_ += bounds.skipped;
  return first_word;
}

double RqaAnalyzer::SquaredDistance(int i, int j) const {
  return RecomputeSquaredDistance(coordinates_.data(), stride_, dim_, i, j);
}

double RqaAnalyzer::RecurrenceRateThreshold(const Eigen::Ref<const Eigen::MatrixXd>& points,
                                            double rate, int theiler_window) {
  LoadPoints(points);
  threshold_route_ = ThresholdRoute::kRadix;  // unless a bracket is tried
  return std::sqrt(SquaredThresholdForRate(rate, theiler_window, sampled_bracket_));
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
  SeededStream random(kBracketSeed, StreamPurpose::kRqaBracket, static_cast<std::uint64_t>(n_));
  auto index = [&](std::uint32_t bits) {  // uniform in [0, n) by Lemire's multiply-shift
    return static_cast<int>((static_cast<std::uint64_t>(bits) * static_cast<std::uint64_t>(n_)) >>
                            32);
  };
  candidates_.resize(samples);
  for (double& d : candidates_) {
    int i = 0, j = 0;
    do {  // both ends from the halves of one word: two pairs a Philox block
      const std::uint64_t word = random.NextWord();
      i = index(static_cast<std::uint32_t>(word >> 32));
      j = index(static_cast<std::uint32_t>(word));
    } while (std::abs(i - j) < w);
    d = SquaredDistance(std::min(i, j), std::max(i, j));
  }
  // The sample's count below the true quantile is binomial(S, q): ±4σ (plus
  // one for rounding) misses with probability ~6e-5, and a miss only costs
  // time, never a bit — the radix fallback's few passes over the pairs. Its
  // expected share (6e-5 × some ten passes) is far below what the narrower
  // bracket saves against ±6σ: a third of the pairs inside (1 % of M at a
  // 5 % rate and S = 2¹⁶, now 0.7 %), whose keeping, selecting and setting
  // was a sixth of the analysis at n = 10⁴.
  const double s = static_cast<double>(samples);
  const double q = static_cast<double>(rank) / static_cast<double>(m);
  const double spread = 4 * std::sqrt(s * q * (1 - q)) + 1;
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

RqaAnalyzer::ThresholdRoute RqaAnalyzer::BracketRoute(std::size_t cap, std::int64_t rank,
                                                      std::int64_t below) const {
  // Ties crowd the bracket (more than `cap` inside): the radix route.
  if (inside_count_ > cap) return ThresholdRoute::kCrowded;
  const auto inside = static_cast<std::int64_t>(inside_count_);
  return rank >= below && rank < below + inside ? ThresholdRoute::kBracket
                                                : ThresholdRoute::kMissed;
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
    inside_count_ = 0;
    std::int64_t below = 0;
    for (int i0 = 0; i0 + w < n_ && inside_count_ <= cap; i0 += kRowBlock) {
      const int rows = std::min(kRowBlock, n_ - w - i0);
      std::int64_t counts[kRowBlock];
      ClassifyBlock(i0, rows, w, low, high, nullptr, nullptr, counts, true);
      for (int r = 0; r < rows; ++r) below += counts[r];
    }
    threshold_route_ = BracketRoute(cap, rank, below);
    if (threshold_route_ == ThresholdRoute::kBracket) {
      return SelectFromBracket(low, high, rank - below);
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
  // The pairs inside into kBuckets equal parts of [low, high] by a map that
  // never decreases with d (each step rounds monotonically), so the bucket
  // where the counts pass `rank` holds the answer, and only it is selected.
  const double* values = inside_distances_.data();
  const std::size_t count = inside_count_;
  const double scale = kBuckets / (high - low);
  if (!(std::isfinite(scale) && scale > 0)) {  // an open or empty bracket: select directly
    selection_.assign(values, values + count);
    std::nth_element(selection_.begin(), selection_.begin() + rank, selection_.end());
    return selection_[rank];
  }
  auto bucket = [&](double d) {
    return std::min(static_cast<int>((d - low) * scale), kBuckets - 1);  // d ≥ low: ≥ 0
  };
  histogram_.assign(kBuckets, 0);
  for (std::size_t p = 0; p < count; ++p) ++histogram_[bucket(values[p])];
  int target = 0;
  while (rank >= static_cast<std::int64_t>(histogram_[target])) {
    rank -= static_cast<std::int64_t>(histogram_[target++]);
  }
  selection_.clear();
  for (std::size_t p = 0; p < count; ++p) {
    if (bucket(values[p]) == target) selection_.push_back(values[p]);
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
  // Only the upper triangle is built (every word of it written: no clear).
  const std::size_t cap = BracketCap(m);
  inside_count_ = 0;
  matrix->ResizeForOverwrite(n_);
  std::int64_t below = 0;
  for (int i0 = 0; i0 + w < n_ && inside_count_ <= cap; i0 += kRowBlock) {
    const int rows = std::min(kRowBlock, n_ - w - i0);
    // The pairs below the bracket go straight into the rows.
    std::uint64_t* below_rows[kRowBlock];
    for (int r = 0; r < rows; ++r) below_rows[r] = matrix->Row(i0 + r);
    std::int64_t counts[kRowBlock];
    ClassifyBlock(i0, rows, w, low, high, below_rows, nullptr, counts, true);
    for (int r = 0; r < rows; ++r) below += counts[r];
  }
  threshold_route_ = BracketRoute(cap, rank, below);
  if (threshold_route_ != ThresholdRoute::kBracket) return false;
  *epsilon2 = SelectFromBracket(low, high, rank - below);
  // Locals: a store into the matrix's words could otherwise alias the counts.
  const double* distances = inside_distances_.data();
  const std::uint64_t* pairs = inside_pairs_.data();
  const std::size_t count = inside_count_;
  const double threshold = *epsilon2;
  std::uint64_t* bits = matrix->Row(0);
  const auto words = static_cast<std::size_t>(matrix->words_per_row());
  // Without a branch: about half the pairs inside fall below ε², in no
  // predictable order, so a branch would miss on every other pair.
  for (std::size_t p = 0; p < count; ++p) {
    const std::size_t i = pairs[p] >> 32;
    const std::size_t j = pairs[p] & 0xFFFFFFFFu;
    bits[i * words + j / kWordBits] |= std::uint64_t{distances[p] <= threshold} << (j % kWordBits);
  }
  return true;
}

void RqaAnalyzer::BuildMatrix(const Eigen::Ref<const Eigen::MatrixXd>& points, double epsilon,
                              int theiler_window, RecurrenceMatrix* matrix) {
  LoadPoints(points);
  BuildUpperFromSquared(epsilon * epsilon, theiler_window, matrix);
  CompleteLowerTriangle(theiler_window, matrix);
}

void RqaAnalyzer::BuildUpperFromSquared(double epsilon2, int theiler_window,
                                        RecurrenceMatrix* matrix) {
  const int w = std::max(theiler_window, 1);
  matrix->ResizeForOverwrite(n_);
  for (int i0 = 0; i0 + w < n_; i0 += kRowBlock) {
    const int rows = std::min(kRowBlock, n_ - w - i0);
    std::uint64_t* matrix_rows[kRowBlock];
    for (int r = 0; r < rows; ++r) matrix_rows[r] = matrix->Row(i0 + r);
    std::int64_t counts[kRowBlock];
    ClassifyBlock(i0, rows, w, epsilon2, epsilon2, nullptr, matrix_rows, counts, false);
  }
}

void RqaAnalyzer::CompleteLowerTriangle(int theiler_window, RecurrenceMatrix* matrix) {
  // Zero what the build may not have written — the words of row i before
  // (i + w)/64 (from there on it wrote them, zero before column i + w),
  // every row without an admissible pair and the padding rows — then mirror.
  const int n = matrix->size();
  const int w = std::max(theiler_window, 1);
  const int words = matrix->words_per_row();
  for (int i = 0; i < words * kWordBits; ++i) {
    std::uint64_t* row = matrix->Row(i);
    const int written_from = i + w < n ? (i + w) / kWordBits : words;
    std::fill(row, row + written_from, 0);
  }
  matrix->SymmetrizeFromUpper();
}

const RecurrenceMatrix& RqaAnalyzer::matrix() {
  if (!matrix_complete_) {
    CompleteLowerTriangle(matrix_window_, &matrix_);
    matrix_complete_ = true;
  }
  return matrix_;
}

RqaResult RqaAnalyzer::Analyze(const Eigen::Ref<const Eigen::MatrixXd>& points,
                               const RqaOptions& options) {
  LoadPoints(points);
  if (n_ <= options.theiler_window) {
    throw std::invalid_argument("rqa: no pairs outside the Theiler window");
  }
  // The selected ε² is compared as it is: squaring a square root could move it by an ulp.
  double epsilon2 = options.epsilon * options.epsilon;
  threshold_route_ = ThresholdRoute::kFixed;
  if (options.threshold == RqaOptions::Threshold::kRecurrenceRate) {
    threshold_route_ = ThresholdRoute::kRadix;  // unless a bracket is tried
    if (!sampled_bracket_ ||
        !BuildMatrixAtRate(options.recurrence_rate, options.theiler_window, &matrix_, &epsilon2)) {
      // No bracket (switched off, too few pairs), or one crowded or missed
      // that would be so again: straight to the radix selection.
      epsilon2 = SquaredThresholdForRate(options.recurrence_rate, options.theiler_window, false);
      BuildUpperFromSquared(epsilon2, options.theiler_window, &matrix_);
    }
  } else {
    BuildUpperFromSquared(epsilon2, options.theiler_window, &matrix_);
  }
  // The lines from the upper triangle; the lower one is only filled in if matrix() asks.
  matrix_complete_ = false;
  matrix_window_ = options.theiler_window;
  CountLinesWith(*kernels_, matrix_, options.theiler_window, &lines_, &line_scratch_);
  RqaResult result =
      RqaMeasures(lines_, options.min_diagonal, options.min_vertical, options.min_white);
  result.epsilon = options.threshold == RqaOptions::Threshold::kRecurrenceRate ? std::sqrt(epsilon2)
                                                                               : options.epsilon;
  return result;
}

}  // namespace atlas
