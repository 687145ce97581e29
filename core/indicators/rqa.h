// Recurrence quantification analysis (RQA) of a sampled trajectory
// (Marwan, Romano, Thiel & Kurths, Phys. Rep. 438, 237, 2007).
//
// n points x_0 … x_{n−1} in R^d give the recurrence matrix
//   R_ij = Θ(ε − ‖x_i − x_j‖)   (Euclidean, Θ(0) = 1),
// with the pairs inside the Theiler window, |i − j| < w, left out (w = 1
// removes only the line of identity). Its diagonal lines measure how long
// neighbouring stretches of the orbit stay together (determinism), its
// vertical lines how long a state stays put (laminarity):
//
//   rr     = Σ R_ij / #admissible pairs
//   det    = Σ_{l≥l_min} l P(l) / Σ_{l≥1} l P(l)
//   l_mean = Σ_{l≥l_min} l P(l) / Σ_{l≥l_min} P(l),   l_max = longest diagonal line
//   entr   = −Σ_{l≥l_min} p(l) ln p(l),  p(l) = P(l) / Σ_{l≥l_min} P(l)
//   lam    = Σ_{v≥v_min} v P(v) / Σ_{v≥1} v P(v)
//   tt     = Σ_{v≥v_min} v P(v) / Σ_{v≥v_min} P(v)
//   rte    = −Σ_{t≥t_min} p(t) ln p(t),  p(t) = W(t) / Σ_{t≥t_min} W(t)
//
// where P(l) and P(v) are the histograms of diagonal and vertical line
// lengths and W(t) that of the white vertical lines: the gaps of a column
// between two recurrences on the same side of the Theiler window, each a
// time to return to the ε-ball. rte is the recurrence-time entropy (the
// entropy of the recurrence period density of Little et al. 2007, on white
// lines as in Kraemer et al., Chaos 28, 085720, 2018): a quasi-periodic
// orbit returns after a few distinct times, a chaotic one after a broad
// spread of them, so it is the measure that tells the atlas's regular orbits
// from its chaotic ones (docs/rqa-study.md). A ratio or an entropy with an
// empty denominator (no recurrences, no long lines) is reported as 0.
//
// The threshold is either a fixed ε or the ε that gives a target recurrence
// rate: the ⌈rate · M⌉-th smallest of the M admissible pairwise distances,
// exactly — bitwise the value a full sort of the M distances puts there —
// without storing or sorting them: from M/32 (at most 2¹⁶) sampled pairs a
// bracket that holds the quantile with probability 1 − 6e-5, then the one
// pass that builds the matrix sets the pairs below the bracket and keeps the
// ~0.7 % inside (distance and index) for std::nth_element, which fixes ε and
// their bits. Should the bracket miss or be crowded by ties, a radix
// selection over the distances' bit patterns, 16 bits per pass (memory
// O(n + 2¹⁶)), then a separate build.
//
// The pass works a 64-bit word of the matrix at a time: the 64 squared
// distances of a row's word are summed coordinate by coordinate in
// vectorised loops (AVX-512, AVX2 or baseline x86-64, picked at run time,
// the same bits on each: core/isa_level.h), compared with the bracket's two
// bounds, and the comparisons packed into two words; only the < 1 % of pairs
// inside the bracket are visited one by one (their distance recomputed, to
// the bit, by the same vector sums).
//
// The matrix is a bit matrix, one bit per pair (n²/8 bytes, rows padded to
// 64-bit words). Only its upper triangle is built, word by word with nothing
// cleared first, and the three histograms are counted from it in one pass
// over its rows with word operations (see CountRecurrenceLines): by symmetry
// it holds every line, so the lower triangle is never built unless asked for
// (RqaAnalyzer::matrix).
//
//   atlas::RqaOptions options;                 // target rr 5 %, w = 5
//   atlas::RqaAnalyzer analyzer;               // reusable buffers, one per thread
//   Eigen::MatrixXd points = Eigen::MatrixXd::Random(6, 500);  // one column per sample
//   atlas::RqaResult r = analyzer.Analyze(points, options);
//   std::printf("det = %.3f  rte = %.3f\n", r.det, r.rte);
#ifndef ATLAS_CORE_RQA_H_
#define ATLAS_CORE_RQA_H_

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <new>
#include <string>
#include <utility>
#include <vector>

#include "core/isa_level.h"

namespace atlas {

namespace internal {
struct RqaKernels;  // the kernels of one instruction-set level (core/indicators/rqa.cc)

// std::allocator whose value-less construct() default-initialises: a
// vector of doubles grown by resize() leaves the new elements unwritten, as
// make_unique_for_overwrite does.
template <typename T>
struct DefaultInitAllocator : std::allocator<T> {
  template <typename U>
  struct rebind {
    using other = DefaultInitAllocator<U>;
  };
  DefaultInitAllocator() = default;
  template <typename U>
  DefaultInitAllocator(const DefaultInitAllocator<U>&) noexcept {}
  template <typename U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};
template <typename T>
using UninitializedVector = std::vector<T, DefaultInitAllocator<T>>;
}  // namespace internal

struct RqaOptions {
  enum class Threshold {
    kFixed,           // ε = epsilon
    kRecurrenceRate,  // ε chosen so that rr = recurrence_rate (up to ties)
  };
  // The defaults are those that told regular from chaotic orbits of the
  // atlas best (docs/rqa-study.md): a target rate, not a fixed ε; a window
  // of 1 time unit at the default Δs, which keeps the orbit's own passage
  // through the ε-ball out of the lines; DET on lines of at least 100
  // samples (20 time units), LAM on vertical lines of at least 10, and the
  // recurrence-time entropy on returns after at least 20 samples.
  Threshold threshold = Threshold::kRecurrenceRate;
  double epsilon = 0.1;           // fixed threshold, in the units of the state
  double recurrence_rate = 0.05;  // target rr in (0, 1]
  int theiler_window = 5;         // w ≥ 1: pairs with |i − j| < w are excluded
  int min_diagonal = 100;         // l_min ≥ 1 of det, l_mean, entr
  int min_vertical = 10;          // v_min ≥ 1 of lam, tt
  int min_white = 20;             // t_min ≥ 1 of rte: shorter white lines are not counted

  // Sampling of a trajectory (used by IndicatorEngine, not by RqaAnalyzer).
  double sample_interval = 0.2;  // Δs between samples, time units
  int max_samples = 10000;       // cap on n (memory n²/8 bytes): Δs widens to T/(cap−1)

  bool IsValid(std::string* error) const;
};

struct RqaResult {
  int samples = 0;       // n
  double epsilon = 0.0;  // the threshold used
  double rr = 0.0;
  double det = 0.0;
  double l_mean = 0.0;
  int l_max = 0;
  double entr = 0.0;
  double lam = 0.0;
  double tt = 0.0;
  double rte = 0.0;  // recurrence-time entropy, nats
};

// A symmetric n×n bit matrix, row-major, each row padded to whole 64-bit
// words and the number of rows padded to a multiple of 64 (padding is zero).
class RecurrenceMatrix {
 public:
  RecurrenceMatrix() = default;
  explicit RecurrenceMatrix(int n) { Resize(n); }

  // n×n, all zero; keeps the allocation when it shrinks.
  void Resize(int n);
  // n×n with the words left as they were (new ones zero): for a builder
  // that writes every word it or a reader will read.
  void ResizeForOverwrite(int n);
  int size() const { return n_; }
  int words_per_row() const { return words_per_row_; }
  std::size_t bytes() const { return bits_.size() * sizeof(std::uint64_t); }

  bool Get(int i, int j) const { return (Row(i)[j >> 6] >> (j & 63)) & 1u; }
  // Sets R_ij and R_ji.
  void Set(int i, int j) {
    Row(i)[j >> 6] |= std::uint64_t{1} << (j & 63);
    Row(j)[i >> 6] |= std::uint64_t{1} << (i & 63);
  }

  const std::uint64_t* Row(int i) const {
    return bits_.data() + static_cast<std::size_t>(i) * words_per_row_;
  }
  std::uint64_t* Row(int i) { return bits_.data() + static_cast<std::size_t>(i) * words_per_row_; }

  // Mirrors the upper triangle (j > i) into the lower one by transposing
  // 64×64 bit blocks; the lower triangle must be zero before.
  void SymmetrizeFromUpper();

 private:
  int n_ = 0;
  int words_per_row_ = 0;
  std::vector<std::uint64_t> bits_;
};

// Line-length histograms of a recurrence matrix, entries with |i − j| < w
// ignored. diagonal[l] counts the diagonal lines of length l in the upper
// triangle (each line of the symmetric matrix once: the lower triangle only
// mirrors it, which doubles every P(l) and changes no measure); vertical[v]
// counts the vertical lines of length v in all columns; white[t] the white
// vertical lines of length t: runs of non-recurrent entries of a column
// between two recurrences on the same side of the Theiler band (a return to
// the ε-ball after t + 1 samples; a gap across the band or open at the
// matrix's edge is not counted). Index 0 is unused.
struct RecurrenceLines {
  std::vector<std::int64_t> diagonal;
  std::vector<std::int64_t> vertical;
  std::vector<std::int64_t> white;
  std::int64_t recurrences = 0;       // R_ij = 1 with i < j, admissible
  std::int64_t admissible_pairs = 0;  // pairs i < j with j − i ≥ w
};

// One pass over the rows of the upper triangle, j ≥ i + w: nothing else of
// the matrix is read (the rest may hold anything), since by symmetry it
// holds every line: a column of the full matrix is, above the band, a
// column of the upper triangle and, below it, a row. A line through (i, j)
// starts where its predecessor is 0 (R_{i−1,j−1} on a diagonal, R_{i−1,j} in
// a column, R_{i,j−1} in a row) and ends where its successor is: word
// operations on the rows i−1, i, i+1, shifted by one bit for the diagonals;
// only starts and ends are visited (core/rqa_line_kernel.inc). The level's
// build uses its popcount instruction; every level counts the same.
void CountRecurrenceLines(const RecurrenceMatrix& matrix, int theiler_window,
                          RecurrenceLines* lines);  // BestRqaLevel()
// Throws std::invalid_argument if this CPU lacks `level`.
void CountRecurrenceLines(const RecurrenceMatrix& matrix, int theiler_window, IsaLevel level,
                          RecurrenceLines* lines);

// The measures of the header comment from the histograms.
RqaResult RqaMeasures(const RecurrenceLines& lines, int min_diagonal, int min_vertical,
                      int min_white);

// The instruction-set levels (core/isa_level.h) the pairwise-distance
// kernel of RqaAnalyzer and the line count are compiled for. The best one the CPU has is used;
// each gives the same bits (the same sums in the same order, no fused
// multiply-add, then exact comparisons), which the tests check by forcing
// every level present.
bool RqaLevelAvailable(IsaLevel level);
IsaLevel BestRqaLevel();

// Builds matrices and selects thresholds with buffers kept between calls, so
// that a sweep thread allocates once. Not thread-safe: one per thread.
class RqaAnalyzer {
 public:
  RqaAnalyzer();  // BestRqaLevel()
  // Throws std::invalid_argument if this CPU lacks `level`.
  explicit RqaAnalyzer(IsaLevel level);
  IsaLevel kernel_level() const { return level_; }

  // points: d × n, one column per sample (d ≥ 1, n ≥ 2). `options` must be
  // valid; sample_interval and max_samples are not used here.
  RqaResult Analyze(const Eigen::Ref<const Eigen::MatrixXd>& points, const RqaOptions& options);

  // The ε of a target recurrence rate: the k-th smallest admissible distance,
  // k = max(1, ⌈rate · M⌉), exact. Memory O(n + 2¹⁶ + M/64).
  double RecurrenceRateThreshold(const Eigen::Ref<const Eigen::MatrixXd>& points, double rate,
                                 int theiler_window);

  // R_ij = [‖x_i − x_j‖² ≤ ε²] for j − i ≥ w, mirrored.
  void BuildMatrix(const Eigen::Ref<const Eigen::MatrixXd>& points, double epsilon,
                   int theiler_window, RecurrenceMatrix* matrix);

  // The matrix of the last Analyze or BuildMatrix. Analyze builds and counts
  // the upper triangle only; the first call after it mirrors it into the
  // lower one (n²/8 bytes of transposition that the analysis itself skips).
  const RecurrenceMatrix& matrix();

  // Whether the row kernel skips the groups of columns that a bound from
  // the triangle inequality puts above the threshold (on by default). The
  // bits are the same either way — the switch is for the tests and the
  // benchmark that compare the two.
  void set_distance_bounds(bool on) { distance_bounds_ = on; }
  // Groups of SIMD lanes × the 8 rows of a block that the bound skipped
  // in the last Analyze, BuildMatrix or RecurrenceRateThreshold.
  std::int64_t skipped_lane_groups() const { return skipped_lane_groups_; }
  // The line histograms of the last Analyze.
  const RecurrenceLines& lines() const { return lines_; }

  // Whether a target rate's ε is first sought in a bracket from sampled
  // pairs (on by default); off, by the radix selection alone. The bits are
  // the same either way — the switch is for the tests that compare the two.
  void set_sampled_bracket(bool on) { sampled_bracket_ = on; }
  // How the last Analyze or RecurrenceRateThreshold found ε: a crowded or
  // missed bracket costs the radix selection's passes (time, never a bit).
  enum class ThresholdRoute {
    kFixed,    // a fixed ε: nothing selected
    kRadix,    // the radix selection alone: fewer than 2¹⁴ pairs, or the bracket off
    kBracket,  // the sampled bracket held ε: one pass
    kCrowded,  // ties put more pairs inside the bracket than it keeps
    kMissed,   // ε outside the bracket (continuous distances: p ≈ 4e-5 to 6e-5)
  };
  ThresholdRoute threshold_route() const { return threshold_route_; }

 private:
  // Copies the points into coordinate-major storage, each coordinate
  // contiguous and padded to whole words with NaN.
  void LoadPoints(const Eigen::Ref<const Eigen::MatrixXd>& points);
  // Rows i0 … i0 + rows − 1 (rows ≤ 8) against two bounds of ε²: bit j of
  // below[r] is d_ij² < low, of not_above[r] d_ij² ≤ high, i = i0 + r, for
  // the admissible columns j ≥ i + w, zero before, in the words from the one
  // returned to the row's end (either may be null: not stored);
  // below_counts[r] counts the bits of below[r]. With keep_inside, the pairs
  // with low ≤ d² ≤ high are appended to inside_distances_ / inside_pairs_.
  int ClassifyBlock(int i0, int rows, int w, double low, double high, std::uint64_t* const* below,
                    std::uint64_t* const* not_above, std::int64_t* below_counts, bool keep_inside);
  // d_ij², bitwise the value ClassifyBlock compares.
  double SquaredDistance(int i, int j) const;
  // On the loaded points: the 0-based rank of the target ε² among the m
  // admissible pairs, ε² itself (from the sampled bracket first, when
  // try_bracket), and R from ε².
  std::int64_t TargetRank(double rate, int w, std::int64_t* m) const;
  double SquaredThresholdForRate(double rate, int theiler_window, bool try_bracket);
  // The upper triangle of R from ε²: every word of row i from (i + w)/64 on
  // written, rows without an admissible pair and the lower triangle not.
  void BuildUpperFromSquared(double epsilon2, int theiler_window, RecurrenceMatrix* matrix);
  // Zeroes what the upper build left unwritten, then mirrors the upper triangle.
  static void CompleteLowerTriangle(int theiler_window, RecurrenceMatrix* matrix);
  // A bracket [low, high] of ε² from sampled pairs (false if m is small).
  bool SampledBracket(int w, std::int64_t m, std::int64_t rank, double* low, double* high);
  static std::size_t BracketCap(std::int64_t m);
  // After a pass over the bracket (`below` pairs under it, inside_count_ in
  // it, at most `cap` kept): kBracket if those inside hold the rank-th
  // distance, else kCrowded or kMissed.
  ThresholdRoute BracketRoute(std::size_t cap, std::int64_t rank, std::int64_t below) const;
  // The rank-th smallest (0-based) of the inside_count_ pairs' distances, all in [low, high].
  double SelectFromBracket(double low, double high, std::int64_t rank);
  // R's upper triangle at a target rate in one pass: bits below the bracket
  // set at once, the pairs inside kept until ε² is selected. False if there
  // is no bracket, or it was crowded or missed (threshold_route_ says which).
  bool BuildMatrixAtRate(double rate, int theiler_window, RecurrenceMatrix* matrix,
                         double* epsilon2);

  IsaLevel level_;
  const internal::RqaKernels* kernels_;  // compiled for level_ (core/indicators/rqa.cc)
  int n_ = 0;
  int dim_ = 0;
  std::size_t stride_ = 0;           // n_ rounded up to whole words
  std::vector<double> coordinates_;  // dim_ × stride_, coordinate-major
  std::vector<std::uint64_t> histogram_;
  std::vector<double> candidates_;  // the sampled distances, the radix selection's survivors
  std::vector<double> selection_;
  // The pairs inside the bracket: d² and (i << 32) | j, the first
  // inside_count_ of them (the size is the room ClassifyBlock made; growing
  // it leaves the new slots unwritten, a pass's worth of stores saved).
  internal::UninitializedVector<double> inside_distances_;
  internal::UninitializedVector<std::uint64_t> inside_pairs_;
  std::size_t inside_count_ = 0;
  std::vector<int> line_scratch_;
  // Groups of 4 consecutive points: centres (dim_ × stride_/4) and radii.
  std::vector<double> group_centers_;
  std::vector<double> group_radii_;
  bool bounds_usable_ = false;  // the coordinates small enough for the bound's arithmetic
  bool distance_bounds_ = true;
  bool sampled_bracket_ = true;
  ThresholdRoute threshold_route_ = ThresholdRoute::kFixed;
  std::int64_t skipped_lane_groups_ = 0;
  RecurrenceMatrix matrix_;
  bool matrix_complete_ = true;  // false: only its upper triangle is built
  int matrix_window_ = 1;
  RecurrenceLines lines_;
};

}  // namespace atlas

#endif  // ATLAS_CORE_RQA_H_
