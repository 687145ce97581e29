// The balanced states of a body and the truth about each, as a library call:
// what `atlas balance` prints. The stationary states come first — every
// Staude rotation at the energy h (core/staude.h, the complete count along
// the cone) or, without an energy, the equilibria Ω = 0, Γ = ±μ/|μ| — then
// the states of the seeded multi-start solve of the balance (core/balance.h)
// that are not among them, each classified (staude, equilibrium or
// instantaneous), its drift measured by integration and, where stationary,
// its stability on the symplectic leaf. Optionally the whole Staude family
// continued along the cone, with its changes of stability. The result is a
// summary in the manner of Ceres' Solver::Summary.
//
//   atlas::Body body{{2, 2, 1}, {1, 0, 0}};
//   atlas::BalanceAnalysisOptions options;  // 32 starts, drift over t ≤ 10 (dopri5)
//   options.energy = 1.5;
//   atlas::BalanceAnalysis balance = atlas::AnalyseBalance(body, options);
//   std::puts(balance.BriefReport().c_str());
//   for (const atlas::BalancedSolution& s : balance.solutions) {
//     if (s.spectrum) std::puts(atlas::SolutionKindName(s.kind).data());
//   }
#ifndef ATLAS_CORE_BALANCE_ANALYSIS_H_
#define ATLAS_CORE_BALANCE_ANALYSIS_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/balance.h"
#include "core/integrator.h"
#include "core/staude.h"

namespace atlas {

struct BalanceAnalysisOptions {
  std::optional<double> energy;  // if set: every Staude rotation at H = h, and H = h on the solve
  int starts = 32;               // seeded Ceres starts of the balance, ≥ 1
  std::uint64_t seed = 1;        // of the starts (and the Staude cross-check)
  double drift_time = 10.0;      // integrate t ∈ [0, drift_time] for the drift, ≥ 0
  IntegratorOptions integrator = {.name = "dopri5"};  // of the drift
  bool family = false;  // also continue the whole Staude family (FamilyOptions())

  bool IsValid(std::string* error) const;
};

struct BalanceAnalysis {
  Body body;
  BalanceAnalysisOptions options;
  // Distinct solutions: the stationary states first, then the multi-start's
  // others, in the order found.
  std::vector<BalancedSolution> solutions;
  std::optional<StaudeSearch> staude_search;  // with an energy
  int starts = 0;                             // of the multi-start
  int converged = 0;                          // starts that reached a balanced state
  std::optional<StaudeFamily> family;         // with options.family

  // One line: the body, how many solutions of each kind, how many stable.
  std::string BriefReport() const;
  // The report of `atlas balance`: the searches, then a line per solution
  // (kind, stability, spectrum, drift, residual, energy, Ω, Γ), then the
  // family's changes of stability.
  std::string FullReport() const;
  // The object of `atlas balance --json` (indented by 2), without the path
  // of a family CSV (the caller writes the family and says where).
  std::string ToJson() const;
};

// Throws std::invalid_argument (with the reason) for an invalid body or options.
BalanceAnalysis AnalyseBalance(const Body& body, const BalanceAnalysisOptions& options);

}  // namespace atlas

#endif  // ATLAS_CORE_BALANCE_ANALYSIS_H_
