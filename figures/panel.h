// A panel of the atlas: a scalar field on the grid of inertia ratios
// (x, y) = (I2/I1, I3/I1) drawn as a heat map with everything a reader needs
// to read it — axes I₂/I₁ and I₃/I₁ with ticks, a title, a colour bar with
// its label and units, the non-physical region (x + y < 1 or |x − y| > 1,
// SPEC §2.3) washed out and hatched, cells whose samples failed in the map's
// failed colour, a legend for both, and the paper's overlays (SPEC §2.1):
// the Lagrange line x = 1, the Kovalevskaya = (2,2,1) point (1, 0.5), the
// Goryachev–Chaplygin point (1, 0.25), the spherical point (1, 1), and the
// paper's dotted lines y = 0.5 and y = 0.25, labelled for what they are
// (I₃ = I₁/2, I₃ = I₁/4). Labels are placed so that none overlaps another
// or leaves the plot; RenderPanel reports every box it drew.
//
//   atlas::ScalarField field = atlas::ScalarField::Filled(64, 48, {0.05, 3.0}, {0.05, 2.0}, NAN);
//   field.Set(3, 4, 0.12);                  // a value per cell
//   field.MarkFailed(5, 6);                 // a cell whose samples failed
//   atlas::PanelSpec spec{.title = "Maximal Lyapunov exponent, μ = (1, 0, 0)",
//                         .colourbar_label = "⟨λ⟩ (1/t)"};
//   auto gl = atlas::CreateOffscreenContext();
//   atlas::Font font;
//   atlas::RenderedPanel panel = atlas::RenderPanel(*gl, font, field, spec);
//   atlas::WritePngAtomically("mle.png", panel.image);
#ifndef ATLAS_FIGURES_PANEL_H_
#define ATLAS_FIGURES_PANEL_H_

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "draw/canvas.h"
#include "draw/colormap.h"
#include "draw/font.h"
#include "draw/image.h"
#include "draw/offscreen_context.h"

namespace atlas {

// Values on nx × ny cells whose centres span [x_min, x_max] × [y_min, y_max]
// (SPEC §4); cell (i, j) has centre (x_min + i·dx, y_min + j·dy). A NaN
// value that is not marked failed is simply not drawn.
struct ScalarField {
  int nx = 0, ny = 0;
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;
  std::vector<double> values;         // j·nx + i
  std::vector<std::uint8_t> failed;   // j·nx + i; 1 = the cell's samples failed

  static ScalarField Filled(int nx, int ny, std::pair<double, double> x,
                            std::pair<double, double> y, double value);
  double value(int i, int j) const { return values[static_cast<std::size_t>(j) * nx + i]; }
  bool is_failed(int i, int j) const { return failed[static_cast<std::size_t>(j) * nx + i] != 0; }
  void Set(int i, int j, double v) { values[static_cast<std::size_t>(j) * nx + i] = v; }
  void MarkFailed(int i, int j) { failed[static_cast<std::size_t>(j) * nx + i] = 1; }
  // Cell pitch; a single cell along an axis is given a width of 0.1.
  double dx() const { return nx > 1 ? (x_max - x_min) / (nx - 1) : 0.1; }
  double dy() const { return ny > 1 ? (y_max - y_min) / (ny - 1) : 0.1; }
  int FailedCount() const;

  bool IsValid(std::string* error) const;
};

enum class ColourScale {
  kSequential,  // viridis over [min, max]
  kDiverging,   // cool-warm over [−L, L], neutral at 0
};

struct PanelSpec {
  std::string title;            // one line over the plot
  std::string colourbar_label;  // quantity and units, e.g. "⟨λ⟩ (1/t)"
  ColourScale scale = ColourScale::kSequential;
  // Limits of the colour scale; unset: the finite data's range (diverging:
  // ±max|v|).
  std::optional<double> value_min = std::nullopt, value_max = std::nullopt;
  bool integer_values = false;  // colour-bar ticks on integers only
  // > 0: the colour scale is linear in asinh(v/asinh_scale) — linear within
  // a few asinh_scale of zero, logarithmic beyond — for signed data spanning
  // decades (the Milnor curvature grows like 1/(I2 I3) towards the axes).
  double asinh_scale = 0;
  // The legend's text for the shaded region.
  std::string nonphysical_legend = "non-physical: triangle inequality fails";
};

struct PanelOptions {
  // Pixels. At 760 px across a printed column (3.4 in, 224 dpi), 16 px ticks
  // read as 7 pt and 19 px axis labels as 8 pt.
  int width = 760, height = 600;
  int title_px = 21, label_px = 19, tick_px = 16, annotation_px = 15;
  bool shade_nonphysical = true;
  int hatch_spacing_px = 9;       // 0: wash without hatching
  bool paper_overlays = true;     // Lagrange, Kovalevskaya, G–C, spherical, dotted lines
  bool region_label = false;      // the paper's Figure 1 "generic anisotropic" label
  int samples = 4;                // multisampling

  bool IsValid(std::string* error) const;
};

// The default options with every text size scaled to a width × height panel
// (by the smaller of the two ratios to the default size, at least 8 px).
PanelOptions PanelOptionsForSize(int width, int height);

// The wash over the non-physical region: white at this opacity.
inline constexpr float kNonPhysicalWashAlpha = 0.55f;

struct PlacedText {
  std::string text;
  Rect box;
};

struct PanelLayout {
  Rect plot;        // the data area
  Rect colourbar;   // the colour ramp (empty if the field has no finite value)
  double axis_x_min = 0, axis_x_max = 0, axis_y_min = 0, axis_y_max = 0;
  double value_min = 0, value_max = 0;
  double asinh_scale = 0;          // as PanelSpec::asinh_scale
  std::vector<PlacedText> texts;   // every piece of text drawn, in drawing order
  std::vector<PlacedText> overlay_labels;  // the subset labelling overlays

  Point DataToPixel(double x, double y) const;
  // The colour-scale position t ∈ [0, 1] of a value.
  double Normalise(double value) const;
};

struct RenderedPanel {
  Image image;
  PanelLayout layout;
};

// Throws RenderError for an invalid field or options, or text that cannot be
// drawn.
RenderedPanel RenderPanel(OffscreenContext& context, const Font& font, const ScalarField& field,
                          const PanelSpec& spec, const PanelOptions& options = {});

// Draws the panel onto `canvas` (sized options.width × options.height).
PanelLayout DrawPanel(Canvas& canvas, const Font& font, const ScalarField& field,
                      const PanelSpec& spec, const PanelOptions& options);

// Panels side by side, `columns` to a row, under a title strip; every panel
// must have the size of the first.
Image ComposeGrid(OffscreenContext& context, const Font& font, const std::vector<Image>& panels,
                  int columns, const std::string& title);

// "Nice" tick values (1, 2 or 5 × 10^k apart) covering [lo, hi], about
// `target` of them; and their labels with a true minus sign.
std::vector<double> NiceTicks(double lo, double hi, int target);
std::string FormatTick(double value, double step);

}  // namespace atlas

#endif  // ATLAS_FIGURES_PANEL_H_
