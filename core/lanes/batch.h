// The batched kernel: W orbits of one body advanced by the Lie–Poisson
// splitting in SIMD lockstep, structure of arrays, with their tangent
// vectors. The substeps (core/splitting_kernel.h) are written once,
// templated on the lane type, for the scalar integrator and the batch; the
// batch's indicator run (core/orbit_lanes.h) repeats the scalar engine's
// arithmetic (core/indicators/indicators.cc) operation for operation. This binary holds
// one copy per instruction-set level — the x86-64 baseline (SSE2), AVX2 and
// AVX-512 — picking the best the CPU runs. Every level uses the same IEEE
// operations in the same order (no FMA contraction, correctly rounded √, the
// C library's sine and cosine lane by lane, the project's own logarithm:
// core/lane_math.h), so
// an orbit's result is bitwise the same whether it was integrated alone (the
// scalar path, `atlas orbit`) or in a batch (`atlas run`), whatever the
// batch width, its position in the batch and the level.
//
//   std::vector<atlas::Orbit> orbits(16, atlas::Orbit(x0, /*num_tangents=*/1));
//   atlas::AdvanceBatch(body, /*order=*/4, /*dt=*/0.01, orbits, 100.0);
//   // each == MakeIntegrator({"lie_poisson4", 0.01})->Advance(body, orbit, 100.0), bit for bit
//
// The indicator engine's batch is IndicatorEngine::RunBatch (core/indicators.h).
// ATLAS_BATCH in the environment chooses: unset or "auto" = batches at the
// best level, "off" = every orbit by the scalar engine, or a level name to
// force it ("baseline", "avx2", "avx512"); results are the same bytes.
#ifndef ATLAS_CORE_BATCH_H_
#define ATLAS_CORE_BATCH_H_

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/integrator.h"
#include "core/isa_level.h"
#include "core/model.h"

namespace atlas {

// Whether this binary holds the level's batched kernel (core/isa_level.h)
// and this CPU runs it.
bool IsaLevelAvailable(IsaLevel level);

// The available levels, lowest first (the baseline is always there).
std::vector<IsaLevel> AvailableIsaLevels();

// The highest available level.
IsaLevel BestIsaLevel();

// Orbits per group at a level (the batch is cut into groups of this many;
// a last, partial group masks its empty lanes).
int BatchLanes(IsaLevel level);

struct BatchOptions {
  bool enabled = true;            // false: the scalar engine, one orbit at a time
  std::optional<IsaLevel> level;  // none: BestIsaLevel()

  IsaLevel ResolvedLevel() const { return level ? *level : BestIsaLevel(); }

  // From ATLAS_BATCH (see above). False, with a one-line reason, for an
  // unknown value or a level this CPU does not run.
  static bool FromEnvironment(BatchOptions* options, std::string* error);
};

// An orbit's energy error along an Advance: max over its steps of
// |H(x_n) − H(x_0)| (model.h's Energy), and whether every H(x_n) was finite.
struct EnergyDrift {
  double max = 0.0;
  bool finite = true;
};

// Advances orbits of one body by `span` with lie_poisson<order> at step dt,
// each bitwise as the scalar integrator's Advance(body, orbit, span) would
// (no attitude; each orbit's tangents: 0 or 1 column, all alike). With
// `drifts` (one per orbit) it also watches each orbit's energy after every
// step, bitwise as an observer of Energy(body, o.x) passed to that Advance.
void AdvanceBatch(const Body& body, int order, double dt, std::span<Orbit> orbits, double span,
                  IsaLevel level = BestIsaLevel(), std::span<EnergyDrift> drifts = {});

}  // namespace atlas

#endif  // ATLAS_CORE_BATCH_H_
