// The names the usage examples of figures/'s headers use without declaring
// them (tools/header-examples): those of draw/'s, the font, a result's values.
#ifndef ATLAS_TESTS_EXAMPLES_FIGURES_GIVENS_H_
#define ATLAS_TESTS_EXAMPLES_FIGURES_GIVENS_H_

#include <cmath>
#include <memory>
#include <vector>

#include "draw/figure_file.h"  // WriteFigure, which most examples end with
#include "draw/font.h"
#include "sweep/evaluation/section.h"  // SectionOptions, of section_figure.h's example
#include "tests/examples/draw_givens.h"

namespace atlas_examples {

inline const std::shared_ptr<const atlas::Font> font = std::make_shared<const atlas::Font>();
inline const std::vector<double> physical_values{0, 0.25, 0.5, 1};

}  // namespace atlas_examples

#endif  // ATLAS_TESTS_EXAMPLES_FIGURES_GIVENS_H_
