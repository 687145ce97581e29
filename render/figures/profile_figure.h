// A profile in energy as a figure (sweep/evaluation/profile.h): three plots
// stacked over one axis of the energy h, top to bottom —
//   - the chaotic fraction f(h), a line through a marker per energy, over
//     its 95 % Wilson band; the threshold analysis.onset_fraction f₀ as a
//     dashed line and the onset h_c as a vertical line labelled h_c;
//   - ⟨MLE⟩(h), markers with their 95 % bootstrap intervals as error bars,
//     and the chaos threshold (integration's λ above which a sample is
//     chaotic) dotted;
//   - the Staude rotations: all of them as filled markers joined by steps,
//     the stable ones as open markers.
// An energy without ok samples (or a count the balance layer left out) has
// no marker and breaks the line. Sizes in points: 252 pt wide is one column.
//
//   atlas::ProfileOptions options;  // sweep/evaluation/profile.h: the Kovalevskaya top
//   atlas::ProfileResult profile = atlas::ComputeProfile(options);
//   atlas::ProfileFigure f = atlas::DrawProfileFigure(font, profile);
//   atlas::WriteFigure("profile.pdf", f.drawing);   // or .png, .svg
#ifndef ATLAS_FIGURES_PROFILE_FIGURE_H_
#define ATLAS_FIGURES_PROFILE_FIGURE_H_

#include <array>
#include <memory>
#include <optional>
#include <string>

#include "draw/drawing.h"
#include "draw/font.h"
#include "sweep/evaluation/profile.h"

namespace atlas {

struct ProfileFigureOptions {
  double width = 252;   // points
  double marker = 2.5;  // a marker's diameter, points
  double title_pt = 8, label_pt = 7.5, tick_pt = 7;

  bool IsValid(std::string* error) const;
};

struct ProfileFigure {
  enum Plot { kFraction = 0, kMle = 1, kStaude = 2 };
  Drawing drawing{1, 1};
  std::array<Rect, 3> plots;               // the data areas, top to bottom, points
  double x_min = 0, x_max = 0;             // the shared energy axis
  std::array<double, 3> y_min{}, y_max{};  // each plot's data limits
  std::array<int, 3> markers{};            // markers drawn per plot (Staude: both counts)
  std::array<int, 3> intervals{};          // band segments (f) or error bars (MLE)
  std::optional<float> onset_x;            // x of the h_c line; none when never
  float threshold_y = 0;                   // y of the f₀ line in the fraction plot

  Point DataToPoint(Plot plot, double h, double value) const;
};

// Throws RenderError for invalid options, no font, or a profile without a
// chaotic fraction at any energy (the indicators off, or no ok sample).
ProfileFigure DrawProfileFigure(const std::shared_ptr<const Font>& font,
                                const ProfileResult& profile,
                                const ProfileFigureOptions& options = {});

}  // namespace atlas

#endif  // ATLAS_FIGURES_PROFILE_FIGURE_H_
