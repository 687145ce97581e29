// Test helper: every relabelling of the body axes as a proper rotation.
#ifndef ATLAS_TESTS_CORE_AXIS_PERMUTATIONS_H_
#define ATLAS_TESTS_CORE_AXIS_PERMUTATIONS_H_

#include <Eigen/Core>
#include <Eigen/LU>
#include <vector>

namespace atlas::testing {

// The six permutation matrices, the odd ones times −1 so that det = +1 (a
// reflection would flip the cross products of the Euler–Poisson equations).
inline std::vector<Eigen::Matrix3d> ProperAxisPermutations() {
  const int perms[6][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {1, 0, 2}, {0, 2, 1}, {2, 1, 0}};
  std::vector<Eigen::Matrix3d> out;
  for (const auto& perm : perms) {
    Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
    for (int r = 0; r < 3; ++r) m(r, perm[r]) = 1;
    out.push_back(m.determinant() < 0 ? Eigen::Matrix3d(-m) : m);
  }
  return out;
}

}  // namespace atlas::testing

#endif  // ATLAS_TESTS_CORE_AXIS_PERMUTATIONS_H_
