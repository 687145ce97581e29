// The names the usage examples of core/'s headers use without declaring them
// (tools/header-examples compiles each example as a function of its own, in
// this namespace): a body, a state on it, an integrator, its orbit, a report,
// the splitting's plan.
#ifndef ATLAS_TESTS_EXAMPLES_CORE_GIVENS_H_
#define ATLAS_TESTS_EXAMPLES_CORE_GIVENS_H_

#include <memory>

#include "core/indicators.h"
#include "core/integrator.h"
#include "core/lie_poisson.h"
#include "core/model.h"

namespace atlas_examples {

inline const atlas::Body body{{2, 2, 1}, {1, 0, 0}};
inline const atlas::State x0 = atlas::MakeState({0.1, 0.2, 0.3}, {0, 0, -1});
inline const atlas::State x = x0;
inline std::unique_ptr<atlas::Integrator> integrator = atlas::MakeIntegrator({}, nullptr);
inline atlas::Orbit orbit(x0, /*num_tangents=*/1);
inline const atlas::IndicatorReport report;
inline const atlas::splitting::SplitPlan plan = atlas::SplitPlanFor(body, 4);

}  // namespace atlas_examples

#endif  // ATLAS_TESTS_EXAMPLES_CORE_GIVENS_H_
