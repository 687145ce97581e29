#include "figures/atlas_figure.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <set>

#include "draw/render_error.h"

namespace atlas {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const AtlasLayer kLayers[] = {
    {"mle_mean", "indicators", "Maximal Lyapunov exponent", "mean MLE \u27e8\u03bb\u27e9 (1/t)",
     ColourScale::kSequential, 0.0, kNaN, false, 0},
    {"chaotic_fraction", "indicators", "Chaotic fraction", "fraction of chaotic samples",
     ColourScale::kSequential, 0.0, 1.0, false, 0},
    {"megno_mean", "indicators", "MEGNO", "mean \u27e8Y\u27e9 (2: quasi-periodic)",
     ColourScale::kSequential, 0.0, kNaN, false, 0},
    // Of the RQA measures the recurrence-time entropy separates regular from
    // chaotic orbits best (docs/rqa-study.md): about 2 nats on regular
    // cells, 4 to 5 on chaotic ones; 0 is an orbit with one return time.
    {"rqa_rte", "indicators", "RQA recurrence-time entropy", "RTE (nats; high: chaotic)",
     ColourScale::kSequential, 0.0, kNaN, false, 0},
    {"n_staude_stable", "balance", "Stable Staude rotations", "number of stable rotations",
     ColourScale::kSequential, 0.0, kNaN, true, 0},
    // S = 3/2 for the sphere and reaches −160 at (0.05, 0.05): an asinh
    // scale with a unit linear part shows both.
    {"scalar_curvature", "analytic", "Milnor scalar curvature", "S (units of 1/I\u2081, asinh scale)",
     ColourScale::kDiverging, kNaN, kNaN, false, 1.0},
};

// The schema column a layer draws (every AtlasLayer names one).
ColumnId LayerColumn(std::string_view name) {
  for (int k = 0; k < kResultColumnCount; ++k) {
    if (kResultColumns[k].name == name) return ColumnId{k};
  }
  throw RenderError("atlas figure: no result column '" + std::string(name) + "'");
}

// A status reason other than a layer switched off: the cell's dynamical
// values are not to be trusted.
bool FailedCell(double status) {
  for (const FlagMeaning& flag : kStatusFlags) {
    const std::string_view m = flag.meaning;
    const bool off = m.size() > 4 && m.substr(m.size() - 4) == "_off";
    if (!off && HasFlag(status, m)) return true;
  }
  return false;
}

}  // namespace

std::span<const AtlasLayer> AtlasLayers() { return kLayers; }

std::string FormatMu(const Vec3& mu) {
  std::string text = "\u03bc = (";
  for (int k = 0; k < 3; ++k) {
    char number[32];
    std::snprintf(number, sizeof(number), "%g", mu[k] == 0 ? 0.0 : mu[k]);
    std::string s = number;
    if (s[0] == '-') s = "\u2212" + s.substr(1);
    text += s + (k < 2 ? ", " : ")");
  }
  return text;
}

std::vector<AtlasPanelData> AtlasPanels(const ResultTable& result) {
  const SweepConfig& config = result.config();
  const int nx = result.nx(), ny = result.ny();
  // The grid is the config's: its centres span the ranges.
  const ScalarField blank =
      ScalarField::Filled(nx, ny, {config.x[0], config.x[1]}, {config.y[0], config.y[1]}, kNaN);
  std::vector<AtlasPanelData> panels;
  for (int panel = 0; panel < result.panels(); ++panel) {
    AtlasPanelData data;
    data.panel = panel;
    data.mu = config.mu[static_cast<std::size_t>(panel)];
    for (const AtlasLayer& layer : kLayers) {
      const std::string off = std::string(layer.group) + "_off";
      const ColumnId column = LayerColumn(layer.column);
      bool computed = false;
      ScalarField field = blank;
      for (int j = 0; j < ny; ++j) {
        for (int i = 0; i < nx; ++i) {
          const double status = result.Get(Col("status"), panel, i, j);
          if (HasFlag(status, off)) continue;
          computed = true;
          double v = result.Get(column, panel, i, j);
          field.Set(i, j, v);
          const bool dynamical = layer.group != "analytic";
          if (!std::isfinite(v) || (dynamical && FailedCell(status))) field.MarkFailed(i, j);
        }
      }
      if (computed) data.layers.emplace(std::string(layer.column), std::move(field));
    }
    panels.push_back(std::move(data));
  }
  return panels;
}

std::vector<AtlasPanelData> ReadAtlasResult(const std::filesystem::path& dir) {
  try {
    return AtlasPanels(LoadResult(dir.string()));
  } catch (const ResultError& e) {
    throw RenderError(e.what());
  }
}

AtlasRenderSummary RenderAtlasDirectory(const std::filesystem::path& dir,
                                        const AtlasRenderOptions& options) {
  std::string error;
  if (!options.panel.IsValid(&error)) throw RenderError(error);
  if (options.columns < 1) throw RenderError("atlas figure: columns must be at least 1");
  const std::vector<AtlasPanelData> panels = ReadAtlasResult(dir);
  // Font and context first: a missing font or GL fails before any file.
  const Font font;
  std::unique_ptr<OffscreenContext> context = CreateOffscreenContext();
  std::filesystem::create_directories(dir / "panels");

  AtlasRenderSummary summary;
  std::vector<Image> images;
  std::set<std::string> drawn;
  std::string mus;
  for (const AtlasPanelData& data : panels) {
    mus += (mus.empty() ? "" : "; ") + FormatMu(data.mu);
    for (const AtlasLayer& layer : kLayers) {
      const auto found = data.layers.find(layer.column);
      if (found == data.layers.end()) continue;
      drawn.insert(std::string(layer.column));
      PanelSpec spec;
      spec.title = std::string(layer.title) + ", " + FormatMu(data.mu);
      spec.colourbar_label = std::string(layer.colourbar_label);
      spec.scale = layer.scale;
      spec.integer_values = layer.integer_values;
      spec.asinh_scale = layer.asinh_scale;
      if (layer.group == "analytic") {
        spec.nonphysical_legend = "non-physical: Ricci signature (+,\u2212,\u2212)";
      }
      if (std::isfinite(layer.fixed_min)) spec.value_min = layer.fixed_min;
      if (std::isfinite(layer.fixed_max)) spec.value_max = layer.fixed_max;
      RenderedPanel rendered = RenderPanel(*context, font, found->second, spec, options.panel);
      std::vector<PngText> text = options.metadata;
      text.push_back({"Title", spec.title});
      const std::filesystem::path path =
          dir / "panels" / (std::string(layer.column) + "_" + std::to_string(data.panel) + ".png");
      WritePngAtomically(path, rendered.image, text);
      summary.written.push_back(path);
      images.push_back(std::move(rendered.image));
    }
  }
  for (const AtlasLayer& layer : kLayers) {
    if (!drawn.contains(std::string(layer.column))) {
      summary.skipped_layers.push_back(std::string(layer.column));
    }
  }
  if (images.empty()) {
    throw RenderError(dir.string() + ": no layer was computed; nothing to draw");
  }
  const std::string title = "Curvature atlas over (I\u2082/I\u2081, I\u2083/I\u2081): " + mus;
  const Image grid = ComposeGrid(*context, font, images, options.columns, title);
  std::vector<PngText> text = options.metadata;
  text.push_back({"Title", title});
  WritePngAtomically(dir / "atlas.png", grid, text);
  summary.written.push_back(dir / "atlas.png");
  return summary;
}

}  // namespace atlas
