#include "core/milnor.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>

namespace atlas {

MilnorCurvature ComputeMilnorCurvature(const Vec3& I) {
  MilnorCurvature k;
  const double volume = std::sqrt(I[0] * I[1] * I[2]);
  k.lambda = I / volume;
  // m_i = (I_j + I_k − I_i) / (2√(I1I2I3)), written from the moments so that
  // m_i is exactly 0 on the boundary I_i = I_j + I_k.
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, l = (i + 2) % 3;
    k.m[i] = (I[j] + I[l] - I[i]) / (2 * volume);
  }
  k.ricci = Vec3(2 * k.m[1] * k.m[2], 2 * k.m[0] * k.m[2], 2 * k.m[0] * k.m[1]);
  k.scalar = k.ricci.sum();
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, l = (i + 2) % 3;
    k.sectional[i] = (k.ricci[j] + k.ricci[l] - k.ricci[i]) / 2;
  }
  // The signature lists the signs in descending order: (+,+,+), (+,0,0), (+,-,-).
  const double scale = k.ricci.cwiseAbs().maxCoeff();
  std::array<int, 3> signs;
  for (int i = 0; i < 3; ++i) {
    const double r = k.ricci[i];
    signs[i] = std::abs(r) <= 1e-12 * scale ? 0 : (r > 0 ? 1 : -1);
  }
  std::sort(signs.begin(), signs.end(), std::greater<>());
  // Built in a fixed buffer: GCC 12 warns falsely (-Wrestrict) on appends.
  char text[] = "(?,?,?)";
  for (int i = 0; i < 3; ++i) text[1 + 2 * i] = signs[i] == 0 ? '0' : (signs[i] > 0 ? '+' : '-');
  k.signature = text;
  return k;
}

}  // namespace atlas
