// The Poincaré section as a figure: every crossing of every orbit of a
// SectionResult (sweep/evaluation/section.h) as a dot in a plane of two of its
// coordinates — by default (φ, M₃), the azimuth φ = atan2(Γ₂, Γ₁) of Γ in
// the plane Γ₃ = 0 and its conjugate momentum M₃ = I₃Ω₃, in which the
// section of one leaf ⟨IΩ, Γ⟩ = ℓ is area-preserving: a regular orbit draws
// a closed curve, a chaotic one a cloud. Each orbit has one colour: its MLE
// or its FLI on a colour bar (viridis, limits the 2nd and 98th percentiles
// of the orbits' values, tips where some lie beyond), or a colour of its own
// (OrbitColour: distinct for every orbit, however many). Axes with ticks and labels with units,
// a title naming the body, energy and leaf. Sizes in points: 252 pt wide is
// one column (3.5 in); the dots are 1 pt across at any resolution.
//
//   atlas::SectionOptions options;  // sweep/evaluation/section.h: the Kovalevskaya top, 8 orbits
//   atlas::SectionResult section = atlas::ComputeSection(options);
//   atlas::SectionFigureOptions figure{.colour_by = atlas::SectionColouring::kMle};
//   atlas::SectionFigure f = atlas::DrawSectionFigure(font, section, figure);
//   atlas::WriteFigure("section.pdf", f.drawing);   // or .png, .svg
#ifndef ATLAS_FIGURES_SECTION_FIGURE_H_
#define ATLAS_FIGURES_SECTION_FIGURE_H_

#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "draw/drawing.h"
#include "draw/font.h"
#include "figures/colour_scale.h"
#include "sweep/evaluation/section.h"

namespace atlas {

enum class SectionColouring { kOrbit, kMle, kFli };
// "orbit", "mle", "fli".
std::string_view SectionColouringName(SectionColouring colouring);
std::optional<SectionColouring> ParseSectionColouring(std::string_view name);

struct SectionFigureOptions {
  SectionColouring colour_by = SectionColouring::kMle;
  std::string x = "phi", y = "m_3";  // SectionCoordinates() names
  double width = 252;                // points
  double dot = 1.0;                  // a crossing's dot, points across
  double title_pt = 8, label_pt = 7.5, tick_pt = 7;

  bool IsValid(std::string* error) const;
};

struct SectionFigure {
  Drawing drawing{1, 1};
  Rect plot;                                          // the data area, points
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;  // its data limits
  int marks = 0;                                      // dots drawn: one per crossing
  std::optional<ColourScale> scale;                   // kMle, kFli

  Point DataToPoint(double x, double y) const;
};

// The colour of orbit k of `orbits` under kOrbit: Tableau 10 for up to ten
// orbits; for more, `orbits` hues evenly round the OKLCh circle at two
// alternating lightnesses, so that no two orbits of a section share a colour.
Rgb OrbitColour(int k, int orbits);

// Throws RenderError for invalid options, an unknown coordinate or a
// section without crossings.
SectionFigure DrawSectionFigure(const std::shared_ptr<const Font>& font,
                                const SectionResult& section,
                                const SectionFigureOptions& options = {});

}  // namespace atlas

#endif  // ATLAS_FIGURES_SECTION_FIGURE_H_
