#include "sweep/config/result_schema.h"

#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "files/digest.h"

namespace atlas {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool InCsv(const ColumnDescriptor& c) { return c.extent != Extent::kSample; }

}  // namespace

CellResult::CellResult(int samples, ResultColumns columns)
    : samples_(samples),
      columns_(columns),
      cell_(kCellSlots, kNaN),
      sample_(static_cast<std::size_t>(samples) * kSampleSlots, kNaN) {}

std::size_t CellResult::CellIndex(ColumnId column, int component) const {
  const ColumnDescriptor& c = column.descriptor();
  if (IsPerSample(c) || component < 0 || component >= c.components) {
    throw std::logic_error("CellResult: '" + std::string(c.name) + "' component " +
                           std::to_string(component) + " is not a per-cell value");
  }
  return static_cast<std::size_t>(SlotOf(column) + component);
}

std::size_t CellResult::SampleIndex(ColumnId column, int sample, int component) const {
  const ColumnDescriptor& c = column.descriptor();
  if (!IsPerSample(c) || component < 0 || component >= c.components || sample < 0 ||
      sample >= samples_) {
    throw std::logic_error("CellResult: '" + std::string(c.name) + "' sample " +
                           std::to_string(sample) + " component " + std::to_string(component) +
                           " is not a per-sample value");
  }
  return static_cast<std::size_t>(sample) * kSampleSlots +
         static_cast<std::size_t>(SlotOf(column) + component);
}

double CellResult::Get(ColumnId column, int component) const {
  return cell_[CellIndex(column, component)];
}
void CellResult::Set(ColumnId column, int component, double value) {
  cell_[CellIndex(column, component)] = value;
}
double CellResult::GetSample(ColumnId column, int sample, int component) const {
  return sample_[SampleIndex(column, sample, component)];
}
void CellResult::SetSample(ColumnId column, int sample, int component, double value) {
  sample_[SampleIndex(column, sample, component)] = value;
}

CellKey CellResult::key() const {
  return {.panel = static_cast<int>(Get(Col("panel"))),
          .energy = columns_.Has(Layer::kEnergy) ? static_cast<int>(Get(Col("energy_index"))) : 0,
          .i = static_cast<int>(Get(Col("i"))),
          .j = static_cast<int>(Get(Col("j")))};
}

int CategoryCode(ColumnId column, std::string_view meaning) {
  for (const FlagMeaning& f : column.descriptor().flags) {
    if (f.meaning == meaning) return f.value;
  }
  throw std::logic_error("column '" + std::string(column.descriptor().name) + "' has no value '" +
                         std::string(meaning) +
                         "' (add it to its flags in sweep/config/result_schema.h)");
}

std::string_view CategoryMeaning(ColumnId column, double code) {
  for (const FlagMeaning& f : column.descriptor().flags) {
    if (f.value == code) return f.meaning;
  }
  return "";
}

int FlagBit(ColumnId column, std::string_view meaning) { return CategoryCode(column, meaning); }

bool HasFlag(double status, std::string_view meaning) {
  if (!(status >= 0)) return false;
  return (static_cast<std::int64_t>(status) & FlagBit(Col("status"), meaning)) != 0;
}

std::uint64_t SchemaDigest(const ResultColumns& columns) {
  std::string text;
  for (const ColumnDescriptor& c : kResultColumns) {
    if (!columns.Has(c)) continue;
    for (std::string_view part : {c.name, ValueTypeName(c.type), ExtentName(c.extent)}) {
      text.append(part).append(":");
    }
    text.append(std::to_string(c.components));
    for (const FlagMeaning& f : c.flags) {
      text.append(":").append(std::to_string(f.value)).append("=").append(f.meaning);
    }
    text.append(";");
  }
  return Fnv1a64(text);
}

std::string ComponentName(const ColumnDescriptor& c, int component) {
  if (c.components == 1) return std::string(c.name);
  return std::string(c.name) + "_" + std::to_string(component + 1);
}

std::string_view ValueTypeName(ValueType type) {
  switch (type) {
    case ValueType::kFloat64:
      return "float64";
    case ValueType::kInt32:
      return "int32";
    case ValueType::kCategory:
      return "category";
    case ValueType::kFlagMask:
      return "flags";
  }
  return "?";
}

std::string_view ExtentName(Extent extent) {
  switch (extent) {
    case Extent::kPanel:
      return "panel";
    case Extent::kAlongX:
      return "x";
    case Extent::kAlongY:
      return "y";
    case Extent::kCell:
      return "cell";
    case Extent::kSample:
      return "sample";
    case Extent::kAlongEnergy:
      return "energy";
    case Extent::kSlice:
      return "slice";
    case Extent::kCellOverEnergy:
      return "cell over energy";
  }
  return "?";
}

std::optional<ColumnId> FindColumn(std::string_view name) {
  for (int k = 0; k < kResultColumnCount; ++k) {
    if (kResultColumns[k].name == name) return ColumnId{k};
  }
  return std::nullopt;
}

LayerValues DrawableLayer::values() const {
  const ColumnDescriptor& c = column.descriptor();
  if (c.plot.values == LayerValues::kContinuous && c.type == ValueType::kInt32)
    return LayerValues::kInteger;
  return c.plot.values;
}

namespace {

// A component's subscript in a title or label (columns have 1 or 3).
std::string Subscript(int component) {
  static constexpr const char* kDigits[] = {"\u2081", "\u2082", "\u2083"};
  return kDigits[component];
}

}  // namespace

std::string DrawableLayer::Title() const {
  const ColumnDescriptor& c = column.descriptor();
  std::string title(c.plot.title.empty() ? c.long_name : c.plot.title);
  if (c.plot.title.empty() && !title.empty() && title[0] >= 'a' && title[0] <= 'z')
    title[0] = static_cast<char>(title[0] - 'a' + 'A');
  // Appended piece by piece: GCC 12 flags `" " + std::string(...)` with a
  // false -Wrestrict (its bug 105329), an error under ATLAS_WERROR.
  if (c.components > 1) {
    title += ' ';
    title += c.plot.label;
    title += Subscript(component);
  }
  return title;
}

std::string DrawableLayer::ColourBarLabel() const {
  const ColumnDescriptor& c = column.descriptor();
  std::string label(c.plot.label.empty() ? c.long_name : c.plot.label);
  if (c.components > 1) label += Subscript(component);
  if (!c.plot.unit.empty()) {
    label += " (";
    label += c.plot.unit;
    label += ')';
  }
  return label;
}

std::vector<DrawableLayer> DrawableLayers() {
  std::vector<DrawableLayer> layers;
  for (int k = 0; k < kResultColumnCount; ++k) {
    const ColumnDescriptor& c = kResultColumns[k];
    if (!IsDrawable(c)) continue;
    for (int component = 0; component < c.components; ++component)
      layers.push_back({ComponentName(c, component), ColumnId{k}, component});
  }
  return layers;
}

std::optional<DrawableLayer> FindDrawableLayer(std::string_view name, std::string* why) {
  static const std::vector<DrawableLayer> kDrawable = DrawableLayers();  // fixed by the table
  std::string drawable;
  for (const DrawableLayer& layer : kDrawable) {
    if (layer.name == name) return layer;
    drawable += (drawable.empty() ? "" : ", ") + layer.name;
  }
  // What the column is, if the schema has it (by its row or CSV name).
  std::string what = "no column of the result";
  for (const ColumnDescriptor& c : kResultColumns) {
    bool named = c.name == name;
    for (int k = 0; k < c.components && !named; ++k) named = ComponentName(c, k) == name;
    if (!named) continue;
    if (c.extent == Extent::kSample) {
      what = "a per-sample column (atlas.nc only)";
    } else if (c.extent != Extent::kCell && c.extent != Extent::kCellOverEnergy) {
      what = c.type == ValueType::kFloat64 ? "a coordinate column" : "an index column";
    } else if (!IsDrawable(c)) {
      what = "a text column of atlas.csv";
    } else {
      what = "a column of ";
      what += std::to_string(c.components);
      what += " components, drawn one by one";
    }
  }
  // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on "…" + string here.
  std::string message(1, '\'');
  message.append(name);
  message.append("' is ");
  message.append(what);
  message.append(", not a drawable layer (drawable: ");
  message.append(drawable);
  message.append(")");
  *why = std::move(message);
  return std::nullopt;
}

std::string_view LayerName(Layer layer) {
  for (const LayerInfo& row : kLayerTable) {
    if (row.layer == layer) return row.name;
  }
  return "?";
}

namespace {

// What the atlas draws of a drawable column, for its row of the reference;
// `escape` makes its texts safe in a Markdown table.
template <typename Escape>
std::string LayerDocumentation(const ColumnDescriptor& c, const Escape& escape) {
  const DrawableLayer layer{std::string(c.name), *FindColumn(c.name), 0};
  std::string text = "*Atlas layer*: \"" + escape(layer.Title()) + "\", colour bar \"" +
                     escape(layer.ColourBarLabel()) + "\"";
  if (c.components > 1) text += " (one layer per component)";
  switch (layer.values()) {
    case LayerValues::kInteger:
      text += ", levels: the integers";
      break;
    case LayerValues::kFraction:
      text += ", levels: k/n, n = ensemble.samples";
      break;
    case LayerValues::kContinuous:
      text += c.plot.unit_range ? ", continuous on [0, 1]" : ", continuous";
      break;
  }
  if (c.plot.threshold == LayerThreshold::kChaosThreshold)
    text += ", marks indicators.chaos_threshold";
  if (c.plot.threshold == LayerThreshold::kHalf) text += ", marks one half";
  if (c.plot.same_for_every_mu)
    text += "; the same for every \u03bc: drawn once, not per \u03bc panel";
  return text + ".";
}

// What the reference says of the opt-in layers, one sentence each.
std::string OptInParagraph() {
  std::string text;
  for (const LayerInfo& row : kLayerTable) {
    if (!row.opt_in) continue;
    const std::string name(row.name);
    if (row.layer == Layer::kEnergy) {
      text +=
          "The columns of the `energy` layer are in a result only when `ensemble.energy` has "
          "more than one value (an energy axis): then every cell and sample column has the "
          "dimension `energy` too. ";
      continue;
    }
    if (row.layer == Layer::kTimeScale) {
      text +=
          "The column of the `time_scale` layer is in a result only with "
          "`ensemble.scale_time = true`. ";
      continue;
    }
    text += "The columns of the `";
    text += name;
    text +=
        "` layer are opt-in: they are in atlas.csv, atlas.nc and the manifest's `columns` "
        "only when `layers.";
    text += name;
    text +=
        " = true` (off by default), and a reader takes a result without them for one that "
        "did not compute them. ";
  }
  if (!text.empty()) text.back() = '\n';
  return text.empty() ? text : text + "\n";
}

}  // namespace

std::string SchemaMarkdown() {
  auto dims = [](const ColumnDescriptor& c) {
    std::string d;
    switch (c.extent) {
      case Extent::kPanel:
        d = "panel";
        break;
      case Extent::kAlongX:
        d = "x";
        break;
      case Extent::kAlongY:
        d = "y";
        break;
      case Extent::kCell:
        d = "panel, [energy,] y, x";
        break;
      case Extent::kSample:
        d = "panel, [energy,] y, x, sample";
        break;
      case Extent::kAlongEnergy:
        d = "energy";
        break;
      case Extent::kSlice:
        d = "panel, energy";
        break;
      case Extent::kCellOverEnergy:
        d = "panel, y, x";
        break;
    }
    if (c.components > 1) d += ", component";
    return d;
  };
  auto csv_names = [](const ColumnDescriptor& c) {
    if (!InCsv(c)) return std::string("—");
    std::string names;
    for (int k = 0; k < c.components; ++k) {
      names += (k ? ", `" : "`") + ComponentName(c, k) + "`";
    }
    return names;
  };
  auto escape = [](std::string_view text) {
    std::string out;
    for (char ch : text) {
      if (ch == '|')
        out += "\\|";
      else if (ch == '*' || ch == '<' || ch == '>')
        out += std::string("\\") + ch;
      else
        out += ch;
    }
    return out;
  };
  std::string md =
      "<!-- Generated by `atlas schema --markdown` from sweep/config/result_schema.h; do not edit. "
      "-->\n"
      "# Output columns\n\n"
      "Every value of a result directory, from the one table the program writes and reads them "
      "by. `atlas.csv` has one row per panel and cell (panel-major, then j, then i) with the "
      "per-panel and per-cell values; `atlas.nc` (netCDF-4, CF conventions) has all of them, "
      "the per-sample values of each cell's ensemble included, on the dimensions `panel`, `y`, "
      "`x`, `sample` and `component`.\n\n"
      "Types: `float64` (CSV `%.17g`, reads back bit for bit; `nan` where missing), `int32` "
      "(`nan` in the CSV and the fill value in atlas.nc where missing), `category` (CSV: the "
      "word; atlas.nc: the code with `flag_values`/`flag_meanings`), `flags` (CSV: the reasons; "
      "atlas.nc: a bit mask with `flag_masks`/`flag_meanings`). The layer says what fills the "
      "value (a layer switched off in `[layers]` leaves its values missing; an opt-in layer "
      "off leaves its columns out, below). The numbers are "
      "in the model's units (docs/model.md): time in t0 = sqrt(I1/|mu|), rates in 1/t0, "
      "energies and torques in |mu|, curvatures in 1/I1, as the shipped configs (I1 = 1, "
      "|mu| = 1) write the body; atlas.nc's `units` is 1 (dimensionless) and its `comment`, "
      "the definition below, names the unit.\n\n"
      "Every per-cell number (type `float64` or `int32` on `panel, y, x`; by component, as its "
      "CSV columns) can be drawn as a layer of the atlas (`render.layers`, data/config.md), "
      "with the title, colour-bar label and unit its row states under *Atlas layer*, and its "
      "levels: a layer of levels (integers, or k/n of the ensemble) whose values all lie on "
      "them gets a discrete colour bar (data/config.md, `[render]`). The index and coordinate "
      "columns and the text columns (`regime`, `status`) cannot be drawn.\n\n";
  // Appended piece by piece: GCC 12's false -Wrestrict on a literal + std::string.
  md += OptInParagraph();
  md +=
      "| name | CSV columns | netCDF dimensions | type | layer | units | definition |\n"
      "|---|---|---|---|---|---|---|\n";
  for (const ColumnDescriptor& c : kResultColumns) {
    std::string definition = escape(c.description);
    if (!c.flags.empty()) {
      definition += " Values:";
      for (const FlagMeaning& f : c.flags) {
        definition.append(" ").append(std::to_string(f.value)).append(" `").append(f.meaning);
        definition.append("` (").append(escape(f.description)).append(");");
      }
      definition.back() = '.';
    }
    if (c.skewed) {
      definition +=
          " *Skewed*: a few chaotic samples lie far above the regular ones, so the "
          "interval of its mean is a bootstrap one.";
    }
    if (IsDrawable(c)) definition += " " + LayerDocumentation(c, escape);
    std::string layer(LayerName(c.layer));
    if (c.layer == Layer::kEnergy) {
      layer += " (only with an energy axis)";
    } else if (c.layer == Layer::kTimeScale) {
      layer += " (only when `ensemble.scale_time = true`)";
    } else if (IsOptIn(c.layer)) {
      const std::string name = layer;
      layer += " (only when `layers.";
      layer += name;
      layer += " = true`)";
    }
    md += "| `" + std::string(c.name) + "` | " + csv_names(c) + " | " + dims(c) + " | " +
          std::string(ValueTypeName(c.type)) + " | " + layer + " | " +
          (c.units.empty() ? "—" : std::string(c.units)) + " | **" + escape(c.long_name) + ".** " +
          definition + " |\n";
  }
  return md;
}

}  // namespace atlas
