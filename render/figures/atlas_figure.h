// The atlas figure from a finished result: reads it through the verified
// typed reader (sweep/results/result.h: LoadResult, which refuses a result whose
// rows do not match its manifest) and DIR/config.toml's [render] settings,
// and draws one panel per layer and per μ panel (one for all of them where
// the layer's schema row is the same for every μ: the Milnor curvature, the
// triangle inequality; titled without μ, with the loci common to every μ,
// as DIR/panels/<layer>_<first panel>) — by default the maximal
// Lyapunov exponent, chaotic fraction, MEGNO, RQA recurrence-time entropy,
// stable Staude rotations and the Milnor scalar curvature (DefaultLayers),
// and any drawable column of the result schema (DrawableLayers in
// sweep/config/result_schema.h: every per-cell number) on request, with the title,
// colour-bar label, unit and colour rule of its schema row — each with the
// integrable loci of its (I1, μ) from core/integrable_cases.h and nothing
// else, as DIR/panels/<layer>_<panel>.<format> and all of them in one figure
// DIR/atlas.<format> (PNG, PDF, SVG from the same drawing; its subtitle
// states the energy, time, ensemble and integrator: AtlasSubtitle), listed in
// DIR/figures.json, which replaces the previous render's list: what that one
// wrote and this one did not is removed, unless it was changed since
// (figures/figure_list.h). Nothing is recomputed.
//
// The status flags say which layer groups were not computed (their panels
// are left out; an opt-in layer's, GALI's, where the result does not hold
// its columns); a blow-up or samples off the energy surface mark the cell
// failed in the indicator layers and the opt-in ones, and a row's own flag (ColumnPlot::failed_by:
// Staude rotations of undecided stability in n_staude_stable, where the count is only a lower
// bound) in its layer, drawn in the failed colour. A non-finite value in a
// computed layer is a failure too.
//
//   atlas::AtlasFigureOptions options;        // 7 in wide, 300 dpi, PNG + PDF + SVG
//   options.metadata = {{"Software", "atlas 0.1.0"}};
//   atlas::AtlasRenderSummary summary = atlas::RenderAtlasDirectory("out/atlas", options);
#ifndef ATLAS_FIGURES_ATLAS_FIGURE_H_
#define ATLAS_FIGURES_ATLAS_FIGURE_H_

#include <array>
#include <filesystem>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/model.h"
#include "draw/drawing.h"
#include "draw/figure_file.h"
#include "draw/png_io.h"
#include "figures/figure_list.h"
#include "figures/panel.h"
#include "sweep/config/config.h"
#include "sweep/results/result.h"

namespace atlas {

struct AtlasPanelData {
  int panel = 0;
  Vec3 mu = Vec3::Zero();
  std::map<std::string, ScalarField, std::less<>> layers;  // by column; computed layers only
};

// The panels of a loaded result: one field per computed layer.
std::vector<AtlasPanelData> AtlasPanels(const ResultTable& result);

// LoadResult(dir) and AtlasPanels; throws RenderError with the reader's
// reason (a missing, altered or foreign result names the file).
std::vector<AtlasPanelData> ReadAtlasResult(const std::filesystem::path& dir);

// How the figure is drawn: the [render] table of the config.
struct AtlasFigureOptions {
  double width_pt = 504;            // the whole figure: 7 in
  double dpi = 300;                 // PNG
  int columns = 3;                  // panels per row
  std::vector<std::string> layers;  // drawable columns, in order; empty: DefaultLayers()
  std::vector<FigureFormat> formats{FigureFormat::kPng, FigureFormat::kPdf, FigureFormat::kSvg};
  std::array<double, 2> percentiles{2, 98};
  std::map<std::string, std::pair<double, double>> limits;  // by column
  std::map<std::string, std::string> colormaps;             // by column
  int samples = 0;  // ensemble size n (chaotic_fraction takes k/n); 0: continuous
  double I1 = 1.0;  // the body family I = I1·(1, x, y)
  // Under the title: what the panels integrated (AtlasSubtitle of the
  // result's config); "": none.
  std::string subtitle;
  std::vector<PngText> metadata;  // added to every file (Software, Config digest, …)

  bool IsValid(std::string* error) const;
};

// The options of DIR/config.toml's [render] table, I1, ensemble size and
// subtitle, after `overrides` ("render.width=180mm", as `--set`); defaults where DIR
// has no config.toml. Throws RenderError naming the file, line and key.
AtlasFigureOptions AtlasFigureOptionsFromResult(const std::filesystem::path& dir,
                                                const std::vector<std::string>& overrides = {});

// One panel of the atlas as drawn, with what it shows.
struct AtlasPanelFigure {
  std::string layer;  // column
  int panel = 0;
  Vec3 mu = Vec3::Zero();
  // Drawn once for every μ (ColumnPlot::same_for_every_mu): panel and mu
  // are the first panel's, which holds the values.
  bool every_mu = false;
  PanelFigure figure;   // on its own, with its legend
  PanelFigure in_grid;  // as in the composed figure, without; its title given its row's room
  Point at;             // in_grid's top-left corner in the composed figure
};

struct AtlasFigure {
  std::vector<AtlasPanelFigure> panels;     // in drawing order
  Drawing drawing{1, 1};                    // all of them, with a title and one legend
  std::vector<PlacedText> texts;            // every line of text `drawing` holds, placed
  std::vector<std::string> skipped_layers;  // asked for but not computed in this result
};

// Composes the figure (nothing written, nothing rasterised). Text keeps its
// size at any width — titles 8 pt in one line or two, the rest 7 pt or
// more, wrapped where it is long — so a figure too narrow for its columns
// is refused, naming the narrowest width (to 0.1 in) that holds them:
// "render.width = 3.3 in is too narrow for 3 columns: at least 4.6 in".
// Throws RenderError.
AtlasFigure ComposeAtlasFigure(const std::vector<AtlasPanelData>& panels,
                               const AtlasFigureOptions& options,
                               const std::shared_ptr<const Font>& font);

struct AtlasRenderSummary {
  std::vector<std::filesystem::path> written;  // the atlas files last
  std::vector<std::string> skipped_layers;     // not computed in this result
  std::vector<std::filesystem::path> removed;  // of the previous render, not written again
  std::vector<KeptFigure> kept;                // of those, left in place, and why
};

// Renders the result in DIR into DIR/atlas.<format> and DIR/panels/, lists
// them in DIR/figures.json and removes the previous render's others (a
// malformed figures.json stops it before it draws). Throws RenderError;
// files already written stay whole (each file is atomic). Call with DIR
// locked (sweep/results/run_directory.h DirectoryLock), as a run and `atlas render`
// do.
AtlasRenderSummary RenderAtlasDirectory(const std::filesystem::path& dir,
                                        const AtlasFigureOptions& options = {});

// "μ = (1, 0, 0)": shortest round-trip decimal per component, true minus signs.
std::string FormatMu(const Vec3& mu);

// The atlas's subtitle: the energy, the integration time, the ensemble's
// size and the integrator with its step (fixed-step methods) or its
// tolerances (adaptive ones), in shortest round-trip decimals:
// "h = 1.5, T = 200, 16 samples per cell, lie_poisson6 (dt = 0.05)",
// "h = −0.5, T = 60, 1 sample per cell, dopri5 (rtol = 1e-10, atol = 1e-12)".
std::string AtlasSubtitle(const SweepConfig& config);

}  // namespace atlas

#endif  // ATLAS_FIGURES_ATLAS_FIGURE_H_
