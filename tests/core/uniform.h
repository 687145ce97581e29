// Test helper: uniform doubles from std::mt19937_64's 53 high bits. The
// engine is specified exactly by the standard, its distributions are not,
// so these draws are the same on every standard library.
#ifndef ATLAS_TESTS_CORE_UNIFORM_H_
#define ATLAS_TESTS_CORE_UNIFORM_H_

#include <random>

namespace atlas::testing {

// Uniform in [lo, hi); Uniform(engine) is the 53-bit draw in [0, 1) itself.
inline double Uniform(std::mt19937_64& engine, double lo = 0.0, double hi = 1.0) {
  return lo + (hi - lo) * (static_cast<double>(engine() >> 11) * 0x1p-53);
}

}  // namespace atlas::testing

#endif  // ATLAS_TESTS_CORE_UNIFORM_H_
