// The atlas figure from a finished result: reads DIR through the sweep's
// typed, verified result (sweep/result.h LoadResult) and draws one panel per layer and per μ panel — maximal
// Lyapunov exponent, chaotic fraction, MEGNO, RQA recurrence-time entropy, stable
// Staude rotations and the Milnor scalar curvature (diverging, its sign
// change being the Ricci-signature boundary) — as DIR/panels/<layer>_<panel>.png
// and all of them in a grid as DIR/atlas.png. Nothing is recomputed.
//
// The status column's bits say which layer groups were switched off (their
// panels are left out when off in every cell); any other reason (a blow-up,
// samples off the energy surface, …) marks the cell failed in the dynamical
// layers, drawn in the failed colour. A non-finite value in a computed layer
// is a failure too.
//
//   atlas::AtlasRenderOptions options;
//   options.metadata = {{"Software", "atlas 0.1.0"}, {"Command line", "atlas render out"}};
//   atlas::AtlasRenderSummary summary = atlas::RenderAtlasDirectory("out/atlas", options);
#ifndef ATLAS_FIGURES_ATLAS_FIGURE_H_
#define ATLAS_FIGURES_ATLAS_FIGURE_H_

#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/model.h"
#include "figures/panel.h"
#include "draw/png_io.h"
#include "sweep/result.h"

namespace atlas {

// One drawable layer of the atlas: its CSV column and how to show it.
struct AtlasLayer {
  std::string_view column;           // e.g. "mle_mean"; also the panel file's stem
  std::string_view group;            // the status group: "indicators", "balance", "analytic"
  std::string_view title;            // "Maximal Lyapunov exponent"
  std::string_view colourbar_label;  // quantity and units
  ColourScale scale;
  double fixed_min, fixed_max;       // NaN: from the data
  bool integer_values;
  double asinh_scale;                // > 0: asinh colour scale (PanelSpec::asinh_scale)
};

// The layers in the order they are drawn.
std::span<const AtlasLayer> AtlasLayers();

struct AtlasPanelData {
  int panel = 0;
  Vec3 mu = Vec3::Zero();
  std::map<std::string, ScalarField, std::less<>> layers;  // by column; computed layers only
};

// The drawable layers of each panel of a result.
std::vector<AtlasPanelData> AtlasPanels(const ResultTable& result);

// LoadResult(dir) and AtlasPanels; a result that is missing or fails its
// verification is a RenderError with LoadResult's one-line reason.
std::vector<AtlasPanelData> ReadAtlasResult(const std::filesystem::path& dir);

struct AtlasRenderOptions {
  PanelOptions panel;
  int columns = 3;                 // panels per row of atlas.png
  std::vector<PngText> metadata;   // added to every PNG (Software, Config digest, …)
};

struct AtlasRenderSummary {
  std::vector<std::filesystem::path> written;  // atlas.png last
  std::vector<std::string> skipped_layers;     // not computed in this result
};

// Renders the result in DIR into DIR/atlas.png and DIR/panels/. Throws
// RenderError; files already written stay whole (each PNG is atomic).
AtlasRenderSummary RenderAtlasDirectory(const std::filesystem::path& dir,
                                        const AtlasRenderOptions& options = {});

// "μ = (1, 0, 0)": shortest round-trip decimal per component.
std::string FormatMu(const Vec3& mu);

}  // namespace atlas

#endif  // ATLAS_FIGURES_ATLAS_FIGURE_H_
