#include "core/rqa.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <random>
#include <vector>

#include "core/indicators.h"
#include "tests/core/rqa_oracle.h"
#include "tests/core/uniform.h"

namespace atlas {
namespace {

using testing::NaiveLines;
using testing::Uniform;

Eigen::MatrixXd RandomPoints(int dim, int n, std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  Eigen::MatrixXd points(dim, n);
  for (int j = 0; j < n; ++j) {
    for (int c = 0; c < dim; ++c) points(c, j) = Uniform(engine);
  }
  return points;
}

// Points uniform on the unit circle: every ε-neighbourhood has the same
// measure, so the recurrences of independent points are independent events.
Eigen::MatrixXd RandomCirclePoints(int n, std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  Eigen::MatrixXd points(2, n);
  for (int j = 0; j < n; ++j) {
    const double angle = 2 * std::numbers::pi * Uniform(engine);
    points(0, j) = std::cos(angle);
    points(1, j) = std::sin(angle);
  }
  return points;
}

// The small recurrence plot counted by hand below (█ = 1; the line of
// identity, ·, is set too and must be ignored with w = 1):
//
//        j: 0 1 2 3 4 5 6 7
//   i = 0   · █ . █ . . . █
//   i = 1   █ · █ . . . █ .
//   i = 2   . █ · █ . . . █
//   i = 3   █ . █ · . . . .
//   i = 4   . . . . · . █ .
//   i = 5   . . . . . · █ █
//   i = 6   . █ . . █ █ · .
//   i = 7   █ . █ . . █ . ·
//
// Upper-triangle diagonal lines: (0,1)(1,2)(2,3) of length 3; (4,6)(5,7) and
// (1,6)(2,7) of length 2; (5,6), (0,3), (0,7) of length 1. So P(1) = 3,
// P(2) = 2, P(3) = 1 and 10 recurrences among 7·8/2 = 28 pairs.
// Vertical lines, column by column (the band breaks runs): col 0 {1}{3}{7},
// col 1 {0}{2}{6}, col 2 {1}{3}{7}, col 3 {0}{2}, col 4 {6}, col 5 {6,7},
// col 6 {1}{4,5}, col 7 {0}{2}{5}: P(1) = 16, P(2) = 2.
RecurrenceMatrix HandDrawnMatrix() {
  RecurrenceMatrix matrix(8);
  for (int i = 0; i < 8; ++i) matrix.Set(i, i);
  const int pairs[][2] = {{0, 1}, {1, 2}, {2, 3}, {5, 6}, {4, 6},
                          {5, 7}, {0, 3}, {1, 6}, {2, 7}, {0, 7}};
  for (const auto& p : pairs) matrix.Set(p[0], p[1]);
  return matrix;
}

TEST(RecurrenceLines, HandDrawnMatrixHistograms) {
  RecurrenceLines lines;
  CountRecurrenceLines(HandDrawnMatrix(), /*theiler_window=*/1, &lines);
  EXPECT_EQ(lines.recurrences, 10);
  EXPECT_EQ(lines.admissible_pairs, 28);
  EXPECT_EQ(lines.diagonal, (std::vector<std::int64_t>{0, 3, 2, 1, 0, 0, 0, 0, 0}));
  EXPECT_EQ(lines.vertical, (std::vector<std::int64_t>{0, 16, 2, 0, 0, 0, 0, 0, 0}));
  // White lines, column by column, each side of the band separately: col 0
  // rows 1·3·7 → gaps {2}, {4,5,6}; col 1 rows 2·6 below the band → {3,4,5};
  // col 2 rows 3·7 → {4,5,6}; col 3 rows 0·2 above → {1}; col 4, col 5 none;
  // col 6 rows 1·4·5 above → {2,3}; col 7 rows 0·2·5 → {1}, {3,4}.
  // So P(1) = 3, P(2) = 2, P(3) = 3.
  EXPECT_EQ(lines.white, (std::vector<std::int64_t>{0, 3, 2, 3, 0, 0, 0, 0, 0}));
}

TEST(RecurrenceLines, HandDrawnMatrixMeasures) {
  RecurrenceLines lines;
  CountRecurrenceLines(HandDrawnMatrix(), 1, &lines);
  const RqaResult r = RqaMeasures(lines, /*min_diagonal=*/2, /*min_vertical=*/2, /*min_white=*/1);
  EXPECT_EQ(r.samples, 8);
  EXPECT_DOUBLE_EQ(r.rr, 10.0 / 28.0);
  EXPECT_DOUBLE_EQ(r.det, 7.0 / 10.0);    // (2·2 + 3·1) / 10
  EXPECT_DOUBLE_EQ(r.l_mean, 7.0 / 3.0);  // 7 points in 3 lines of length ≥ 2
  EXPECT_EQ(r.l_max, 3);
  // p(2) = 2/3, p(3) = 1/3.
  EXPECT_DOUBLE_EQ(r.entr, -(2.0 / 3.0) * std::log(2.0 / 3.0) - (1.0 / 3.0) * std::log(1.0 / 3.0));
  EXPECT_DOUBLE_EQ(r.lam, 4.0 / 20.0);  // 2·2 of 16·1 + 2·2 points
  EXPECT_DOUBLE_EQ(r.tt, 2.0);
  // White lines P(1) = 3, P(2) = 2, P(3) = 3 (HandDrawnMatrixHistograms): p = 3/8, 2/8, 3/8.
  EXPECT_DOUBLE_EQ(r.rte,
                   -2 * (3.0 / 8.0) * std::log(3.0 / 8.0) - (2.0 / 8.0) * std::log(2.0 / 8.0));
  // t_min = 2 drops the three of length 1: p = 2/5, 3/5; t_min = 4 leaves none (0).
  EXPECT_DOUBLE_EQ(RqaMeasures(lines, 2, 2, /*min_white=*/2).rte,
                   -(2.0 / 5.0) * std::log(2.0 / 5.0) - (3.0 / 5.0) * std::log(3.0 / 5.0));
  EXPECT_EQ(RqaMeasures(lines, 2, 2, /*min_white=*/4).rte, 0.0);
}

TEST(RecurrenceLines, TheilerWindowTwoDropsTheFirstDiagonal) {
  // w = 2 also removes offset 1: left are (4,6)(5,7), (1,6)(2,7) of length 2
  // and (0,3), (0,7) of length 1 among 6·7/2 = 21 pairs. Columns with the band
  // |c − j| < 2 cleared: 0 {3}{7}, 1 {6}, 2 {7}, 3 {0}, 4 {6}, 5 {7}, 6 {1}{4},
  // 7 {0}{2}{5}: twelve isolated points.
  RecurrenceLines lines;
  CountRecurrenceLines(HandDrawnMatrix(), 2, &lines);
  EXPECT_EQ(lines.recurrences, 6);
  EXPECT_EQ(lines.admissible_pairs, 21);
  EXPECT_EQ(lines.diagonal, (std::vector<std::int64_t>{0, 2, 2, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(lines.vertical, (std::vector<std::int64_t>{0, 12, 0, 0, 0, 0, 0, 0, 0}));
  // White lines with the wider band: col 0 rows 3·7 → {4,5,6}; col 6 rows
  // 1·4 → {2,3}; col 7 rows 0·2·5 → {1}, {3,4}; the other columns hold at
  // most one recurrence per side. P(1) = 1, P(2) = 2, P(3) = 1.
  EXPECT_EQ(lines.white, (std::vector<std::int64_t>{0, 1, 2, 1, 0, 0, 0, 0, 0}));
  const RqaResult r = RqaMeasures(lines, 2, 2, 1);
  EXPECT_DOUBLE_EQ(r.det, 4.0 / 6.0);
  EXPECT_EQ(r.lam, 0.0);
  EXPECT_EQ(r.tt, 0.0);  // no vertical line of length ≥ 2: reported as 0
}

TEST(RecurrenceMatrix, BuiltMatrixEqualsPairwiseThresholdAcrossWordBoundaries) {
  // n = 150 spans three words per row and a partial 64×64 block.
  const int n = 150, w = 3;
  const double epsilon = 0.45;
  const Eigen::MatrixXd points = RandomPoints(3, n, 7);
  RqaAnalyzer analyzer;
  RecurrenceMatrix matrix;
  analyzer.BuildMatrix(points, epsilon, w, &matrix);
  int mismatches = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const bool expected = std::abs(i - j) >= w &&
                            (points.col(i) - points.col(j)).squaredNorm() <= epsilon * epsilon;
      mismatches += matrix.Get(i, j) != expected;
    }
  }
  EXPECT_EQ(mismatches, 0);
}

// Every histogram and count the same.
void ExpectSameLines(const RecurrenceLines& a, const RecurrenceLines& b) {
  EXPECT_EQ(a.recurrences, b.recurrences);
  EXPECT_EQ(a.admissible_pairs, b.admissible_pairs);
  EXPECT_EQ(a.diagonal, b.diagonal);
  EXPECT_EQ(a.vertical, b.vertical);
  EXPECT_EQ(a.white, b.white);
}

TEST(RecurrenceLines, WordParallelCountEqualsNaiveCount) {
  // A smooth curve (long lines, runs across words) plus noise (short ones).
  const int n = 300;
  Eigen::MatrixXd points(2, n);
  const Eigen::MatrixXd noise = RandomPoints(2, n, 11);
  for (int j = 0; j < n; ++j) {
    points(0, j) = std::cos(0.05 * j) + 0.05 * noise(0, j);
    points(1, j) = std::sin(0.031 * j) + 0.05 * noise(1, j);
  }
  RqaAnalyzer analyzer;
  for (int w : {1, 2, 5}) {
    RecurrenceMatrix matrix;
    analyzer.BuildMatrix(points, 0.3, w, &matrix);
    RecurrenceLines fast;
    CountRecurrenceLines(matrix, w, &fast);
    const RecurrenceLines naive = NaiveLines(matrix, w);
    SCOPED_TRACE(::testing::Message() << "w = " << w);
    ExpectSameLines(fast, naive);
    EXPECT_GT(*std::max_element(fast.vertical.begin() + 2, fast.vertical.end()), 0);
    EXPECT_GT(*std::max_element(fast.white.begin() + 64, fast.white.end()), 0);  // across words
  }
}

// The kernel levels this CPU runs (the baseline at least).
std::vector<IsaLevel> AvailableLevels() {
  std::vector<IsaLevel> levels;
  for (IsaLevel level : kIsaLevels) {
    if (RqaLevelAvailable(level)) levels.push_back(level);
  }
  return levels;
}

// A symmetric n×n matrix with each pair i < j recurrent with probability
// `density` (the diagonal set too: it must be ignored).
RecurrenceMatrix RandomSymmetricMatrix(int n, double density, std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  RecurrenceMatrix matrix(n);
  for (int i = 0; i < n; ++i) {
    for (int j = i; j < n; ++j) {
      if (i == j || Uniform(engine) < density) matrix.Set(i, j);
    }
  }
  return matrix;
}

TEST(RecurrenceLines, UpperTriangleCountEqualsFullMatrixCountOnEveryLevel) {
  // The count reads only j ≥ i + w; NaiveLines walks every column of the
  // full matrix. Sizes around the word (63, 64, 65, 130) and a single pair
  // (2); densities none, sparse, half, all (every admissible pair recurs:
  // each diagonal k one line of length n − k); windows 1, 3, 64 and one
  // larger than n (no admissible pair: every histogram empty).
  for (int n : {2, 5, 63, 64, 65, 130, 200}) {
    for (double density : {0.0, 0.05, 0.5, 1.0}) {
      const RecurrenceMatrix matrix = RandomSymmetricMatrix(n, density, 100 + n);
      for (int w : {1, 3, 64, n + 1}) {
        const RecurrenceLines naive = NaiveLines(matrix, std::min(w, n));
        for (IsaLevel level : AvailableLevels()) {
          SCOPED_TRACE(::testing::Message() << "n = " << n << ", density = " << density
                                            << ", w = " << w << ", level " << IsaLevelName(level));
          RecurrenceLines fast;
          CountRecurrenceLines(matrix, w, level, &fast);
          if (w > n) {
            // No pair outside the window: n + 1 zero bins each.
            EXPECT_EQ(fast.recurrences, 0);
            EXPECT_EQ(fast.admissible_pairs, 0);
            EXPECT_EQ(fast.diagonal, std::vector<std::int64_t>(n + 1, 0));
            EXPECT_EQ(fast.vertical, std::vector<std::int64_t>(n + 1, 0));
            EXPECT_EQ(fast.white, std::vector<std::int64_t>(n + 1, 0));
          } else {
            ExpectSameLines(fast, naive);
          }
          if (density == 1.0 && w == 1) {
            // All recurrent: diagonal k = 1 … n − 1 is one line of length n − k.
            for (int l = 1; l < n; ++l) EXPECT_EQ(fast.diagonal[l], 1) << "l = " << l;
          }
        }
      }
    }
  }
}

TEST(RecurrenceLines, RowRunsAcrossWordEdgesCountedByHand) {
  // Row 0 alone (and its mirror, column 0), w = 1, runs placed at the word
  // edges the row count handles apart: [62, 63] ends on a word's last bit
  // (64 clear), [128, 135] starts on a word's first bit (127 clear),
  // [192, 290] covers word 3 whole (no start or end in it) and ends in
  // word 4, where [293, 295] starts after it.
  const int n = 300;
  RecurrenceMatrix matrix(n);
  const int runs[][2] = {{62, 63}, {128, 135}, {192, 290}, {293, 295}};
  for (const auto& run : runs) {
    for (int j = run[0]; j <= run[1]; ++j) matrix.Set(0, j);
  }
  for (IsaLevel level : AvailableLevels()) {
    SCOPED_TRACE(::testing::Message() << "level " << IsaLevelName(level));
    RecurrenceLines lines;
    CountRecurrenceLines(matrix, 1, level, &lines);
    ExpectSameLines(lines, NaiveLines(matrix, 1));
    // 2 + 8 + 99 + 3 = 112 recurrences, each alone on its diagonal and in its column j.
    EXPECT_EQ(lines.recurrences, 112);
    EXPECT_EQ(lines.diagonal[1], 112);
    // Column 0's runs (row 0 mirrored): one line each of 2, 3, 8 and 99; the
    // 112 columns j hold one point each.
    EXPECT_EQ(lines.vertical[1], 112);
    EXPECT_EQ(lines.vertical[2], 1);
    EXPECT_EQ(lines.vertical[3], 1);
    EXPECT_EQ(lines.vertical[8], 1);
    EXPECT_EQ(lines.vertical[99], 1);
    // Its gaps between runs: 64 … 127 (64), 136 … 191 (56), 291 … 292 (2);
    // the one from the band to 62 and the one after 295 are open, not counted.
    EXPECT_EQ(lines.white[64], 1);
    EXPECT_EQ(lines.white[56], 1);
    EXPECT_EQ(lines.white[2], 1);
    std::int64_t white_lines = 0;
    for (std::int64_t count : lines.white) white_lines += count;
    EXPECT_EQ(white_lines, 3);
  }
}

TEST(RecurrenceLines, LowerTriangleAndBandAreNotRead) {
  // The same upper triangle with garbage below it and inside the band:
  // the same histograms, on every level.
  const int n = 150, w = 3;
  const RecurrenceMatrix clean = RandomSymmetricMatrix(n, 0.3, 5);
  RecurrenceMatrix dirty = clean;
  std::mt19937_64 engine(6);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < i + w && j < n; ++j) {
      if (Uniform(engine) < 0.5) dirty.Row(i)[j / 64] ^= std::uint64_t{1} << (j % 64);
    }
  }
  for (IsaLevel level : AvailableLevels()) {
    RecurrenceLines expected, lines;
    CountRecurrenceLines(clean, w, level, &expected);
    CountRecurrenceLines(dirty, w, level, &lines);
    ExpectSameLines(lines, expected);
  }
}

TEST(Rqa, ReusedAnalyzerGivesTheFreshResult) {
  // Analyze builds only the upper triangle and clears nothing: a smaller
  // analysis after a larger one (the old rows' words still there) must give
  // what a fresh analyzer gives, and matrix() the same complete symmetric
  // matrix (checked pair by pair against the distances in
  // ExpectMatrixAtSortedQuantile below).
  const Eigen::MatrixXd large = RandomPoints(6, 1000, 31);
  const Eigen::MatrixXd small = RandomPoints(6, 333, 32);
  RqaOptions options;
  options.theiler_window = 2;
  RqaAnalyzer reused;
  reused.Analyze(large, options);
  const RqaResult r = reused.Analyze(small, options);
  RqaAnalyzer fresh;
  const RqaResult expected = fresh.Analyze(small, options);
  EXPECT_EQ(r.epsilon, expected.epsilon);
  ExpectSameLines(reused.lines(), fresh.lines());
  const RecurrenceMatrix& m = reused.matrix();
  const RecurrenceMatrix& built = fresh.matrix();
  ASSERT_EQ(m.size(), 333);
  int mismatches = 0;
  for (int i = 0; i < 333; ++i) {
    for (int j = 0; j < 333; ++j) mismatches += m.Get(i, j) != built.Get(i, j);
  }
  EXPECT_EQ(mismatches, 0);
}

// The k-th smallest admissible distance by sorting all of them.
double SortedThreshold(const Eigen::MatrixXd& points, double rate, int w) {
  std::vector<double> d;
  const int n = static_cast<int>(points.cols());
  for (int i = 0; i < n; ++i) {
    for (int j = i + w; j < n; ++j) d.push_back((points.col(i) - points.col(j)).norm());
  }
  std::sort(d.begin(), d.end());
  const auto k = static_cast<std::size_t>(std::ceil(rate * static_cast<double>(d.size())));
  return d[std::max<std::size_t>(k, 1) - 1];
}

TEST(RecurrenceRateThreshold, EqualsTheSortedQuantile) {
  RqaAnalyzer analyzer;
  // n = 100: 4 851 pairs, below the bracket's 2¹⁴, selected directly;
  // n = 700 and 1000: 243 951 and 498 501 pairs, through the sampled bracket.
  // (The 16-bit radix passes run only when the bracket misses or is crowded:
  // ResolvesMassiveTies below.)
  for (int n : {100, 700, 1000}) {
    const Eigen::MatrixXd points = RandomPoints(6, n, 3 + n);
    for (double rate : {0.01, 0.05, 0.5}) {
      // The selected value and the sorted one are the same double up to the
      // last rounding of the square root: compare to 1 ulp-ish (1e-15 relative).
      EXPECT_NEAR(analyzer.RecurrenceRateThreshold(points, rate, 2),
                  SortedThreshold(points, rate, 2), 1e-15)
          << "n = " << n << ", rate = " << rate;
    }
  }
}

TEST(RecurrenceRateThreshold, ResolvesMassiveTies) {
  // Integer points of a 3×3×3 lattice repeated: only a handful of distinct
  // distances. With the bracket off, every radix bin stays crowded and the
  // selection runs through all 64 bits; with it on, the ties crowd the
  // bracket at n = 1000 (at n = 700 it still holds ε: the route says which).
  using Route = RqaAnalyzer::ThresholdRoute;
  for (int n : {700, 1000}) {
    Eigen::MatrixXd points(3, n);
    for (int j = 0; j < n; ++j) points.col(j) << j % 3, (j / 3) % 3, (j / 9) % 3;
    for (bool bracket : {true, false}) {
      RqaAnalyzer analyzer;
      analyzer.set_sampled_bracket(bracket);
      for (double rate : {0.05, 0.3}) {
        EXPECT_EQ(analyzer.RecurrenceRateThreshold(points, rate, 1),
                  SortedThreshold(points, rate, 1))
            << "n = " << n << ", rate = " << rate << ", bracket " << bracket;
        const Route want = !bracket ? Route::kRadix : n == 1000 ? Route::kCrowded : Route::kBracket;
        EXPECT_EQ(analyzer.threshold_route(), want) << "n = " << n << ", rate = " << rate;
      }
    }
  }
}

// ‖x_i − x_j‖² summed over the coordinates in order, as the analyzer does,
// so that the k-th smallest is bitwise the analyzer's ε².
double OrderedSquaredDistance(const Eigen::MatrixXd& points, int i, int j) {
  double d = 0;
  for (int c = 0; c < points.rows(); ++c) {
    const double t = points(c, j) - points(c, i);
    d += t * t;
  }
  return d;
}

// Every admissible pair of the target-rate matrix is R_ij = [d_ij² ≤ ε²] with
// ε² the k-th smallest of a full sort of every admissible d_ij², bitwise
// (ε = √ε², correctly rounded, so equal ε² give equal ε), nothing inside the
// window; on the kernel of every instruction set this CPU has.
void ExpectMatrixAtSortedQuantile(const Eigen::MatrixXd& points, double rate, int w) {
  const int n = static_cast<int>(points.cols());
  std::vector<double> d;
  for (int i = 0; i < n; ++i) {
    for (int j = i + w; j < n; ++j) d.push_back(OrderedSquaredDistance(points, i, j));
  }
  std::sort(d.begin(), d.end());
  const auto k = static_cast<std::size_t>(std::ceil(rate * static_cast<double>(d.size())));
  const double e2 = d[std::max<std::size_t>(k, 1) - 1];
  RqaOptions options;
  options.recurrence_rate = rate;
  options.theiler_window = w;
  for (IsaLevel level : AvailableLevels()) {
    RqaAnalyzer analyzer(level);
    const RqaResult r = analyzer.Analyze(points, options);
    EXPECT_EQ(r.epsilon, std::sqrt(e2)) << "level " << static_cast<int>(level);
    EXPECT_EQ(analyzer.RecurrenceRateThreshold(points, rate, w), std::sqrt(e2));
    int mismatches = 0;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        const bool expected = std::abs(i - j) >= w && OrderedSquaredDistance(points, i, j) <= e2;
        mismatches += analyzer.matrix().Get(i, j) != expected;
      }
    }
    EXPECT_EQ(mismatches, 0) << "level " << static_cast<int>(level);
  }
}

TEST(Rqa, TargetRateMatrixIsTheSortedQuantileThreshold) {
  // n = 600: 179 101 pairs, built in one pass around the sampled bracket.
  ExpectMatrixAtSortedQuantile(RandomPoints(6, 600, 23), 0.05, 2);
  // Lattice points: at n = 1000 ties crowd the bracket (at 600 it still
  // holds; ThresholdRouteNamesThePathTaken), so the radix selection and a
  // separate build take over; the matrix must be the same function of ε.
  Eigen::MatrixXd lattice(3, 1000);
  for (int j = 0; j < 1000; ++j) lattice.col(j) << j % 3, (j / 3) % 3, (j / 9) % 3;
  ExpectMatrixAtSortedQuantile(lattice, 0.05, 1);
}

TEST(Rqa, TargetRateThresholdIsTheFullSortOnRandomPoints) {
  // n = 100 (4 500 to 4 950 pairs, below the bracket's 2¹⁴: radix selection
  // alone), 333 and 1000 (not multiples of 64: partial last words; through the
  // sampled bracket); the windows of the old and the new default; the rates
  // 1/M (k = 1, the smallest distance), 5 %, 50 % and 1 (the largest).
  for (int n : {100, 333, 1000}) {
    const Eigen::MatrixXd points = RandomPoints(6, n, 40 + n);
    for (int w : {1, 5}) {
      for (double rate : {1e-9, 0.05, 0.5, 1.0}) {
        SCOPED_TRACE(::testing::Message() << "n = " << n << ", w = " << w << ", rate = " << rate);
        ExpectMatrixAtSortedQuantile(points, rate, w);
      }
    }
  }
}

TEST(Rqa, TargetRateThresholdIsTheFullSortWithTies) {
  const int n = 700;  // 244 650 pairs at w = 1: the bracket is tried first
  // Every point the same: all distances 0, so ε = 0 and every admissible pair recurs.
  ExpectMatrixAtSortedQuantile(Eigen::MatrixXd::Constant(6, n, 0.25), 0.05, 1);
  // Two clusters of coincident points: the distances are 0 and 3 only, and
  // the 5 % quantile (below the half of the pairs within a cluster) is 0.
  Eigen::MatrixXd clusters(3, n);
  for (int j = 0; j < n; ++j) clusters.col(j).setConstant(j % 2);
  ExpectMatrixAtSortedQuantile(clusters, 0.05, 1);
  ExpectMatrixAtSortedQuantile(clusters, 0.7, 1);  // above the ~50 % zeros: ε² = 3
  // Each random point three times in a row: a third of the pairs near the
  // window are exact zeros, the rest continuous — ties at 0, none above.
  const Eigen::MatrixXd random = RandomPoints(6, n / 3 + 1, 9);
  Eigen::MatrixXd repeated(6, n);
  for (int j = 0; j < n; ++j) repeated.col(j) = random.col(j / 3);
  for (double rate : {1e-4, 0.05}) ExpectMatrixAtSortedQuantile(repeated, rate, 1);
}

// How each ordinary analysis reports the way it found ε
// (RqaAnalyzer::threshold_route); a miss is MissedBracketGivesTheExactAnalysis's.
TEST(Rqa, ThresholdRouteNamesThePathTaken) {
  using Route = RqaAnalyzer::ThresholdRoute;
  RqaOptions options;  // rate 5 %, w = 5
  RqaAnalyzer analyzer;
  // n = 1000: 495 510 continuous distances, whose bracket holds ε (for all
  // but ~5e-5 of the seeds; this one, any, is among them): the one pass.
  const Eigen::MatrixXd points = RandomPoints(6, 1000, 41);
  analyzer.Analyze(points, options);
  EXPECT_EQ(analyzer.threshold_route(), Route::kBracket);
  analyzer.RecurrenceRateThreshold(points, options.recurrence_rate, options.theiler_window);
  EXPECT_EQ(analyzer.threshold_route(), Route::kBracket);
  // The bracket switched off: the same points by the radix selection alone.
  analyzer.set_sampled_bracket(false);
  analyzer.Analyze(points, options);
  EXPECT_EQ(analyzer.threshold_route(), Route::kRadix);
  analyzer.set_sampled_bracket(true);
  // n = 100: 95·96/2 = 4 560 pairs, below the bracket's 2¹⁴: no sample is drawn.
  analyzer.Analyze(RandomPoints(6, 100, 41), options);
  EXPECT_EQ(analyzer.threshold_route(), Route::kRadix);
  // The lattice of ResolvesMassiveTies at n = 1000, w = 1: its ties put more
  // pairs inside the bracket than the 2¹⁶ it keeps (at n = 600 and 700 they fit).
  Eigen::MatrixXd lattice(3, 1000);
  for (int j = 0; j < 1000; ++j) lattice.col(j) << j % 3, (j / 3) % 3, (j / 9) % 3;
  options.theiler_window = 1;
  analyzer.Analyze(lattice, options);
  EXPECT_EQ(analyzer.threshold_route(), Route::kCrowded);
  analyzer.RecurrenceRateThreshold(lattice, options.recurrence_rate, options.theiler_window);
  EXPECT_EQ(analyzer.threshold_route(), Route::kCrowded);
  options.threshold = RqaOptions::Threshold::kFixed;
  analyzer.Analyze(lattice, options);
  EXPECT_EQ(analyzer.threshold_route(), Route::kFixed);
}

// Every field of two results the same, the doubles bit for bit.
void ExpectSameBits(const RqaResult& a, const RqaResult& b) {
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_EQ(a.l_max, b.l_max);
  for (double RqaResult::*field :
       {&RqaResult::epsilon, &RqaResult::rr, &RqaResult::det, &RqaResult::l_mean, &RqaResult::entr,
        &RqaResult::lam, &RqaResult::tt, &RqaResult::rte}) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a.*field), std::bit_cast<std::uint64_t>(b.*field));
  }
}

// The same matrix, word for word.
void ExpectSameMatrix(const RecurrenceMatrix& a, const RecurrenceMatrix& b) {
  ASSERT_EQ(a.bytes(), b.bytes());
  EXPECT_EQ(std::memcmp(a.Row(0), b.Row(0), a.bytes()), 0);
}

// The sampled bracket missing ε on continuous distances — the fallback as
// it happens in the atlas, not forced by ties — gives the exact analysis:
// ε the full sort's quantile and every measure, line and matrix bit that of
// the analysis with the bracket switched off.
TEST(Rqa, MissedBracketGivesTheExactAnalysis) {
  using Route = RqaAnalyzer::ThresholdRoute;
  RqaOptions options;  // the atlas's rate 5 % and window w = 5
  // l_min = v_min = 2: random points have no lines of the defaults' 100 and
  // 10, and det, l_mean, entr, lam, tt would all be 0, comparing nothing.
  options.min_diagonal = options.min_vertical = 2;
  // n − w = 181: M = 181·182/2 = 16 471 pairs, the fewest above the
  // bracket's 2¹⁴ = 16 384, so its sample is the smallest, S = 2¹² = 4 096,
  // and an analysis the cheapest (~90 µs here, most of it in that sample).
  const int n = 181 + options.theiler_window;
  // On the circle recurrences are pairwise independent (RandomCirclePoints),
  // so the sample's count below ε² is binomial(S, q), q = 823/M (rank
  // ⌈0.05 M⌉ − 1 = 823), and the bracket, sample ranks ⌊Sq − 4σ − 1⌋ = 147
  // to ⌈Sq + 4σ + 1⌉ = 262, misses with P(X ≤ 147) + P(X ≥ 263) = 8.1e-6 +
  // 3.3e-5 = 4.1e-5 per cloud (6e-5 at the largest S): 400 000 clouds find
  // none with probability (1 − 4.1e-5)^400 000 = e^−16 ≈ 1e-7. The search
  // stops at the first miss (seed 53 344 of this sequence with the sample's
  // pairs from Philox, some 5 s; the whole limit, ~40 s, only if a change of
  // the sample moved it out).
  constexpr std::uint64_t kSeeds = 400000;
  RqaAnalyzer analyzer;
  RqaResult missed;
  std::uint64_t seed = 0;
  for (; seed < kSeeds; ++seed) {
    missed = analyzer.Analyze(RandomCirclePoints(n, seed), options);
    if (analyzer.threshold_route() != Route::kBracket) break;  // the one pass until then
  }
  ASSERT_LT(seed, kSeeds) << "the bracket held on every cloud";
  ASSERT_EQ(analyzer.threshold_route(), Route::kMissed);  // no ties to crowd it
  const Eigen::MatrixXd points = RandomCirclePoints(n, seed);
  RqaAnalyzer exact;
  exact.set_sampled_bracket(false);
  const RqaResult expected = exact.Analyze(points, options);
  EXPECT_EQ(exact.threshold_route(), Route::kRadix);
  ExpectSameBits(missed, expected);
  ExpectSameLines(analyzer.lines(), exact.lines());
  ExpectSameMatrix(analyzer.matrix(), exact.matrix());
  // The threshold alone tries the same bracket: missed too, the same ε.
  EXPECT_EQ(std::bit_cast<std::uint64_t>(analyzer.RecurrenceRateThreshold(
                points, options.recurrence_rate, options.theiler_window)),
            std::bit_cast<std::uint64_t>(missed.epsilon));
  EXPECT_EQ(analyzer.threshold_route(), Route::kMissed);
  // And ε and the matrix those of the full sort, on every kernel level.
  ExpectMatrixAtSortedQuantile(points, options.recurrence_rate, options.theiler_window);
}

// Every kernel level builds the same fixed-ε matrix, word for word, and the
// same RQA, as the baseline one.
TEST(Rqa, EveryKernelLevelGivesTheSameBits) {
  const Eigen::MatrixXd points = RandomPoints(6, 1000, 77);
  RqaAnalyzer baseline(IsaLevel::kBaseline);
  RecurrenceMatrix expected;
  baseline.BuildMatrix(points, 0.5, 3, &expected);
  const RqaResult expected_rqa = baseline.Analyze(points, RqaOptions());
  for (IsaLevel level : AvailableLevels()) {
    RqaAnalyzer analyzer(level);
    EXPECT_EQ(analyzer.kernel_level(), level);
    RecurrenceMatrix matrix;
    analyzer.BuildMatrix(points, 0.5, 3, &matrix);
    ASSERT_EQ(matrix.bytes(), expected.bytes());
    EXPECT_EQ(std::memcmp(matrix.Row(0), expected.Row(0), matrix.bytes()), 0)
        << "level " << static_cast<int>(level);
    const RqaResult r = analyzer.Analyze(points, RqaOptions());
    EXPECT_EQ(r.epsilon, expected_rqa.epsilon);
    EXPECT_EQ(analyzer.lines().diagonal, baseline.lines().diagonal);
    EXPECT_EQ(analyzer.lines().vertical, baseline.lines().vertical);
    EXPECT_EQ(analyzer.lines().white, baseline.lines().white);
  }
  // The baseline is always there, and a level the CPU lacks is refused.
  EXPECT_TRUE(RqaLevelAvailable(IsaLevel::kBaseline));
  for (IsaLevel level : {IsaLevel::kAvx2, IsaLevel::kAvx512}) {
    if (!RqaLevelAvailable(level)) {
      EXPECT_THROW(RqaAnalyzer{level}, std::invalid_argument);
    }
  }
}

// The analyses with and without the row kernel's distance bound: the same
// matrix words, histograms and measures, on every level, at the target rate
// and at a fixed ε. Returns the lane groups the bound skipped.
std::int64_t ExpectBoundChangesNothing(const Eigen::MatrixXd& points, const RqaOptions& options) {
  std::int64_t skipped = -1;
  for (IsaLevel level : AvailableLevels()) {
    SCOPED_TRACE(::testing::Message() << "level " << IsaLevelName(level));
    RqaAnalyzer bounded(level), unbounded(level);
    unbounded.set_distance_bounds(false);
    const RqaResult a = bounded.Analyze(points, options);
    const RqaResult b = unbounded.Analyze(points, options);
    EXPECT_EQ(unbounded.skipped_lane_groups(), 0);
    skipped = bounded.skipped_lane_groups();
    ExpectSameBits(a, b);
    ExpectSameLines(bounded.lines(), unbounded.lines());
    ExpectSameMatrix(bounded.matrix(), unbounded.matrix());
    RecurrenceMatrix fa, fb;
    bounded.BuildMatrix(points, a.epsilon, options.theiler_window, &fa);
    unbounded.BuildMatrix(points, a.epsilon, options.theiler_window, &fb);
    ExpectSameMatrix(fa, fb);
  }
  return skipped;
}

// A smooth quasi-periodic curve in R^6 sampled finely: consecutive points
// are close, most groups of them far from each other — where the bound skips.
Eigen::MatrixXd SmoothCurve(int n, double scale) {
  Eigen::MatrixXd points(6, n);
  const double omega[6] = {1.0, std::sqrt(2.0), std::sqrt(3.0), std::sqrt(5.0), 0.5, 0.7};
  for (int j = 0; j < n; ++j) {
    for (int c = 0; c < 6; ++c) points(c, j) = scale * std::sin(0.05 * omega[c] * j + c);
  }
  return points;
}

TEST(Rqa, DistanceBoundChangesNoBit) {
  RqaOptions options;  // the defaults: rate 5 %, w = 5
  // n = 2000 (not a multiple of 64: a partial last word and group). Lane
  // groups of the target-rate pass: Σ over 250 blocks of the words from the
  // block's first on, times 64/lanes; the bound must skip some of them, or
  // this test would not test it.
  EXPECT_GT(ExpectBoundChangesNothing(SmoothCurve(2001, 1.0), options), 1000);
  // Far from 1 in scale: with 1e90 the bound still applies (coordinates
  // below 1e100); with 1e-120 (ε² below 1e-200) and 1e120 it must step
  // aside, and the bits stay those of the full computation.
  EXPECT_GT(ExpectBoundChangesNothing(SmoothCurve(1000, 1e90), options), 0);
  EXPECT_EQ(ExpectBoundChangesNothing(SmoothCurve(1000, 1e-120), options), 0);
  EXPECT_EQ(ExpectBoundChangesNothing(SmoothCurve(1000, 1e120), options), 0);
  // A walk on the integer lattice, one unit step per sample: every squared
  // distance an integer, so many pairs lie exactly at ε² and groups right at
  // the bound's edge; the walk turns every 5 steps, so it comes back near itself.
  Eigen::MatrixXd walk(3, 1500);
  int x[3] = {0, 0, 0};
  for (int j = 0; j < 1500; ++j) {
    const int axis = (j / 5) % 3;
    x[axis] += ((j / 15) % 4 < 2) ? 1 : -1;
    walk.col(j) << x[0], x[1], x[2];
  }
  for (double rate : {0.02, 0.05, 0.2}) {
    options.recurrence_rate = rate;
    ExpectBoundChangesNothing(walk, options);
  }
  options = RqaOptions();
  options.threshold = RqaOptions::Threshold::kFixed;
  for (double epsilon : {1.0, 2.0, 3.0}) {  // ε² = 1, 4, 9: integers, ties at ε
    options.epsilon = epsilon;
    ExpectBoundChangesNothing(walk, options);
  }
}

TEST(Rqa, TargetRateIsMetWithoutTies) {
  const Eigen::MatrixXd points = RandomPoints(6, 500, 5);
  RqaOptions options;  // 5 % target
  options.theiler_window = 1;
  RqaAnalyzer analyzer;
  const RqaResult r = analyzer.Analyze(points, options);
  // Continuous random distances have no ties: exactly ⌈0.05 · 124 750⌉ = 6 238 pairs.
  EXPECT_DOUBLE_EQ(r.rr, 6238.0 / 124750.0);
}

TEST(Rqa, PeriodicSignalIsFullyDeterministic) {
  // x_i on the unit circle with period p = 20 samples. Chords: offset ≡ ±1
  // (mod 20) is 2 sin(π/20) = 0.313 < ε = 0.4 < 2 sin(2π/20) = 0.618, so the
  // recurrent offsets are k ≡ 0, ±1 (mod 20), each a whole diagonal of
  // length n − k ≥ 9 (n = 190: the largest is k = 181; k = 189 ≡ 9 is not).
  const int n = 190, period = 20;
  Eigen::MatrixXd points(2, n);
  for (int j = 0; j < n; ++j) {
    points(0, j) = std::cos(2 * std::numbers::pi * j / period);
    points(1, j) = std::sin(2 * std::numbers::pi * j / period);
  }
  RqaOptions options;
  options.threshold = RqaOptions::Threshold::kFixed;
  options.epsilon = 0.4;
  options.theiler_window = 1;
  options.min_diagonal = 2;
  RqaAnalyzer analyzer;
  const RqaResult r = analyzer.Analyze(points, options);
  std::int64_t recurrent = 0;
  for (int k = 1; k < n; ++k) {
    const int residue = k % period;
    if (residue == 0 || residue == 1 || residue == period - 1) recurrent += n - k;
  }
  EXPECT_DOUBLE_EQ(r.rr, static_cast<double>(recurrent) / (189.0 * 190.0 / 2.0));
  EXPECT_EQ(r.det, 1.0);
  EXPECT_EQ(r.l_max, n - 1);  // the whole first off-diagonal
}

TEST(Rqa, IndependentNoiseHasLittleDeterminism) {
  // Independent points uniform on the circle: a recurrence's diagonal (and
  // vertical) neighbours are recurrent independently with probability r, so a
  // recurrent point lies on a line of length ≥ 2 with probability
  // 1 − (1 − r)² = 0.0975 for r = 0.05. About 25 000 recurrences give a
  // standard error near 0.003 (pairs of points share a line, hence √2·√(pq/N));
  // the tolerance 0.015 is 5 of them.
  const Eigen::MatrixXd points = RandomCirclePoints(1000, 17);
  RqaOptions options;  // rate 0.05
  options.theiler_window = 1;
  options.min_diagonal = options.min_vertical = 2;
  RqaAnalyzer analyzer;
  const RqaResult r = analyzer.Analyze(points, options);
  const double expected = 1 - (1 - 0.05) * (1 - 0.05);
  EXPECT_NEAR(r.rr, 0.05, 1e-5);  // ⌈0.05·M⌉/M, no ties
  EXPECT_NEAR(r.det, expected, 0.015);
  EXPECT_NEAR(r.lam, expected, 0.015);
}

// The atlas's orbit (T = 100, lie_poisson4 with dt = 0.02, as the default
// sweep) with the default RQA, MLE and MEGNO.
IndicatorReport AtlasOrbit(const Body& body, const State& x0) {
  IndicatorOptions options;
  ParseIndicatorList("mle,megno,rqa", &options.indicators, nullptr);
  options.integrator.dt = 0.02;
  options.time = 100;
  IndicatorEngine engine(options);  // options.rqa: the defaults under test
  return engine.Run(body, x0);
}

TEST(Rqa, DefaultsTellAKovalevskayaOrbitFromAChaoticOne) {
  // Both on the default atlas's energy surface H = 1.5 with μ = e1. The
  // Kovalevskaya top I = (1, 1, 0.5) (the atlas point (1, 0.5)), Ω = (1.5,
  // 0.5, 1), Γ = (0, 0.6, 0.8): integrable, so regular — MLE(T = 5000) =
  // 0.0017, ⟨Y⟩ = 2.00. The body I = (1, 1.5, 0.5), Ω = (1, 1, 1), Γ = e3:
  // chaotic — MLE(5000) = 0.27, ⟨Y⟩ = 671 (both long runs: lie_poisson4,
  // dt = 0.01, `atlas orbit --time 5000`).
  const IndicatorReport regular =
      AtlasOrbit(Body{{1, 1, 0.5}, {1, 0, 0}}, MakeState({1.5, 0.5, 1}, {0, 0.6, 0.8}));
  const IndicatorReport chaotic =
      AtlasOrbit(Body{{1, 1.5, 0.5}, {1, 0, 0}}, MakeState({1, 1, 1}, {0, 0, 1}));
  ASSERT_TRUE(regular.ok() && chaotic.ok());
  // The labels hold already at T = 100: ⟨Y⟩ near 2 against ⟨Y⟩ ≈ λT/2.
  EXPECT_LT(regular.megno, 2.5);
  EXPECT_GT(chaotic.megno, 4.0);
  // The study's decision rule for the defaults (docs/rqa-study.md): chaotic
  // where rte > 3.048 nats, the cut of least balanced error on its training
  // half. Each orbit lies on its side by more than 0.5 nats, about one
  // held-out standard deviation of either class (0.62 regular, 0.66 chaotic),
  // so the pair fails if the defaults stop separating, not by noise.
  constexpr double kCut = 3.048, kMargin = 0.5;
  EXPECT_LT(regular.rqa.rte, kCut - kMargin);  // 1.50: few distinct return times
  EXPECT_GT(chaotic.rqa.rte, kCut + kMargin);  // 4.16: a broad spread of them
  // DET on lines of ≥ 100 samples (20 time units) tells them apart too:
  // the regular orbit's neighbours stay together, the chaotic one's part.
  EXPECT_GT(regular.rqa.det, chaotic.rqa.det);
}

TEST(RqaOptions, RejectsBadValues) {
  std::string error;
  RqaOptions options;
  EXPECT_TRUE(options.IsValid(&error)) << error;
  options.recurrence_rate = 0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("recurrence_rate"), std::string::npos);
  options = RqaOptions();
  options.theiler_window = 0;
  EXPECT_FALSE(options.IsValid(&error));
  options = RqaOptions();
  options.threshold = RqaOptions::Threshold::kFixed;
  options.epsilon = -1;
  EXPECT_FALSE(options.IsValid(&error));
  options = RqaOptions();
  options.min_white = 0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("min_white"), std::string::npos);
}

}  // namespace
}  // namespace atlas
