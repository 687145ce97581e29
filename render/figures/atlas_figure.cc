#include "figures/atlas_figure.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <optional>
#include <set>

#include "core/integrator.h"
#include "draw/render_error.h"
#include "figures/integrable_overlays.h"
#include "files/owned_files.h"
#include "sweep/config/config.h"
#include "sweep/results/run_directory.h"

namespace atlas {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Whether the layer was computed in the cell: an opt-in layer (GALI) where
// the result holds its columns and the indicators' orbit, which it rides on,
// was run; each other switchable layer group says so in the status
// (`<group>_off`); the cell and the ensemble always are.
bool Computed(Layer group, double status, const ResultColumns& columns) {
  if (IsOptIn(group)) return columns.Has(group) && !HasFlag(status, "indicators_off");
  switch (group) {
    case Layer::kCell:
    case Layer::kEnsemble:
      return true;
    default:
      return !HasFlag(status, std::string(LayerName(group)) + "_off");
  }
}

// Whether the cell's value is not to be trusted: a sample that blew up or
// found no point of the energy surface spoils the ensemble's indicators and
// the opt-in layers on their orbit (the counts and drift of the ensemble count such samples, and
// the Staude rotations come from the body alone); a row may name one more flag
// (ColumnPlot::failed_by). The analytic layer has no failure.
bool FailedCell(double status, const ColumnDescriptor& c) {
  if ((c.layer == Layer::kIndicators || IsOptIn(c.layer)) &&
      (HasFlag(status, "blowup") || HasFlag(status, "off_surface")))
    return true;
  return !c.plot.failed_by.empty() && HasFlag(status, c.plot.failed_by);
}

// An interval column a row names (every name is a column of the table).
ColumnId IntervalColumn(std::string_view name) {
  const std::optional<ColumnId> column = FindColumn(name);
  if (!column) throw RenderError("atlas figure: no result column '" + std::string(name) + "'");
  return *column;
}

// The shortest decimal that reads back as `value` ("0.1", not
// 0.10000000000000001; "200", not 2e+02), with a true minus sign.
std::string ShortestDecimal(double value) {
  char text[32];
  const char* end = std::to_chars(text, text + sizeof text, value).ptr;
  return WithTrueMinus(std::string(text, static_cast<std::size_t>(end - text)));
}

// Marks `field` with the threshold of `plot` in `config` (none: nothing),
// its number and its name for the legend, no cell flagged yet.
void SetThreshold(const ColumnPlot& plot, const SweepConfig& config, ScalarField* field) {
  switch (plot.threshold) {
    case LayerThreshold::kNone:
      return;
    case LayerThreshold::kChaosThreshold:
      field->threshold = config.chaos_threshold;
      field->threshold_text = ShortestDecimal(config.chaos_threshold);
      field->threshold_label = "the chaos threshold " + field->threshold_text;
      break;
    case LayerThreshold::kHalf:
      field->threshold = 0.5;
      field->threshold_text = "0.5";
      field->threshold_label = "one half";
      break;
  }
  field->straddles.assign(field->values.size(), 0);
}

}  // namespace

std::string FormatMu(const Vec3& mu) {
  std::string text = "\u03bc = (";
  for (int k = 0; k < 3; ++k) {
    char number[32];
    std::snprintf(number, sizeof(number), "%g", mu[k] == 0 ? 0.0 : mu[k]);
    text += WithTrueMinus(number) + (k < 2 ? ", " : ")");
  }
  return text;
}

std::string AtlasSubtitle(const SweepConfig& config) {
  const double energy = config.energy[static_cast<std::size_t>(config.render.slice)];
  // A slice of an energy axis (a logarithmic one's values have all their
  // digits) to four significant ones; one energy as it was written.
  char slice[32];
  std::snprintf(slice, sizeof slice, "%.4g", energy);
  std::string text = config.energy_relative ? "(h + |\u03bc|)/|\u03bc| = " : "h = ";
  text += config.HasEnergyAxis() ? WithTrueMinus(slice) : ShortestDecimal(energy);
  if (config.HasEnergyAxis()) {
    text += " (slice " + std::to_string(config.render.slice + 1) + " of " +
            std::to_string(config.EnergyCount()) + ")";
  }
  text += ", T = " + ShortestDecimal(config.time);
  text += ", " + std::to_string(config.samples) + (config.samples == 1 ? " sample" : " samples");
  text += " per cell, " + config.integrator;
  const IntegratorInfo* info = FindIntegrator(config.integrator);
  if (info != nullptr && info->adaptive) {
    text += " (rtol = " + ShortestDecimal(config.rtol);
    text += ", atol = " + ShortestDecimal(config.atol);
  } else {
    text += " (dt = " + ShortestDecimal(config.dt);
  }
  return text + ")";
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
    for (const DrawableLayer& layer : DrawableLayers()) {
      const ColumnDescriptor& c = layer.column.descriptor();
      const bool count = layer.values() == LayerValues::kInteger;
      bool computed = false;
      ScalarField field = blank;
      if (!c.plot.failed_label.empty()) field.failed_label = std::string(c.plot.failed_label);
      SetThreshold(c.plot, config, &field);
      // The interval's columns, looked up once: a layer with a threshold has them.
      const std::optional<ColumnId> lower_column =
          field.threshold ? std::optional(IntervalColumn(c.plot.interval_lower)) : std::nullopt;
      const std::optional<ColumnId> upper_column =
          field.threshold ? std::optional(IntervalColumn(c.plot.interval_upper)) : std::nullopt;
      // The count of blown-up slices the value rests on, where the row names one.
      const std::optional<ColumnId> blowup_column =
          c.plot.blowup_by.empty() || !result.columns().Has(*FindColumn(c.plot.blowup_by))
              ? std::nullopt
              : FindColumn(c.plot.blowup_by);
      if (blowup_column) field.blowups.assign(field.values.size(), 0);
      for (int j = 0; j < ny; ++j) {
        for (int i = 0; i < nx; ++i) {
          const CellKey cell{.panel = panel, .energy = config.render.slice, .i = i, .j = j};
          const double status = result.Get(Col("status"), cell);
          if (!Computed(c.layer, status, result.columns())) continue;
          computed = true;
          double v = result.Get(layer.column, cell, layer.component);
          if (count && v < 0) v = kNaN;  // −1: the count is absent
          field.Set(i, j, v);
          if (!std::isfinite(v) || FailedCell(status, c)) field.MarkFailed(i, j);
          if (blowup_column && result.Get(*blowup_column, cell) > 0) {
            field.blowups[static_cast<std::size_t>(j) * nx + i] = 1;
          }
          if (field.threshold) {
            // Missing bounds (fewer than 2 ok samples) contain nothing.
            const double t = *field.threshold;
            const double lower = result.Get(*lower_column, cell);
            const double upper = result.Get(*upper_column, cell);
            if (lower <= t && t <= upper) {
              field.straddles[static_cast<std::size_t>(j) * nx + i] = 1;
            }
          }
        }
      }
      if (computed) data.layers.emplace(layer.name, std::move(field));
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

bool AtlasFigureOptions::IsValid(std::string* error) const {
  if (!(width_pt >= 144 && width_pt <= 2880)) {
    *error = "atlas figure: width must lie in 2…40 in";
    return false;
  }
  if (!(dpi >= 30 && dpi <= 2400)) {
    *error = "atlas figure: dpi must lie in 30…2400";
    return false;
  }
  if (columns < 1 || columns > 12) {
    *error = "atlas figure: columns must lie in 1…12";
    return false;
  }
  if (formats.empty()) {
    *error = "atlas figure: no output format";
    return false;
  }
  for (const std::string& layer : layers) {
    std::string why;
    if (!FindDrawableLayer(layer, &why)) {
      *error = "atlas figure: " + why;
      return false;
    }
  }
  return true;
}

AtlasFigureOptions AtlasFigureOptionsFromResult(const std::filesystem::path& dir,
                                                const std::vector<std::string>& overrides) {
  AtlasFigureOptions options;
  const std::filesystem::path path = dir / kConfigFileName;
  SweepConfig config;
  std::string source, error;
  if (!std::filesystem::exists(path)) {
    if (!LoadSweepConfig("", "(defaults)", overrides, &config, &error)) throw RenderError(error);
  } else if (!LoadSweepConfigFile(path.string(), overrides, &config, &source, &error)) {
    throw RenderError(error);
  }
  options.I1 = config.I1;
  options.samples = config.samples;
  options.subtitle = AtlasSubtitle(config);
  const RenderSettings& r = config.render;
  options.width_pt = r.width_pt;
  options.dpi = r.dpi;
  options.columns = r.columns;
  options.layers = r.layers;
  options.formats.clear();
  for (const std::string& f : r.formats) options.formats.push_back(*ParseFigureFormat(f));
  options.percentiles = r.percentiles;
  options.limits = r.limits;
  options.colormaps = r.colormaps;
  return options;
}

namespace {

constexpr double kFigurePad = 4;  // pt around the composed figure

std::string PanelLetter(std::size_t k) {
  std::string letter;
  for (std::size_t n = k + 1; n > 0; n = (n - 1) / 26)
    letter.insert(letter.begin(), static_cast<char>('a' + (n - 1) % 26));
  return "(" + letter + ")";
}

// `text` in one line, or wrapped into as many as it needs within `width` at
// `size`; throws PanelTooNarrow if a piece that cannot break is wider.
std::vector<std::string> HeadingLines(const Font& font, const std::string& text, double size,
                                      double width, const std::string& what) {
  std::vector<std::string> lines = {text};
  if (font.MeasureWidth(text, size) > width) lines = WrapText(font, text, size, width);
  for (const std::string& line : lines) {
    if (font.MeasureWidth(line, size) > width)
      throw PanelTooNarrow("atlas figure: no room for the " + what + "'s '" + line + "'");
  }
  return lines;
}

bool SameLocus(const PlaneOverlay& a, const PlaneOverlay& b) {
  return a.name == b.name && a.kind == b.kind && a.x == b.x && a.y == b.y && a.a == b.a &&
         a.b == b.b && a.c == b.c;
}

// The loci every panel's μ has: those of a layer drawn once for all of them.
std::vector<PlaneOverlay> CommonOverlays(const std::vector<AtlasPanelData>& panels, double I1) {
  std::vector<PlaneOverlay> common;
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const std::vector<PlaneOverlay> overlays = IntegrableOverlays(I1, panels[k].mu);
    if (k == 0) {
      common = overlays;
      continue;
    }
    std::erase_if(common, [&](const PlaneOverlay& o) {
      return std::none_of(overlays.begin(), overlays.end(),
                          [&](const PlaneOverlay& p) { return SameLocus(o, p); });
    });
  }
  return common;
}

// The figure at options.width_pt; throws PanelTooNarrow where some text does
// not fit it.
AtlasFigure Compose(const std::vector<AtlasPanelData>& panels, const AtlasFigureOptions& options,
                    const std::shared_ptr<const Font>& font) {
  std::vector<DrawableLayer> layers;
  std::string why;
  for (const std::string& name : options.layers.empty() ? DefaultLayers() : options.layers)
    layers.push_back(*FindDrawableLayer(name, &why));  // IsValid checked every name
  const double column_width = (options.width_pt - 2 * kFigurePad) / options.columns;
  PanelOptions panel_options;
  panel_options.width = column_width;
  AtlasFigure figure;
  std::set<std::string> drawn;
  std::string mus;
  // What the grid draws, in order: the field and spec of each panel.
  struct GridPanel {
    const ScalarField* field;
    PanelSpec lettered;
  };
  std::vector<GridPanel> grid;
  const std::vector<PlaneOverlay> common = CommonOverlays(panels, options.I1);
  for (const AtlasPanelData& data : panels) {
    mus += (mus.empty() ? "" : "; ") + FormatMu(data.mu);
    const std::vector<PlaneOverlay> overlays = IntegrableOverlays(options.I1, data.mu);
    for (const DrawableLayer& layer : layers) {
      const auto found = data.layers.find(layer.name);
      if (found == data.layers.end()) continue;
      // A layer the same for every μ: once, from the first panel that has it.
      const bool every_mu = layer.column.descriptor().plot.same_for_every_mu;
      if (every_mu && drawn.contains(layer.name)) continue;
      drawn.insert(layer.name);
      PanelSpec spec;
      spec.title = every_mu ? layer.Title() : layer.Title() + ", " + FormatMu(data.mu);
      spec.colourbar_label = layer.ColourBarLabel();
      spec.scale.values = layer.values();
      spec.scale.samples = options.samples;
      spec.scale.percentiles = options.percentiles;
      if (layer.column.descriptor().plot.unit_range)
        spec.scale.natural_limits = std::pair{0.0, 1.0};
      const std::string& column = layer.name;
      if (auto l = options.limits.find(column); l != options.limits.end())
        spec.scale.limits = l->second;
      if (auto c = options.colormaps.find(column); c != options.colormaps.end())
        spec.scale.colormap = c->second;
      spec.overlays = every_mu ? common : overlays;
      PanelSpec lettered = spec;
      lettered.title = PanelLetter(figure.panels.size()) + " " + spec.title;
      AtlasPanelFigure& panel = figure.panels.emplace_back();
      panel.layer = column;
      panel.panel = data.panel;
      panel.mu = data.mu;
      panel.every_mu = every_mu;
      panel.figure = DrawPanel(font, found->second, spec, panel_options);
      grid.push_back({&found->second, std::move(lettered)});
    }
  }
  // In the grid, without their legends (the figure has one for all), each
  // panel's title given the room of its row's longest, so that the plots of
  // a row line up.
  std::vector<int> title_lines;
  for (std::size_t k = 0; k < grid.size(); ++k) {
    const std::size_t row = k / options.columns;
    if (title_lines.size() <= row) title_lines.push_back(1);
    title_lines[row] = std::max(
        title_lines[row],
        static_cast<int>(PanelTitleLines(*font, grid[k].lettered.title, panel_options).size()));
  }
  for (std::size_t k = 0; k < grid.size(); ++k) {
    PanelOptions in_grid = panel_options;
    in_grid.legend = false;
    in_grid.title_lines = title_lines[k / options.columns];
    figure.panels[k].in_grid = DrawPanel(font, *grid[k].field, grid[k].lettered, in_grid);
  }
  for (const DrawableLayer& layer : layers) {
    if (!drawn.contains(layer.name)) figure.skipped_layers.push_back(layer.name);
  }
  if (figure.panels.empty()) {
    std::string asked;
    for (const std::string& name : figure.skipped_layers)
      asked += (asked.empty() ? "" : ", ") + name;
    throw RenderError("atlas figure: no layer asked for was computed in this result (" + asked +
                      "; their [layers] were off); nothing to draw");
  }

  // The grid: rows as tall as their tallest panel, a title over it, one
  // legend under it for what occurs anywhere (each panel keeps none).
  const std::string title = "Curvature atlas over (I\u2082/I\u2081, I\u2083/I\u2081): " + mus;
  const double title_size = 9, subtitle_size = 7.5;
  const double text_width = options.width_pt - 2 * kFigurePad;
  // Each in as many lines as it needs, at one size: the subtitle under the
  // title, smaller.
  const std::vector<std::string> heading =
      HeadingLines(*font, title, title_size, text_width, "title");
  const std::vector<std::string> subheading =
      options.subtitle.empty()
          ? std::vector<std::string>{}
          : HeadingLines(*font, options.subtitle, subtitle_size, text_width, "subtitle");
  const double title_line = font->Layout("Ag", title_size).height();
  const double subtitle_line = font->Layout("Ag", subtitle_size).height();
  const double subtitle_top = kFigurePad + heading.size() * title_line + 1;
  const double title_h = heading.size() * title_line +
                         (subheading.empty() ? 0 : 1 + subheading.size() * subtitle_line) + 3;
  std::vector<double> row_heights;
  for (std::size_t k = 0; k < figure.panels.size(); ++k) {
    const std::size_t row = k / options.columns;
    if (row_heights.size() <= row) row_heights.push_back(0);
    row_heights[row] = std::max(row_heights[row], figure.panels[k].in_grid.layout.height);
  }
  std::vector<LegendEntry> legend;
  // Marked cells, per label (and, for the failed ones, per colour of their
  // panels' colour map) in order of appearance, counted over all panels: the
  // failed ones and the hatched ones whose interval spans the threshold.
  struct MarkedCells {
    std::string label;
    Rgb colour;
    int cells = 0;
  };
  using Marked = std::vector<MarkedCells>;
  Marked failed, straddling, blowups;
  auto count = [](Marked& marked, const std::string& label, Rgb colour, int cells) {
    if (cells == 0) return;
    auto found = std::find_if(marked.begin(), marked.end(), [&](const MarkedCells& m) {
      return m.label == label && ToRgba8(m.colour) == ToRgba8(colour);
    });
    if (found == marked.end()) found = marked.insert(marked.end(), {label, colour, 0});
    found->cells += cells;
  };
  for (const AtlasPanelFigure& p : figure.panels) {
    for (const LegendEntry& e : p.figure.layout.legend) {
      if (e.kind == LegendEntry::Kind::kSwatch || e.kind == LegendEntry::Kind::kIntervalHatch ||
          e.kind == LegendEntry::Kind::kBlowupHatch)
        continue;  // marked cells: counted below
      if (std::find(legend.begin(), legend.end(), e) == legend.end()) legend.push_back(e);
    }
    const Colormap& map = *p.figure.layout.scale.map;
    count(failed, p.figure.layout.failed_label, map.failed_colour(), p.figure.layout.failed_cells);
    count(straddling, p.figure.layout.straddling_label, Viridis().Map(0.5),
          p.figure.layout.straddling_cells);
    count(blowups, p.figure.layout.blowup_label, Rgb{1, 1, 1}, p.figure.layout.blowup_cells);
  }
  for (const MarkedCells& m : blowups) {
    legend.push_back({LegendEntry::Kind::kBlowupHatch,
                      m.label + " (" + std::to_string(m.cells) + " over all panels)",
                      Colour(m.colour), ""});
  }
  for (const MarkedCells& m : straddling) {
    legend.push_back({LegendEntry::Kind::kIntervalHatch,
                      m.label + " (" + std::to_string(m.cells) + " over all panels)",
                      Colour(m.colour), ""});
  }
  for (const MarkedCells& m : failed) {
    legend.push_back({LegendEntry::Kind::kSwatch,
                      m.label + " (" + std::to_string(m.cells) + " over all panels)",
                      Colour(m.colour), ""});
  }
  const double legend_size = 7;
  const double legend_h = LegendHeight(*font, legend, text_width, legend_size);
  double height = kFigurePad + title_h;
  for (double h : row_heights) height += h;
  height += (legend_h > 0 ? legend_h + 3 : 0) + kFigurePad;
  figure.drawing = Drawing(options.width_pt, height);
  figure.drawing.FillRect({0, 0, static_cast<float>(options.width_pt), static_cast<float>(height)},
                          kWhite);
  // Centred lines from `top`, `line` apart.
  auto draw_lines = [&](const std::vector<std::string>& lines, double top, double line,
                        double size) {
    for (std::size_t k = 0; k < lines.size(); ++k) {
      const Point at{static_cast<float>(options.width_pt / 2), static_cast<float>(top + k * line)};
      figure.texts.push_back(
          {lines[k],
           figure.drawing.DrawText(
               font, lines[k], at,
               {.size = size, .h_align = HAlign::kCenter, .v_align = VAlign::kTop}),
           size});
    }
  };
  draw_lines(heading, kFigurePad, title_line, title_size);
  draw_lines(subheading, subtitle_top, subtitle_line, subtitle_size);
  double y = kFigurePad + title_h;
  for (std::size_t k = 0; k < figure.panels.size(); ++k) {
    const std::size_t row = k / options.columns, column = k % options.columns;
    if (column == 0 && row > 0) y += row_heights[row - 1];
    const Point at{static_cast<float>(kFigurePad + column * column_width), static_cast<float>(y)};
    AtlasPanelFigure& panel = figure.panels[k];
    panel.at = at;
    figure.drawing.Append(panel.in_grid.drawing, at);
    for (const PlacedText& t : panel.in_grid.layout.texts)
      figure.texts.push_back({t.text, t.box.Translated(at), t.size});
  }
  y += row_heights.back();
  if (legend_h > 0) {
    for (PlacedText& t : DrawLegend(figure.drawing, font, legend,
                                    {static_cast<float>(kFigurePad), static_cast<float>(y + 3),
                                     static_cast<float>(text_width), static_cast<float>(legend_h)},
                                    legend_size)) {
      figure.texts.push_back(std::move(t));
    }
  }
  return figure;
}

}  // namespace

AtlasFigure ComposeAtlasFigure(const std::vector<AtlasPanelData>& panels,
                               const AtlasFigureOptions& options,
                               const std::shared_ptr<const Font>& font) {
  std::string error;
  if (!options.IsValid(&error)) throw RenderError(error);
  try {
    return Compose(panels, options, font);
  } catch (const PanelTooNarrow&) {
    // The narrowest width that holds every text, to the next 0.1 in up
    // (above the one asked for): what to ask for instead.
    AtlasFigureOptions wider = options;
    for (int tenths = static_cast<int>(std::floor(options.width_pt / 7.2 + 1e-9)) + 1;
         tenths <= 400; ++tenths) {
      wider.width_pt = tenths * 7.2;
      try {
        Compose(panels, wider, font);
      } catch (const PanelTooNarrow&) {
        continue;
      }
      throw RenderError("render.width = " + FormatInches(options.width_pt) + " is too narrow for " +
                        std::to_string(options.columns) +
                        (options.columns == 1 ? " column" : " columns") + ": at least " +
                        FormatInches(wider.width_pt));
    }
    throw;  // too narrow at 40 in: say why
  }
}

AtlasRenderSummary RenderAtlasDirectory(const std::filesystem::path& dir,
                                        const AtlasFigureOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw RenderError(error);
  // The previous render's list, before anything is drawn: a malformed one
  // stops the render with the directory as it was.
  const FigureList previous = ReadFigureList(dir);
  const std::vector<AtlasPanelData> panels = ReadAtlasResult(dir);
  // Font and context first: a missing font or GL fails before any file.
  const auto font = std::make_shared<const Font>();
  std::unique_ptr<OffscreenContext> context;
  if (std::find(options.formats.begin(), options.formats.end(), FigureFormat::kPng) !=
      options.formats.end()) {
    context = CreateOffscreenContext();
  }
  const AtlasFigure figure = ComposeAtlasFigure(panels, options, font);
  MakeOwnDirectory(dir / kPanelsFolderName);  // not through a link into another directory
  AtlasRenderSummary summary;
  summary.skipped_layers = figure.skipped_layers;
  FigureList list;
  list.layers = options.layers.empty() ? DefaultLayers() : options.layers;
  list.skipped_layers = figure.skipped_layers;
  for (FigureFormat format : options.formats) list.formats.emplace_back(FigureFormatName(format));
  list.width_pt = options.width_pt;
  list.dpi = options.dpi;
  list.columns = options.columns;
  FigureFileOptions file;
  file.dpi = options.dpi;
  file.context = context.get();
  // `name_of(format)`: the file's name in DIR (figures/figure_list.h).
  auto write_all = [&](const auto& name_of, const Drawing& drawing, const std::string& title) {
    file.metadata = options.metadata;
    file.metadata.push_back({"Title", title});
    for (FigureFormat format : options.formats) {
      const std::string name = name_of(format);
      WriteFigure(dir / name, drawing, file);
      summary.written.push_back(dir / name);
      list.files.push_back(RecordFigure(dir, name));
    }
  };
  for (const AtlasPanelFigure& p : figure.panels) {
    // Each panel on its own, with its own legend.
    write_all([&](FigureFormat format) { return PanelFigureName(p.layer, p.panel, format); },
              p.figure.drawing, p.every_mu ? p.layer : p.layer + ", " + FormatMu(p.mu));
  }
  write_all(AtlasFigureName, figure.drawing,
            "Curvature atlas: " + std::to_string(figure.panels.size()) + " panels");
  // The list first: from here on it names what is current, and a render
  // killed while removing leaves only files it no longer lists.
  WriteFigureList(dir, list);
  FigureRemoval removal = RemoveReplacedFigures(dir, previous, list);
  summary.removed = std::move(removal.removed);
  summary.kept = std::move(removal.kept);
  return summary;
}

}  // namespace atlas
