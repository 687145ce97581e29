// The control chart: for each manoeuvre of the GCCT benchmark (one column
// per δ) and each method (one line per method), the torque |u(t)|, the
// kinetic energy's change T_kin(t) − T_kin(0) and the balance residual
// |K_geo(Ω) + K_ext(Γ)| against time t.
//
//   std::vector<atlas::ControlChartCase> cases = ...;   // from the benchmark's runs
//   atlas::WriteControlChart("control.png", cases, {{"Software", "atlas 0.1.0"}});
#ifndef ATLAS_FIGURES_CONTROL_CHART_H_
#define ATLAS_FIGURES_CONTROL_CHART_H_

#include <filesystem>
#include <string>
#include <vector>

#include "core/control.h"
#include "draw/png_io.h"

namespace atlas {

struct ControlChartMethod {
  std::string name;  // "gcct", "optimal", "baseline"
  ControlRun run;    // on the manoeuvre's evaluation grid
};

struct ControlChartCase {
  ControlManoeuvre manoeuvre;
  std::vector<ControlChartMethod> methods;  // the same names in every case
};

// Throws RenderError for no cases, cases with differing methods, or a file
// that cannot be written (atomically).
void WriteControlChart(const std::filesystem::path& path,
                       const std::vector<ControlChartCase>& cases,
                       const std::vector<PngText>& metadata = {});

}  // namespace atlas

#endif  // ATLAS_FIGURES_CONTROL_CHART_H_
