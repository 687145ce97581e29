#include "core/rqa.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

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

// Sets bit j of `row` for every j in [begin, n) with recurrent(j), one word
// at a time (j increasing, so side effects of `recurrent` keep that order);
// returns how many bits it set.
template <typename Recurrent>
std::int64_t SetRowBits(std::uint64_t* row, int begin, int n, Recurrent&& recurrent) {
  std::int64_t set = 0;
  for (int j = begin; j < n;) {
    const int word = j / kWordBits;
    const int end = std::min(n, (word + 1) * kWordBits);
    std::uint64_t bits = 0;
    for (; j < end; ++j) bits |= static_cast<std::uint64_t>(recurrent(j)) << (j % kWordBits);
    row[word] |= bits;
    set += std::popcount(bits);
  }
  return set;
}

}  // namespace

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
  coordinates_.resize(static_cast<std::size_t>(dim_) * n_);
  for (int c = 0; c < dim_; ++c) {
    for (int j = 0; j < n_; ++j) coordinates_[static_cast<std::size_t>(c) * n_ + j] = points(c, j);
  }
  distances_.resize(n_);
}

void RqaAnalyzer::SquaredDistancesFrom(int i, int begin) {
  double* d = distances_.data();
  // The same operations in the same order in every pass, so that the selected
  // ε² is bit-identical to the value compared against when building R.
  const double* x = coordinates_.data();
  const double xi = x[i];
  for (int j = begin; j < n_; ++j) {
    const double t = x[j] - xi;
    d[j] = t * t;
  }
  for (int c = 1; c < dim_; ++c) {
    const double* xc = coordinates_.data() + static_cast<std::size_t>(c) * n_;
    const double xci = xc[i];
    for (int j = begin; j < n_; ++j) {
      const double t = xc[j] - xci;
      d[j] += t * t;
    }
  }
}

double RqaAnalyzer::RecurrenceRateThreshold(const Eigen::Ref<const Eigen::MatrixXd>& points,
                                            double rate, int theiler_window) {
  LoadPoints(points);
  return std::sqrt(SquaredThresholdForRate(rate, theiler_window));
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
    d = 0;
    for (int c = 0; c < dim_; ++c) {
      const double* x = coordinates_.data() + static_cast<std::size_t>(c) * n_;
      d += (x[j] - x[i]) * (x[j] - x[i]);
    }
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

double RqaAnalyzer::SquaredThresholdForRate(double rate, int theiler_window) {
  const int w = std::max(theiler_window, 1);
  std::int64_t m = 0;
  std::int64_t rank = TargetRank(rate, w, &m);

  double low = 0, high = 0;
  if (SampledBracket(w, m, rank, &low, &high)) {
    // One pass: count the distances below the bracket, keep those inside.
    const std::size_t cap = BracketCap(m);
    candidates_.clear();
    std::int64_t below = 0;
    bool crowded = false;
    for (int i = 0; i + w < n_ && !crowded; ++i) {
      SquaredDistancesFrom(i, i + w);
      for (int j = i + w; j < n_; ++j) {
        const double d = distances_[j];
        if (d < low) {
          ++below;
        } else if (d <= high) {
          candidates_.push_back(d);
        }
      }
      crowded = candidates_.size() > cap;  // ties crowd the bracket: take the radix route
    }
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
  auto for_each_distance = [&](auto&& visit) {
    for (int i = 0; i + w < n_; ++i) {
      SquaredDistancesFrom(i, i + w);
      for (int j = i + w; j < n_; ++j) visit(distances_[j]);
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
  const double* d = distances_.data();
  for (int i = 0; i + w < n_; ++i) {
    SquaredDistancesFrom(i, i + w);
    below += SetRowBits(matrix->Row(i), i + w, n_, [&](int j) {
      if (d[j] >= low && d[j] <= high) {
        candidates_.push_back(d[j]);
        bracket_pairs_.push_back((static_cast<std::uint64_t>(i) << 32) |
                                 static_cast<std::uint32_t>(j));
      }
      return d[j] < low;
    });
    if (candidates_.size() > cap) return false;
  }
  const auto inside = static_cast<std::int64_t>(candidates_.size());
  if (rank < below || rank >= below + inside) return false;
  selection_ = candidates_;
  std::nth_element(selection_.begin(), selection_.begin() + (rank - below), selection_.end());
  *epsilon2 = selection_[rank - below];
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
  const double* d = distances_.data();
  for (int i = 0; i + w < n_; ++i) {
    SquaredDistancesFrom(i, i + w);
    SetRowBits(matrix->Row(i), i + w, n_, [&](int j) { return d[j] <= epsilon2; });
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
      epsilon2 = SquaredThresholdForRate(options.recurrence_rate, options.theiler_window);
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
