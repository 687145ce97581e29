// The control chart: for each manoeuvre of the GCCT benchmark (one column
// per δ) and each method (one line per method), the torque |u(t)|, the
// kinetic energy's change T_kin(t) − T_kin(0) and the balance residual
// |K_geo(Ω) + K_ext(Γ)| against time t; every plot with its axis labels, the
// methods in one legend. Sizes in points (7 in wide by default).
//
//   std::vector<atlas::ControlChartCase> cases;   // from the benchmark's runs (`atlas control`)
//   atlas::Drawing chart = atlas::DrawControlChart(font, cases);
//   atlas::WriteFigure("control.pdf", chart);
#ifndef ATLAS_FIGURES_CONTROL_CHART_H_
#define ATLAS_FIGURES_CONTROL_CHART_H_

#include <memory>
#include <string>
#include <vector>

#include "core/control.h"
#include "draw/drawing.h"
#include "draw/font.h"

namespace atlas {

struct ControlChartMethod {
  std::string name;  // "gcct", "optimal", "baseline"
  ControlRun run;    // on the manoeuvre's evaluation grid
};

struct ControlChartCase {
  ControlManoeuvre manoeuvre;
  std::vector<ControlChartMethod> methods;  // the same names in every case
};

// Throws RenderError for no cases, or cases with differing methods.
Drawing DrawControlChart(const std::shared_ptr<const Font>& font,
                         const std::vector<ControlChartCase>& cases, double width_pt = 504);

}  // namespace atlas

#endif  // ATLAS_FIGURES_CONTROL_CHART_H_
