// Test helper: a small finished result for the atlas figure, written through
// the sweep's result writer (the same files a sweep leaves).
#ifndef ATLAS_TESTS_FIGURES_ATLAS_TEST_RESULT_H_
#define ATLAS_TESTS_FIGURES_ATLAS_TEST_RESULT_H_

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include "sweep/config/config.h"
#include "sweep/engine/sweep.h"
#include "sweep/results/result.h"

namespace atlas::testing {

namespace fs = std::filesystem;

inline fs::path FreshDirectory(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("atlas_figure_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Milnor's scalar curvature of I = (1, x, y), written out here
// independently of core/milnor.
inline double Scalar(double x, double y) {
  const double root = std::sqrt(x * y);
  const double m1 = (x + y - 1) / (2 * root), m2 = (1 + y - x) / (2 * root),
               m3 = (1 + x - y) / (2 * root);
  return 2 * (m2 * m3 + m1 * m3 + m1 * m2);
}

// The MLE the test result gives cell (i, j) of panel p: distinct per cell.
inline double Mle(int p, int i, int j) { return 0.01 * (i + 6 * j) + 0.1 * p; }

// Two panels of 6 × 4 cells on [0.5, 1.75] × [0.25, 1.0], written through
// the sweep's result writer; cell (2, 1) of panel 0 blew up, cell (4, 3) of
// panel 1 has a NaN MEGNO, and the balance layer was off (its panels must be
// left out) unless `balance`: then every cell has 4 Staude rotations, i mod 3
// of them stable, and all six default layers are drawn.
inline void WriteResult(const fs::path& dir, bool balance = false) {
  SweepConfig config;
  config.x = {0.5, 1.75};
  config.y = {0.25, 1.0};
  config.nx = 6;
  config.ny = 4;
  config.mu = {Vec3(1, 0, 0), Vec3(0, 0, 1)};
  config.balance_layer = balance;
  ResultWriter writer(dir.string(), config);
  const int balance_off = FlagBit(Col("status"), "balance_off");
  for (int p = 0; p < 2; ++p) {
    for (int j = 0; j < 4; ++j) {
      for (int i = 0; i < 6; ++i) {
        const double x = 0.5 + 0.25 * i, y = 0.25 + 0.25 * j;
        const bool blown = p == 0 && i == 2 && j == 1;
        CellResult cell(config.samples);
        cell.Set(Col("panel"), p);
        for (int k = 0; k < 3; ++k) cell.Set(Col("mu"), k, config.mu[p][k]);
        cell.Set(Col("i"), i);
        cell.Set(Col("j"), j);
        cell.Set(Col("x"), x);
        cell.Set(Col("y"), y);
        cell.Set(Col("physical"), 1);
        cell.Set(Col("regime"), 0);
        cell.Set(Col("scalar_curvature"), Scalar(x, y));
        cell.Set(Col("mle_mean"), Mle(p, i, j));
        // Its interval: ± 0.03, so it contains the chaos threshold 0.1 where
        // 0.07 ≤ Mle ≤ 0.13 (7 cells of panel 0, 4 of panel 1).
        cell.Set(Col("mle_mean_lower"), Mle(p, i, j) - 0.03);
        cell.Set(Col("mle_mean_upper"), Mle(p, i, j) + 0.03);
        cell.Set(Col("chaotic_fraction"), 0.25);
        // 1 of 4 has the Wilson interval [0.046, 0.699], which contains one
        // half; given in column i = 0 only (elsewhere missing: contains nothing).
        if (i == 0) {
          cell.Set(Col("chaotic_fraction_lower"), 0.04558726);
          cell.Set(Col("chaotic_fraction_upper"), 0.69936225);
        }
        cell.Set(Col("megno_mean"), (p == 1 && i == 4 && j == 3)
                                        ? std::numeric_limits<double>::quiet_NaN()
                                        : 2.0 + 0.1 * i);
        cell.Set(Col("rqa_rte"), 2.0);
        cell.Set(Col("n_ok"), blown ? 3 : 4);
        cell.Set(Col("n_blowup"), blown ? 1 : 0);
        cell.Set(Col("n_off_surface"), 0);
        if (balance) {
          cell.Set(Col("n_staude"), 4);
          cell.Set(Col("n_staude_stable"), i % 3);
        }
        cell.Set(Col("status"),
                 (balance ? 0 : balance_off) | (blown ? FlagBit(Col("status"), "blowup") : 0));
        writer.Append(cell);
      }
    }
  }
  writer.Commit({{"version", "test"}});
}

}  // namespace atlas::testing

#endif  // ATLAS_TESTS_FIGURES_ATLAS_TEST_RESULT_H_
