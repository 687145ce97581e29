#include "sweep/config/result_schema.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <string>

#include "sweep/results/cell_codec.h"

namespace atlas {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The documented atlas.csv columns, in their order: a contract that new
// columns may only follow.
constexpr const char* kContractColumns =
    "panel,mu_1,mu_2,mu_3,i,j,x,y,physical,regime,ricci_1,ricci_2,ricci_3,scalar_curvature,"
    "n_staude,n_staude_stable,mle_mean,chaotic_fraction,megno_mean,fli_mean,rqa_det,rqa_lam,"
    "energy_drift_max,status";

TEST(ResultSchema, CsvHeaderStartsWithTheContractColumns) {
  for (const ResultColumns& columns : {ResultColumns(), ResultColumns::All()}) {
    const std::string header = CsvHeader(columns);
    EXPECT_EQ(header.substr(0, std::string(kContractColumns).size() + 1),
              std::string(kContractColumns) + ",");
    EXPECT_EQ(std::count(header.begin(), header.end(), ',') + 1, CsvColumnCount(columns));
  }
  // With every layer, every per-cell slot is one CSV column, per-sample ones none.
  EXPECT_EQ(CsvColumnCount(ResultColumns::All()), kCellSlots);
}

TEST(ResultSchema, AnOptInLayersColumnsAreThereOnlyWhenItIsComputed) {
  // Every column's layer has its row in kLayerTable (a layer without one
  // would be taken for one that is not opt-in).
  for (const ColumnDescriptor& c : kResultColumns) EXPECT_NE(LayerName(c.layer), "?") << c.name;
  // GALI and OFLI are the opt-in layers; the others, the contract's among
  // them, are not.
  EXPECT_TRUE(IsOptIn(Layer::kGali));
  EXPECT_TRUE(IsOptIn(Layer::kOfli));
  for (Layer layer :
       {Layer::kCell, Layer::kAnalytic, Layer::kBalance, Layer::kEnsemble, Layer::kIndicators}) {
    EXPECT_FALSE(IsOptIn(layer)) << LayerName(layer);
    EXPECT_TRUE(ResultColumns().Has(layer)) << LayerName(layer);
  }
  const ResultColumns without, with = ResultColumns().Add(Layer::kGali);
  EXPECT_FALSE(without.Has(Col("gali_aligned_fraction")));
  EXPECT_TRUE(with.Has(Col("sample_gali")));
  // GALI's per-cell columns: gali_aligned_fraction, gali_alignment_time_mean,
  // the fraction's Wilson bounds and the time's standard error, in table order.
  const std::string gali =
      ",gali_aligned_fraction,gali_alignment_time_mean,gali_aligned_fraction_lower,"
      "gali_aligned_fraction_upper,gali_alignment_time_mean_se";
  EXPECT_EQ(CsvHeader(without).find("gali"), std::string::npos);
  EXPECT_EQ(CsvHeader(with), CsvHeader(without) + gali);  // they are the last per-cell rows
  EXPECT_EQ(CsvColumnCount(with) - CsvColumnCount(without), 5);
  // A tile's cell: those 5 doubles, and per sample sample_gali and
  // sample_gali_alignment_time (8 bytes each) and sample_gali_aligned (an
  // int32, 4): 5·8 + 3·20 = 100 bytes more at 3 samples.
  EXPECT_EQ(EncodedCellSize(3, with) - EncodedCellSize(3, without), 100u);
  EXPECT_NE(SchemaDigest(with), SchemaDigest(without));
  EXPECT_EQ(SchemaDigest(), SchemaDigest(without));
  // A cell of the default columns writes no GALI value, even one that is set.
  CellResult cell(1);
  cell.Set(Col("gali_aligned_fraction"), 0.25);
  const std::string row = FormatCsvRow(cell);
  EXPECT_EQ(std::count(row.begin(), row.end(), ',') + 1, CsvColumnCount(without));
  std::string bytes;
  EncodeCell(cell, &bytes);
  EXPECT_EQ(bytes.size(), EncodedCellSize(1, without));
}

TEST(ResultSchema, NamesAreUniqueAndEveryColumnIsDescribed) {
  std::set<std::string_view> names;
  for (const ColumnDescriptor& c : kResultColumns) {
    EXPECT_TRUE(names.insert(c.name).second) << c.name;
    EXPECT_FALSE(c.long_name.empty()) << c.name;
    EXPECT_FALSE(c.description.empty()) << c.name;
    const bool flags = c.type == ValueType::kCategory || c.type == ValueType::kFlagMask;
    EXPECT_EQ(flags, !c.flags.empty()) << c.name;
    EXPECT_EQ(flags, c.units.empty()) << c.name;  // CF: flag variables carry no units
  }
  // Col() resolves at compile time to the row of that name.
  static_assert(kResultColumns[Col("mle_mean").index].name == "mle_mean");
  static_assert(SlotOf(Col("panel")) == 0 && SlotOf(Col("mu")) == 1 && SlotOf(Col("i")) == 4);
}

// A cell with every kind of value survives the binary codec bit for bit:
// NaN, −0, a 17-digit double, missing and present integers, categories and
// flag masks.
TEST(ResultSchema, BinaryCodecRoundTripsEveryBit) {
  CellResult cell(3, ResultColumns::All());
  cell.Set(Col("panel"), 1);
  cell.Set(Col("x"), 0.1 + 0.2);
  cell.Set(Col("y"), -0.0);
  cell.Set(Col("regime"), CategoryCode(Col("regime"), "goryachev_chaplygin"));
  cell.Set(Col("status"), FlagBit(Col("status"), "balance_off") | FlagBit(Col("status"), "blowup"));
  cell.Set(Col("n_staude"), 2147483647);  // the largest int32
  cell.SetSample(Col("omega_0"), 2, 1, 1e-300);
  cell.SetSample(Col("sample_status"), 1, 2);
  std::string bytes;
  EncodeCell(cell, &bytes);
  ASSERT_EQ(bytes.size(), EncodedCellSize(3, ResultColumns::All()));
  std::size_t offset = 0;
  CellResult back;
  std::string error;
  ASSERT_TRUE(DecodeCell(bytes, &offset, 3, ResultColumns::All(), &back, &error)) << error;
  EXPECT_EQ(offset, bytes.size());
  for (std::size_t k = 0; k < cell.cell_slots().size(); ++k) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(cell.cell_slots()[k]),
              std::bit_cast<std::uint64_t>(back.cell_slots()[k]))
        << "slot " << k;
  }
  for (std::size_t k = 0; k < cell.sample_slots().size(); ++k) {
    const double a = cell.sample_slots()[k], b = back.sample_slots()[k];
    EXPECT_TRUE((std::isnan(a) && std::isnan(b)) ||
                std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b))
        << "sample slot " << k;
  }
  EXPECT_TRUE(std::signbit(back.Get(Col("y"))));
  EXPECT_TRUE(std::isnan(back.Get(Col("n_staude_stable"))));  // missing stays missing
}

TEST(ResultSchema, CodecRefusesValuesOutsideTheirType) {
  CellResult cell(1);
  cell.Set(Col("regime"), 99);  // no such regime
  std::string bytes;
  EXPECT_THROW(EncodeCell(cell, &bytes), std::logic_error);
  cell.Set(Col("regime"), 0);
  cell.Set(Col("n_ok"), 0.5);  // not an integer
  EXPECT_THROW(EncodeCell(cell, &bytes), std::logic_error);
  cell.Set(Col("n_ok"), 1);
  bytes.clear();
  EncodeCell(cell, &bytes);
  // The regime's int32 sits after panel (4 bytes), μ (24), i, j (8), x, y
  // (16) and physical (4): byte 56. A code 99 written there is refused.
  bytes[56] = 99;
  std::size_t offset = 0;
  CellResult back;
  std::string error;
  EXPECT_FALSE(DecodeCell(bytes, &offset, 1, {}, &back, &error));
  EXPECT_NE(error.find("'regime'"), std::string::npos) << error;
  offset = 0;
  EXPECT_FALSE(DecodeCell(bytes.substr(0, 10), &offset, 1, {}, &back, &error));
  EXPECT_EQ(error, "truncated cell");
  // INT32_MIN (bytes 00 00 00 80) as the panel, the int32 at byte 0: below
  // the missing value, so no encodable integer. The tile fuzzer found a
  // decoder that took it and an encoder that then threw on it.
  bytes[56] = 0;
  bytes[0] = bytes[1] = bytes[2] = 0;
  bytes[3] = static_cast<char>(0x80);
  offset = 0;
  EXPECT_FALSE(DecodeCell(bytes, &offset, 1, {}, &back, &error));
  EXPECT_NE(error.find("'panel'"), std::string::npos) << error;
  // One above it is the missing value and decodes to NaN.
  bytes[0] = 1;
  offset = 0;
  ASSERT_TRUE(DecodeCell(bytes, &offset, 1, {}, &back, &error)) << error;
  EXPECT_TRUE(std::isnan(back.Get(Col("panel"))));
}

TEST(ResultSchema, StatusTextListsTheReasonsWithTheirCounts) {
  CellResult cell(4);
  cell.Set(Col("status"), 0);
  EXPECT_EQ(StatusText(cell), "ok");
  cell.Set(Col("status"), FlagBit(Col("status"), "off_surface") |
                              FlagBit(Col("status"), "analytic_off") |
                              FlagBit(Col("status"), "balance_unmatched_starts"));
  cell.Set(Col("n_off_surface"), 3);
  cell.Set(Col("balance_unmatched_starts"), 2);
  // The order is the table's, whatever order the bits were set in.
  EXPECT_EQ(StatusText(cell), "analytic:off;balance:unmatched_starts=2;off_surface:3/4");
}

// The row's text for each type: %.17g doubles (17 digits where needed),
// integers, "nan" for missing, the category's word, the status reasons.
TEST(ResultSchema, CsvRowWritesEachTypeAsDocumented) {
  CellResult cell(4);
  cell.Set(Col("panel"), 1);
  for (int k = 0; k < 3; ++k) cell.Set(Col("mu"), k, k == 0 ? 1.0 : 0.0);
  cell.Set(Col("i"), 3);
  cell.Set(Col("j"), 2);
  cell.Set(Col("x"), 0.1 + 0.2);
  cell.Set(Col("y"), 0.5);
  cell.Set(Col("physical"), 0);
  cell.Set(Col("regime"), CategoryCode(Col("regime"), "lagrange"));
  cell.Set(Col("n_blowup"), 1);
  cell.Set(Col("status"), FlagBit(Col("status"), "blowup"));
  const std::string row = FormatCsvRow(cell);
  EXPECT_EQ(row.substr(0, row.find(",nan")), "1,1,0,0,3,2,0.30000000000000004,0.5,0,lagrange");
  // n_staude is missing; the status comes after energy_drift_max.
  EXPECT_NE(row.find(",lagrange,nan,nan,nan,nan,nan,"), std::string::npos) << row;
  EXPECT_NE(row.find(",nan,blowup:1/4,nan,1,nan,"), std::string::npos) << row;
  EXPECT_EQ(std::count(row.begin(), row.end(), ',') + 1, CsvColumnCount(ResultColumns()));
}

TEST(ResultSchema, CellResultRefusesTheWrongExtent) {
  CellResult cell(2);
  EXPECT_THROW(cell.Get(Col("sample_mle")), std::logic_error);
  EXPECT_THROW(cell.GetSample(Col("mle_mean"), 0), std::logic_error);
  EXPECT_THROW(cell.GetSample(Col("sample_mle"), 2), std::logic_error);  // samples 0 and 1
  EXPECT_THROW(cell.Get(Col("mu"), 3), std::logic_error);
  EXPECT_TRUE(std::isnan(cell.Get(Col("mu"), 2)));
}

// The colour bars name the model's units (docs/model.md) as symbols, never
// as words, and each row's definition (atlas.nc's comment) names the same
// unit its colour bar prints.
TEST(ResultSchema, LabelsAndDefinitionsNameTheModelsUnits) {
  auto label = [](std::string_view name) {
    std::string why;
    return FindDrawableLayer(name, &why)->ColourBarLabel();
  };
  EXPECT_EQ(label("mle_mean"), "mean MLE \u27e8\u03bb\u27e9 (t\u2080\u207b\u00b9)");
  EXPECT_EQ(label("mle_std"), "standard deviation of MLE (t\u2080\u207b\u00b9)");
  EXPECT_EQ(label("mle_mean_upper"), "upper bound (t\u2080\u207b\u00b9)");
  EXPECT_EQ(label("gali_alignment_time_mean"), "mean alignment time (t\u2080)");
  EXPECT_EQ(label("gali_alignment_time_mean_se"), "standard error (t\u2080)");
  EXPECT_EQ(label("energy_drift_max"), "max |H(t) \u2212 H(0)| (units of |\u03bc|)");
  // The unit a colour bar prints, and what the definition says of it.
  const std::pair<std::string_view, std::string_view> kUnits[] = {
      {"t\u2080\u207b\u00b9", "Unit: 1/t0, t0 = sqrt(I1/|mu|)"},
      {"t\u2080", "Unit: t0 = sqrt(I1/|mu|)"},
      {"units of |\u03bc|", "Unit: |mu|,"},
  };
  int rates = 0;
  for (const DrawableLayer& layer : DrawableLayers()) {
    const ColumnDescriptor& c = layer.column.descriptor();
    const std::string text = layer.ColourBarLabel();
    for (std::string_view word : {"1/t)", " (t)", "(energy)"})
      EXPECT_EQ(text.find(word), std::string::npos) << layer.name << ": " << text;
    for (const auto& [unit, definition] : kUnits) {
      EXPECT_EQ(c.plot.unit == unit, c.description.find(definition) != std::string_view::npos)
          << layer.name << ": colour bar '" << text << "', definition '" << c.description << "'";
    }
    rates += c.plot.unit == kUnits[0].first;
  }
  // mle_mean, its 4 spreads (std, q1, median, q3) and its 2 bootstrap bounds.
  EXPECT_EQ(rates, 7);
  // The per-sample values name theirs too (atlas.nc only: no colour bar).
  EXPECT_NE(kResultColumns[Col("sample_mle").index].description.find(kUnits[0].second),
            std::string_view::npos);
  EXPECT_NE(
      kResultColumns[Col("sample_gali_alignment_time").index].description.find(kUnits[1].second),
      std::string_view::npos);
  EXPECT_NE(kResultColumns[Col("sample_energy_drift").index].description.find(kUnits[2].second),
            std::string_view::npos);
}

// The rows the atlas draws once for every μ are the functions of the
// moments alone: the Milnor curvatures (the whole analytic layer) and the
// triangle inequality; every other drawable row depends on μ or on the
// ensemble (which is drawn on the energy surface of the panel's μ).
TEST(ResultSchema, TheRowsTheSameForEveryMuAreThoseOfTheMomentsAlone) {
  std::set<std::string_view> once;
  for (const ColumnDescriptor& c : kResultColumns) {
    if (c.plot.same_for_every_mu) {
      EXPECT_TRUE(IsDrawable(c)) << c.name;
      once.insert(c.name);
    }
    if (c.layer == Layer::kAnalytic) {
      EXPECT_TRUE(c.plot.same_for_every_mu) << c.name;
    }
  }
  EXPECT_EQ(once, (std::set<std::string_view>{"physical", "ricci", "scalar_curvature"}));
}

// docs/output-columns.md is generated: it must be what the schema says now
// (regenerate with `build/bin/atlas schema --markdown > docs/output-columns.md`).
TEST(ResultSchema, DocsColumnTableIsTheGeneratedOne) {
  std::ifstream file(std::string(ATLAS_SOURCE_DIR) + "/docs/output-columns.md", std::ios::binary);
  ASSERT_TRUE(file) << "docs/output-columns.md is missing";
  const std::string committed((std::istreambuf_iterator<char>(file)), {});
  EXPECT_EQ(committed, SchemaMarkdown())
      << "regenerate: build/bin/atlas schema --markdown > docs/output-columns.md";
}

}  // namespace
}  // namespace atlas
