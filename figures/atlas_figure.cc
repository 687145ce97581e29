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

// Columns as SPEC §5 names them.
constexpr std::string_view kColumns[] = {
    "panel",     "mu_1",           "mu_2",            "mu_3",
    "i",         "j",              "x",               "y",
    "physical",  "regime",         "ricci_1",         "ricci_2",
    "ricci_3",   "scalar_curvature", "n_staude",      "n_staude_stable",
    "mle_mean",  "chaotic_fraction", "megno_mean",    "fli_mean",
    "rqa_det",   "rqa_lam",        "energy_drift_max", "status"};

const AtlasLayer kLayers[] = {
    {"mle_mean", "indicators", "Maximal Lyapunov exponent", "mean MLE \u27e8\u03bb\u27e9 (1/t)",
     ColourScale::kSequential, 0.0, kNaN, false, 0},
    {"chaotic_fraction", "indicators", "Chaotic fraction", "fraction of chaotic samples",
     ColourScale::kSequential, 0.0, 1.0, false, 0},
    {"megno_mean", "indicators", "MEGNO", "mean \u27e8Y\u27e9 (2: quasi-periodic)",
     ColourScale::kSequential, 0.0, kNaN, false, 0},
    // DET crowds near 1 on regular and chaotic orbits alike: the data's own
    // range shows its structure, where [0, 1] would paint one colour.
    {"rqa_det", "indicators", "RQA determinism", "DET (recurrences on diagonals)",
     ColourScale::kSequential, kNaN, kNaN, false, 0},
    {"n_staude_stable", "balance", "Stable Staude rotations", "number of stable rotations",
     ColourScale::kSequential, 0.0, kNaN, true, 0},
    // S = 3/2 for the sphere and reaches −160 at (0.05, 0.05): an asinh
    // scale with a unit linear part shows both.
    {"scalar_curvature", "analytic", "Milnor scalar curvature", "S (units of 1/I\u2081, asinh scale)",
     ColourScale::kDiverging, kNaN, kNaN, false, 1.0},
};

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false;
  for (std::size_t k = 0; k < line.size(); ++k) {
    const char c = line[k];
    if (quoted) {
      if (c == '"' && k + 1 < line.size() && line[k + 1] == '"') {
        field += '"';
        ++k;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(std::move(field));
      field.clear();
    } else if (c != '\r') {
      field += c;
    }
  }
  fields.push_back(std::move(field));
  return fields;
}

struct Row {
  int panel, i, j;
  Vec3 mu;
  double x, y;
  std::map<std::string, double, std::less<>> values;  // layer column → value
  std::set<std::string, std::less<>> absent_groups;    // "<group>:off|not_built"
  bool failed;                                         // any other status reason
};

class CsvReader {
 public:
  explicit CsvReader(const std::filesystem::path& path) : path_(path.string()) {}

  [[noreturn]] void Fail(int line, const std::string& message) const {
    throw RenderError(path_ + ":" + std::to_string(line) + ": " + message);
  }

  double Number(const std::string& text, int line, std::string_view column) const {
    if (text.empty() || text == "nan" || text == "NaN" || text == "-nan") return kNaN;
    double value = 0;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    if (ec != std::errc() || ptr != end) {
      Fail(line, "column '" + std::string(column) + "': '" + text + "' is not a number");
    }
    return value;
  }

  int Integer(const std::string& text, int line, std::string_view column) const {
    int value = 0;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    if (ec != std::errc() || ptr != end || value < 0) {
      Fail(line, "column '" + std::string(column) + "': '" + text +
                     "' is not a non-negative integer");
    }
    return value;
  }

  std::vector<Row> Read() const {
    std::ifstream in(path_);
    if (!in) throw RenderError(path_ + ": cannot open (is this a finished result directory?)");
    std::string line;
    if (!std::getline(in, line)) Fail(1, "empty file, expected the header row");
    const std::vector<std::string> header = SplitCsvLine(line);
    std::map<std::string, std::size_t, std::less<>> index;
    for (std::size_t k = 0; k < header.size(); ++k) index[header[k]] = k;
    for (std::string_view column : kColumns) {
      if (!index.contains(column)) Fail(1, "missing column '" + std::string(column) + "'");
    }
    auto at = [&](const std::vector<std::string>& f, std::string_view column) -> const std::string& {
      return f[index.find(column)->second];
    };
    std::vector<Row> rows;
    int number = 1;
    while (std::getline(in, line)) {
      ++number;
      if (line.empty() || line == "\r") continue;
      const std::vector<std::string> f = SplitCsvLine(line);
      if (f.size() != header.size()) {
        Fail(number, std::to_string(f.size()) + " fields, the header has " +
                         std::to_string(header.size()));
      }
      Row row;
      row.panel = Integer(at(f, "panel"), number, "panel");
      row.i = Integer(at(f, "i"), number, "i");
      row.j = Integer(at(f, "j"), number, "j");
      row.mu = Vec3(Number(at(f, "mu_1"), number, "mu_1"), Number(at(f, "mu_2"), number, "mu_2"),
                    Number(at(f, "mu_3"), number, "mu_3"));
      row.x = Number(at(f, "x"), number, "x");
      row.y = Number(at(f, "y"), number, "y");
      if (!std::isfinite(row.x) || !std::isfinite(row.y)) Fail(number, "x and y must be finite");
      for (const AtlasLayer& layer : kLayers) {
        double v = Number(at(f, layer.column), number, layer.column);
        if (layer.integer_values && v < 0) v = kNaN;  // −1: the count is absent
        row.values[std::string(layer.column)] = v;
      }
      row.failed = false;
      std::string status = at(f, "status");
      std::size_t start = 0;
      while (start <= status.size()) {
        const std::size_t end = std::min(status.find(';', start), status.size());
        const std::string reason = status.substr(start, end - start);
        start = end + 1;
        if (reason.empty() || reason == "ok") continue;
        const std::size_t colon = reason.find(':');
        const std::string what = colon == std::string::npos ? "" : reason.substr(colon + 1);
        if (what == "off" || what == "not_built") {
          row.absent_groups.insert(reason.substr(0, colon));
        } else {
          row.failed = true;
        }
      }
      rows.push_back(std::move(row));
    }
    if (rows.empty()) Fail(number, "no cells after the header");
    return rows;
  }

 private:
  std::string path_;
};

}  // namespace

std::span<const AtlasLayer> AtlasLayers() { return kLayers; }
std::span<const std::string_view> AtlasCsvColumns() { return kColumns; }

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

std::vector<AtlasPanelData> ReadAtlasCsv(const std::filesystem::path& csv) {
  const CsvReader reader(csv);
  const std::vector<Row> rows = reader.Read();
  std::map<int, std::vector<const Row*>> by_panel;
  for (const Row& row : rows) by_panel[row.panel].push_back(&row);

  std::vector<AtlasPanelData> panels;
  for (const auto& [panel, cells] : by_panel) {
    AtlasPanelData data;
    data.panel = panel;
    data.mu = cells.front()->mu;
    int nx = 0, ny = 0;
    double x_min = cells.front()->x, x_max = x_min, y_min = cells.front()->y, y_max = y_min;
    for (const Row* r : cells) {
      nx = std::max(nx, r->i + 1);
      ny = std::max(ny, r->j + 1);
      x_min = std::min(x_min, r->x);
      x_max = std::max(x_max, r->x);
      y_min = std::min(y_min, r->y);
      y_max = std::max(y_max, r->y);
    }
    ScalarField blank = ScalarField::Filled(nx, ny, {x_min, x_max}, {y_min, y_max}, kNaN);
    // Every cell must sit where its (i, j) says: centres span the range.
    for (const Row* r : cells) {
      const double x = x_min + r->i * blank.dx(), y = y_min + r->j * blank.dy();
      const double scale = std::max({1.0, std::abs(x_max), std::abs(y_max)});
      if ((nx > 1 && std::abs(r->x - x) > 1e-9 * scale) ||
          (ny > 1 && std::abs(r->y - y) > 1e-9 * scale)) {
        throw RenderError(csv.string() + ": panel " + std::to_string(panel) + " cell (" +
                          std::to_string(r->i) + ", " + std::to_string(r->j) +
                          ") lies off the regular grid its other cells span");
      }
    }
    for (const AtlasLayer& layer : kLayers) {
      const bool absent = std::all_of(cells.begin(), cells.end(), [&](const Row* r) {
        return r->absent_groups.contains(layer.group);
      });
      if (absent) continue;
      ScalarField field = blank;
      for (const Row* r : cells) {
        const double v = r->values.find(layer.column)->second;
        field.Set(r->i, r->j, v);
        const bool dynamical = layer.group != "analytic";
        if (!std::isfinite(v) || (dynamical && r->failed)) field.MarkFailed(r->i, r->j);
      }
      data.layers.emplace(std::string(layer.column), std::move(field));
    }
    panels.push_back(std::move(data));
  }
  return panels;
}

AtlasRenderSummary RenderAtlasDirectory(const std::filesystem::path& dir,
                                        const AtlasRenderOptions& options) {
  std::string error;
  if (!options.panel.IsValid(&error)) throw RenderError(error);
  if (options.columns < 1) throw RenderError("atlas figure: columns must be at least 1");
  const std::vector<AtlasPanelData> panels = ReadAtlasCsv(dir / "atlas.csv");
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
    throw RenderError((dir / "atlas.csv").string() + ": no layer was computed; nothing to draw");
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
