// The brute-force RQA, the reference of the word-parallel one: the unit tests
// check every histogram against it (tests/core/rqa_test.cc) and the benchmark
// times it as the straightforward baseline and checks its answer against it
// (bench/rqa_bench.cc). One byte per pair, a double loop for the matrix, a
// walk along every diagonal and down every column for the lines: nothing of
// the bit matrix, so nothing of its arithmetic to share a mistake with.
#ifndef ATLAS_TESTS_CORE_RQA_ORACLE_H_
#define ATLAS_TESTS_CORE_RQA_ORACLE_H_

#include <Eigen/Core>
#include <cstdint>
#include <cstdlib>
#include <utility>
#include <vector>

#include "core/rqa.h"

namespace atlas::testing {

// The recurrence matrix one byte per pair: R(i, j) = 1 where |i − j| ≥ w and
// Σ_c (x_c,i − x_c,j)² ≤ ε², the coordinates summed in order.
class ByteRecurrenceMatrix {
 public:
  ByteRecurrenceMatrix(const Eigen::MatrixXd& points, double epsilon, int w)
      : n_(static_cast<int>(points.cols())), r_(static_cast<std::size_t>(n_) * n_, 0) {
    const double e2 = epsilon * epsilon;
    for (int i = 0; i < n_; ++i) {
      for (int j = 0; j < n_; ++j) {
        if (std::abs(i - j) < w) continue;
        double d2 = 0;
        for (int c = 0; c < points.rows(); ++c) {
          d2 += (points(c, i) - points(c, j)) * (points(c, i) - points(c, j));
        }
        r_[static_cast<std::size_t>(i) * n_ + j] = d2 <= e2;
      }
    }
  }
  int size() const { return n_; }
  bool Get(int i, int j) const { return r_[static_cast<std::size_t>(i) * n_ + j] != 0; }

 private:
  int n_;
  std::vector<std::uint8_t> r_;
};

// The line histograms of a matrix (RecurrenceMatrix or ByteRecurrenceMatrix:
// anything with size() and Get(i, j)) outside the Theiler band |i − j| < w,
// by walking every diagonal and every column.
template <class Matrix>
RecurrenceLines NaiveLines(const Matrix& m, int w) {
  const int n = m.size();
  RecurrenceLines lines;
  lines.diagonal.assign(n + 1, 0);
  lines.vertical.assign(n + 1, 0);
  lines.admissible_pairs = static_cast<std::int64_t>(n - w) * (n - w + 1) / 2;
  for (int k = w; k < n; ++k) {
    int run = 0;
    for (int i = 0; i + k < n; ++i) {
      if (m.Get(i, i + k)) {
        ++run;
        ++lines.recurrences;
      } else if (run > 0) {
        ++lines.diagonal[run];
        run = 0;
      }
    }
    if (run > 0) ++lines.diagonal[run];
  }
  for (int j = 0; j < n; ++j) {
    int run = 0;
    for (int i = 0; i < n; ++i) {
      if (std::abs(i - j) >= w && m.Get(i, j)) {
        ++run;
      } else if (run > 0) {
        ++lines.vertical[run];
        run = 0;
      }
    }
    if (run > 0) ++lines.vertical[run];
  }
  // White lines: in each column, the two sides of the band [j − w + 1, j + w − 1]
  // on their own; every gap between two consecutive recurrences of a side.
  lines.white.assign(n + 1, 0);
  for (int j = 0; j < n; ++j) {
    for (const auto& [first, last] : {std::pair{0, j - w}, std::pair{j + w, n - 1}}) {
      int previous = -1;
      for (int i = first; i <= last; ++i) {
        if (!m.Get(i, j)) continue;
        if (previous >= 0 && i - previous > 1) ++lines.white[i - previous - 1];
        previous = i;
      }
    }
  }
  return lines;
}

}  // namespace atlas::testing

#endif  // ATLAS_TESTS_CORE_RQA_ORACLE_H_
