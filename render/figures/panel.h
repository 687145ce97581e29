// A panel of the atlas: a scalar field on the grid of inertia ratios
// (x, y) = (I2/I1, I3/I1) drawn as a heat map (an embedded image, one pixel
// per cell) with everything a reader needs to read it — axes I₂/I₁ and I₃/I₁
// with ticks, a title, a horizontal colour bar with its label and the source
// of its limits (figures/colour_scale.h), the non-physical region (x + y < 1
// or |x − y| > 1, where no rigid body lives) hatched on a neutral grey that
// hides whatever its cells hold, cells whose samples failed in the map's
// failed colour, the overlays it is given (integrable loci: points as
// markers, lines as one line of alternating dark and light dashes, each
// named in the legend), dotted guide lines under the markers with direct
// labels, and a legend of only what occurs.
// Sizes are in points: a panel 168 pt wide is one of three columns of a
// 7-inch figure, and its tick labels are 7 pt at any output resolution.
// Text is never shrunk to fit: a title too long for one line takes two at
// its size, a colour-bar label or legend entry as many as it needs, each
// line measured against its box; a panel too narrow for that is refused
// (PanelTooNarrow). Labels are placed so that none overlaps another or
// leaves the panel; the layout reports every box it drew and every overlay
// it drew.
//
//   const double kMissing = std::nan("");
//   atlas::ScalarField field =
//       atlas::ScalarField::Filled(64, 48, {0.05, 3.0}, {0.05, 2.0}, kMissing);
//   field.Set(3, 4, 0.12);                  // a value per cell
//   field.MarkFailed(5, 6);                 // a cell whose samples failed
//   atlas::PanelSpec spec;
//   spec.title = "Largest Lyapunov exponent";
//   spec.colourbar_label = "⟨λ⟩ (t₀⁻¹)";
//   auto font = std::make_shared<const atlas::Font>();
//   atlas::PanelFigure panel = atlas::DrawPanel(font, field, spec);
//   atlas::WriteFigure("mle.pdf", panel.drawing);
#ifndef ATLAS_FIGURES_PANEL_H_
#define ATLAS_FIGURES_PANEL_H_

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "draw/drawing.h"
#include "draw/font.h"
#include "draw/render_error.h"
#include "figures/colour_scale.h"

namespace atlas {

// Values on nx × ny cells whose centres span [x_min, x_max] × [y_min, y_max];
// cell (i, j) has centre (x_min + i·dx, y_min + j·dy). A NaN value that is
// not marked failed is simply not drawn.
struct ScalarField {
  int nx = 0, ny = 0;
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;
  std::vector<double> values;        // j·nx + i
  std::vector<std::uint8_t> failed;  // j·nx + i; 1 = the cell's value is not to be trusted
  // What a marked cell means, as the legend says it: a failure of the
  // samples, or (a count of stable rotations) a lower bound.
  std::string failed_label = "failed cells";
  // A value the colour bar marks (the chaos threshold of the MLE, one half of
  // a fraction), as a number ("0.1") and by name ("the chaos threshold 0.1"),
  // and the cells whose 95 % interval contains it (j·nx + i; empty: none):
  // their colour could lie on either side of the mark, so they are hatched.
  std::optional<double> threshold;
  std::string threshold_text, threshold_label;
  std::vector<std::uint8_t> straddles;
  // Cells whose value rests on a slice of the energy axis where a sample
  // blew up (j·nx + i; empty: none): hatched in a hatch of their own, failed
  // cells too, and named in the legend by `blowup_label`.
  std::vector<std::uint8_t> blowups;
  std::string blowup_label = "rests on a slice where a sample blew up";

  static ScalarField Filled(int nx, int ny, std::pair<double, double> x,
                            std::pair<double, double> y, double value);
  double value(int i, int j) const { return values[static_cast<std::size_t>(j) * nx + i]; }
  bool is_failed(int i, int j) const { return failed[static_cast<std::size_t>(j) * nx + i] != 0; }
  void Set(int i, int j, double v) { values[static_cast<std::size_t>(j) * nx + i] = v; }
  void MarkFailed(int i, int j) { failed[static_cast<std::size_t>(j) * nx + i] = 1; }
  bool straddles_threshold(int i, int j) const {
    return !straddles.empty() && straddles[static_cast<std::size_t>(j) * nx + i] != 0;
  }
  // Where x + y ≥ 1 and |x − y| ≤ 1 (a rigid body lives).
  bool is_physical(int i, int j) const;
  // A straddling cell that is drawn hatched: physical, finite and not failed.
  bool IsHatched(int i, int j) const;
  int StraddlingCount() const;  // of the hatched cells
  // A cell drawn with the blow-up hatch: marked in `blowups` and physical.
  bool IsBlowupHatched(int i, int j) const;
  int BlowupCount() const;
  // Cell pitch; a single cell along an axis is given a width of 0.1.
  double dx() const { return nx > 1 ? (x_max - x_min) / (nx - 1) : 0.1; }
  double dy() const { return ny > 1 ? (y_max - y_min) / (ny - 1) : 0.1; }
  double x(int i) const { return x_min + i * dx(); }
  double y(int j) const { return y_min + j * dy(); }
  int FailedCount() const;
  // The finite values of the cells where x + y ≥ 1 and |x − y| ≤ 1.
  std::vector<double> PhysicalValues() const;

  bool IsValid(std::string* error) const;
};

// A set of the (x, y) plane to mark: a point, the line a·x + b·y = c, or the
// whole plane. `name` is the machine name ("kovalevskaya"), `label` the
// legend's text; overlays of one name share a marker.
struct PlaneOverlay {
  enum class Kind { kPoint, kLine, kPlane };
  std::string name, label;
  Kind kind = Kind::kPoint;
  double x = 0, y = 0;         // kPoint
  double a = 0, b = 0, c = 0;  // kLine
};

// A horizontal line y = const that is not an overlay (the paper's dotted
// lines of Figure 1), with a direct label.
struct GuideLine {
  double y = 0;
  std::string label;
};

struct PanelSpec {
  std::string title;            // over the plot, in one line or two
  std::string colourbar_label;  // quantity and units, e.g. "⟨λ⟩ (t₀⁻¹)"
  ColourScaleSpec scale{};
  // The legend's text for the shaded region.
  std::string nonphysical_legend = "non-physical: triangle inequality fails";
  std::vector<PlaneOverlay> overlays{};
  std::vector<GuideLine> guides{};
  // A region's name written into the plot at (x, y) of the data, if set.
  std::string region_label{};
  double region_x = 0, region_y = 0;
};

struct PanelOptions {
  double width = 168;  // points; 168 pt = a third of 7 in
  double title_pt = 8, label_pt = 7.5, tick_pt = 7, annotation_pt = 7;
  bool shade_nonphysical = true;
  double hatch_spacing = 2.6;  // points between hatch lines; 0: the grey only
  bool legend = true;          // the panel's own legend (a composed figure may draw one for all)
  // The lines the title's room holds at least (1 or 2): a composed figure
  // gives every panel of a row its longest title's, so their plots line up.
  int title_lines = 1;

  bool IsValid(std::string* error) const;
};

// Text that does not fit the width it is given (a panel's, a legend's): a
// RenderError, so that a composed figure can look for the width that fits.
class PanelTooNarrow : public RenderError {
 public:
  using RenderError::RenderError;
};

// The title's lines in a panel of `options.width`: one, or two at the same
// size. Throws PanelTooNarrow if two do not hold it.
std::vector<std::string> PanelTitleLines(const Font& font, const std::string& title,
                                         const PanelOptions& options);

// A length in points as a reader writes it: "118.4 pt", "3.3 in" (at most
// two decimals, no trailing zeros).
std::string FormatPoints(double pt);
std::string FormatInches(double pt);

struct PlacedText {
  std::string text;
  Rect box;
  double size = 0;  // points
};

// An overlay as drawn: a point at `a`, or the segment a–b of a line inside
// the plot (data coordinates).
struct DrawnOverlay {
  PlaneOverlay overlay;
  double ax = 0, ay = 0, bx = 0, by = 0;
};

// One entry of a legend: a swatch (a colour, hatched or not), a marker of an
// overlay's name, or a dashed line.
struct LegendEntry {
  // kIntervalHatch: the hatch of the cells whose interval spans the threshold;
  // kBlowupHatch: that of the cells resting on a slice where a sample blew up.
  enum class Kind { kSwatch, kHatchedSwatch, kMarker, kLine, kIntervalHatch, kBlowupHatch };
  Kind kind = Kind::kSwatch;
  std::string label;
  Colour colour;
  std::string marker;  // kMarker, kLine: the overlay name that picks the symbol
  friend bool operator==(const LegendEntry& a, const LegendEntry& b) { return a.label == b.label; }
};

struct PanelLayout {
  double width = 0, height = 0;  // points
  Rect plot;                     // the data area
  Rect colourbar;                // the colour ramp (empty if the field has no finite value)
  double axis_x_min = 0, axis_x_max = 0, axis_y_min = 0, axis_y_max = 0;
  ColourScale scale;
  std::vector<PlacedText> texts;           // every piece of text drawn, in drawing order
  std::vector<PlacedText> overlay_labels;  // the subset labelling guides and regions
  std::vector<DrawnOverlay> overlays;      // the overlays inside the plot, as drawn
  std::vector<LegendEntry> legend;         // what occurs in this panel
  int failed_cells = 0;
  std::string failed_label;  // the field's: what the failed colour means here
  int straddling_cells = 0;  // hatched: their interval spans the threshold
  // What the hatch means, without the count: in full (a composed figure's
  // legend) and as the panel's own legend says it, in a third of 7 in.
  std::string straddling_label, straddling_short_label;
  int blowup_cells = 0;       // drawn with the blow-up hatch
  std::string blowup_label;   // the field's: what that hatch means
  float threshold_mark = -1;  // x of the threshold's mark on the colour bar; −1: none
  bool nonphysical_visible = false;

  Point DataToPoint(double x, double y) const;
};

struct PanelFigure {
  Drawing drawing{1, 1};
  PanelLayout layout;
};

// Throws RenderError for an invalid field or options, PanelTooNarrow for a
// panel too narrow for its text.
PanelFigure DrawPanel(const std::shared_ptr<const Font>& font, const ScalarField& field,
                      const PanelSpec& spec, const PanelOptions& options = {});

// The legend's height when its entries flow left to right and wrap within
// `width` (an entry too long for a row on its own breaks into lines);
// DrawLegend draws them so into `area` and returns the text boxes. Both
// throw PanelTooNarrow if a word of an entry is wider than the legend.
double LegendHeight(const Font& font, const std::vector<LegendEntry>& entries, double width,
                    double size);
std::vector<PlacedText> DrawLegend(Drawing& drawing, const std::shared_ptr<const Font>& font,
                                   const std::vector<LegendEntry>& entries, const Rect& area,
                                   double size);

// A horizontal colour bar: `scale` as a ramp (continuous, with pointed tips
// where values lie beyond its limits) or as blocks, one per level, in `bar`;
// ticks under it with labels at `tick_pt`, thinned where they would touch.
// Returns the labels drawn. The caller writes the bar's own label.
std::vector<PlacedText> DrawColourBar(Drawing& drawing, const std::shared_ptr<const Font>& font,
                                      const ColourScale& scale, const Rect& bar, double tick_pt);

// The symbol of an overlay name: spherical ○, kovalevskaya ◆, goryachev_chaplygin ■,
// others ▲; drawn centred on `at`, `size` points across, white-rimmed.
void DrawMarker(Drawing& drawing, const std::string& name, Point at, float size);
// The box of what DrawMarker draws, its white rim included. A panel draws a
// marker whose box would cross the frame moved in just far enough to lie
// whole inside the plot: the frame never cuts a marker, and the axes, the
// heat map and their scale stay exactly the data's.
Rect MarkerBox(const std::string& name, Point at, float size);

// "Nice" tick values (1, 2 or 5 × 10^k apart) covering [lo, hi], about
// `target` of them; and their labels with a true minus sign (U+2212).
std::vector<double> NiceTicks(double lo, double hi, int target);
std::string FormatTick(double value, double step);
// `number` as printed, with a leading '-' made the true minus sign U+2212.
std::string WithTrueMinus(std::string number);

// Ticks for an axis whose values may be tiny or huge: where the largest
// tick is below 10⁻³ or from 10⁴ up, the labels are the values over 10ⁿ and
// `factor` says so ("×10⁻¹⁵", for the axis label); else `factor` is empty.
struct AxisTicks {
  std::vector<double> values;
  std::vector<std::string> labels;
  std::string factor;
};
AxisTicks MakeAxisTicks(double lo, double hi, int target);

// The width of the widest of `labels` at `size` points (0 for none): what
// an axis's tick labels need beside the plot.
float WidestLabel(const Font& font, const std::vector<std::string>& labels, double size);

}  // namespace atlas

#endif  // ATLAS_FIGURES_PANEL_H_
