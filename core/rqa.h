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
// exactly, without storing the M distances: from M/32 (at most 2¹⁶) sampled
// pairs a bracket that holds the quantile with probability 1 − 1e-9, then
// the one pass that builds the matrix sets the pairs below the bracket and
// keeps the ~1 % inside (distance and index) for std::nth_element, which
// fixes ε and their bits. Should the bracket miss or be crowded by ties, a
// radix selection over the distances' bit patterns, 16 bits per pass
// (memory O(n + 2¹⁶)), then a separate build.
//
// The matrix is a bit matrix, one bit per pair (n²/8 bytes, rows padded to
// 64-bit words), and the three histograms are counted in one pass over its rows
// with word operations (see CountRecurrenceLines).
//
//   atlas::RqaOptions options;                 // target rr 5 %, w = 5
//   atlas::RqaAnalyzer analyzer;               // reusable buffers, one per thread
//   Eigen::MatrixXd points(6, n);              // one column per sample
//   atlas::RqaResult r = analyzer.Analyze(points, options);
//   std::printf("det = %.3f  rte = %.3f\n", r.det, r.rte);
#ifndef ATLAS_CORE_RQA_H_
#define ATLAS_CORE_RQA_H_

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace atlas {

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

// One pass over the rows. A diagonal line through (i, j) starts where
// R_{i−1,j−1} = 0 and ends where R_{i+1,j+1} = 0: both are word operations on
// the rows i−1, i, i+1 shifted by one bit, and only starts and ends touch the
// per-diagonal start row. Vertical lines of column j are the runs of row j
// (R is symmetric), read a word at a time.
void CountRecurrenceLines(const RecurrenceMatrix& matrix, int theiler_window,
                          RecurrenceLines* lines);

// The measures of the header comment from the histograms.
RqaResult RqaMeasures(const RecurrenceLines& lines, int min_diagonal, int min_vertical,
                      int min_white);

// Builds matrices and selects thresholds with buffers kept between calls, so
// that a sweep thread allocates once. Not thread-safe: one per thread.
class RqaAnalyzer {
 public:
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

  const RecurrenceMatrix& matrix() const { return matrix_; }
  // The line histograms of the last Analyze.
  const RecurrenceLines& lines() const { return lines_; }

 private:
  // Copies the points into coordinate-major storage (each coordinate contiguous).
  void LoadPoints(const Eigen::Ref<const Eigen::MatrixXd>& points);
  // distances_[j] = ‖x_i − x_j‖² for j in [begin, n).
  void SquaredDistancesFrom(int i, int begin);
  // On the loaded points: the 0-based rank of the target ε² among the m
  // admissible pairs, ε² itself, and R from ε².
  std::int64_t TargetRank(double rate, int w, std::int64_t* m) const;
  double SquaredThresholdForRate(double rate, int theiler_window);
  void BuildMatrixFromSquared(double epsilon2, int theiler_window, RecurrenceMatrix* matrix);
  // A bracket [low, high] of ε² from sampled pairs (false if m is small).
  bool SampledBracket(int w, std::int64_t m, std::int64_t rank, double* low, double* high);
  static std::size_t BracketCap(std::int64_t m);
  // R at a target rate in one pass: bits below the bracket set at once, the
  // pairs inside kept until ε² is selected. False if the bracket missed.
  bool BuildMatrixAtRate(double rate, int theiler_window, RecurrenceMatrix* matrix,
                         double* epsilon2);

  int n_ = 0;
  int dim_ = 0;
  std::vector<double> coordinates_;  // dim_ × n_, coordinate-major
  std::vector<double> distances_;    // one row of squared distances
  std::vector<std::uint64_t> histogram_;
  std::vector<double> candidates_;
  std::vector<double> selection_;
  std::vector<std::uint64_t> bracket_pairs_;  // (i << 32) | j of the pairs inside the bracket
  RecurrenceMatrix matrix_;
  RecurrenceLines lines_;
};

}  // namespace atlas

#endif  // ATLAS_CORE_RQA_H_
