#include "sweep/results/result.h"

#include <gtest/gtest.h>
#include <netcdf.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "files/digest.h"
#include "files/owned_files.h"
#include "sweep/evaluation/cell.h"
#include "sweep/results/cell_codec.h"
#include "sweep/results/netcdf_io.h"
#include "tests/sweep/planted_link.h"

namespace atlas {
namespace {

namespace fs = std::filesystem;

fs::path FreshDirectory(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("atlas-result-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// 1 panel of 3 × 2 cells with hand-set values: cell k has mle_mean = k/8.
SweepConfig SmallConfig() {
  SweepConfig config;
  config.x = {0.5, 1.5};
  config.y = {0.25, 0.75};
  config.nx = 3;
  config.ny = 2;
  config.mu = {Vec3(1, 0, 0)};
  config.samples = 2;
  return config;
}

CellResult Cell(const SweepConfig& config, int i, int j) {
  CellResult cell(config.samples, ResultColumnsOf(config));
  cell.Set(Col("panel"), 0);
  for (int k = 0; k < 3; ++k) cell.Set(Col("mu"), k, config.mu[0][k]);
  cell.Set(Col("i"), i);
  cell.Set(Col("j"), j);
  cell.Set(Col("x"), GridX(config, i));
  cell.Set(Col("y"), GridY(config, j));
  cell.Set(Col("physical"), 1);
  cell.Set(Col("regime"), 0);
  cell.Set(Col("status"), 0);
  cell.Set(Col("mle_mean"), (j * 3 + i) / 8.0);
  return cell;
}

void WriteSmallResult(const fs::path& dir, const SweepConfig& config) {
  ResultWriter writer(dir.string(), config);
  for (int j = 0; j < config.ny; ++j) {
    for (int i = 0; i < config.nx; ++i) writer.Append(Cell(config, i, j));
  }
  writer.Commit({{"version", "test"}});
}

// `csv` as the atlas.csv of `config`, with a manifest that matches it
// (size and digest): what a hand-edited result with a rewritten manifest is.
void WriteHandMadeResult(const fs::path& dir, const SweepConfig& config, const std::string& csv) {
  std::ofstream(dir / "atlas.csv", std::ios::binary) << csv;
  const nlohmann::json manifest = {
      {"result_schema", Hex64(SchemaDigest())},
      {"config_hash", Hex64(ConfigHash(config))},
      {"config_toml", CanonicalToml(config)},
      {"cells", config.CellCount()},
      {"files",
       {{"atlas.csv", {{"bytes", csv.size()}, {"fnv1a64", Hex64(Fnv1a64(csv))}}},
        {"atlas.nc", {{"bytes", csv.size()}, {"fnv1a64", Hex64(Fnv1a64(csv))}}}}}};
  std::ofstream(dir / "atlas.nc", std::ios::binary) << csv;
  std::ofstream(dir / "manifest.json") << manifest.dump();
}

std::string Problem(const fs::path& dir) {
  VerifiedResult result;
  std::string problem;
  return VerifyResult(dir.string(), &result, &problem) ? "ok" : problem;
}

std::string Slurp(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(file), {});
}

TEST(Result, WrittenResultVerifiesAndLoads) {
  const fs::path dir = FreshDirectory("ok");
  const SweepConfig config = SmallConfig();
  WriteSmallResult(dir, config);
  EXPECT_EQ(Problem(dir), "ok");
  const ResultTable table = LoadResult(dir.string());
  EXPECT_EQ(table.cells(), 6);
  EXPECT_EQ(table.Get(Col("mle_mean"), {.panel = 0, .i = 2, .j = 1}),
            5 / 8.0);                                                 // cell (2, 1): k = 5
  EXPECT_EQ(table.Get(Col("x"), {.panel = 0, .i = 1, .j = 0}), 1.0);  // the middle of [0.5, 1.5]
  EXPECT_EQ(Slurp(dir / "config.toml"), CanonicalToml(config));
  // figures.json is named, without a size or digest: a render rewrites it,
  // never the manifest, and whatever it holds, the result verifies.
  const nlohmann::json manifest = nlohmann::json::parse(Slurp(dir / "manifest.json"));
  EXPECT_EQ(manifest["companions"], nlohmann::json::array({"figures.json"}));
  EXPECT_FALSE(manifest["files"].contains("figures.json"));
  std::ofstream(dir / "figures.json") << "not a record";
  EXPECT_EQ(Problem(dir), "ok");
  fs::remove_all(dir);
}

// GALI, an opt-in layer: its columns are in atlas.csv, atlas.nc and the
// manifest's schema only when the config computes it, and a result without
// them reads back with them missing.
TEST(Result, AnOptInLayersColumnsAreWrittenOnlyWhenComputed) {
  for (const bool gali : {false, true}) {
    const fs::path dir = FreshDirectory(gali ? "gali-on" : "gali-off");
    SweepConfig config = SmallConfig();
    config.gali_layer = gali;
    ResultWriter writer(dir.string(), config);
    for (int j = 0; j < config.ny; ++j) {
      for (int i = 0; i < config.nx; ++i) {
        CellResult cell = Cell(config, i, j);
        cell.Set(Col("gali_aligned_fraction"), 0.5);  // written only where computed
        writer.Append(cell);
      }
    }
    writer.Commit({{"version", "test"}});
    const ResultColumns columns = gali ? ResultColumns().Add(Layer::kGali) : ResultColumns();
    EXPECT_EQ(ResultColumnsOf(config), columns);
    const std::string csv = Slurp(dir / "atlas.csv");
    EXPECT_EQ(csv.substr(0, csv.find('\n')), CsvHeader(columns));
    EXPECT_EQ(csv.find("gali") != std::string::npos, gali);
    const nlohmann::json manifest = nlohmann::json::parse(Slurp(dir / "manifest.json"));
    EXPECT_EQ(manifest["result_schema"], Hex64(SchemaDigest(columns)));
    int ncid = -1, varid = -1;
    ASSERT_EQ(nc_open((dir / "atlas.nc").c_str(), NC_NOWRITE, &ncid), NC_NOERR);
    EXPECT_EQ(nc_inq_varid(ncid, "gali_aligned_fraction", &varid) == NC_NOERR, gali);
    EXPECT_EQ(nc_inq_varid(ncid, "sample_gali", &varid) == NC_NOERR, gali);
    nc_close(ncid);
    EXPECT_EQ(Problem(dir), "ok");
    const ResultTable table = LoadResult(dir.string());
    EXPECT_EQ(table.columns(), columns);
    const double read = table.Get(Col("gali_aligned_fraction"), {.panel = 0, .i = 1, .j = 1});
    EXPECT_TRUE(gali ? read == 0.5 : std::isnan(read)) << read;
    // The rest as without GALI.
    EXPECT_EQ(table.Get(Col("mle_mean"), {.panel = 0, .i = 2, .j = 1}), 5 / 8.0);
    const CellResult cell = LoadResultCell(dir.string(), {.panel = 0, .i = 1, .j = 1});
    EXPECT_EQ(cell.columns(), columns);
    EXPECT_TRUE(gali ? cell.Get(Col("gali_aligned_fraction")) == 0.5
                     : std::isnan(cell.Get(Col("gali_aligned_fraction"))));
    fs::remove_all(dir);
  }
}

// A text attribute of a variable of atlas.nc; "" if it has none.
std::string TextAttribute(int ncid, const char* variable, const char* name) {
  int varid = 0;
  std::size_t length = 0;
  if (nc_inq_varid(ncid, variable, &varid) != NC_NOERR) return "";
  if (nc_inq_attlen(ncid, varid, name, &length) != NC_NOERR) return "";
  std::string text(length, '\0');
  if (nc_get_att_text(ncid, varid, name, text.data()) != NC_NOERR) return "";
  return text;
}

TEST(Result, AtlasNcKeepsItsNumbersDimensionlessAndNamesTheUnitInTheComment) {
  const fs::path dir = FreshDirectory("units");
  SweepConfig config = SmallConfig();
  config.gali_layer = true;  // its alignment time is the table's one time
  WriteSmallResult(dir, config);
  int ncid = 0;
  ASSERT_EQ(nc_open((dir / "atlas.nc").c_str(), NC_NOWRITE, &ncid), NC_NOERR);
  // The model's units of docs/model.md: a rate, a time, an energy and a
  // count, each "1" for netCDF, its unit in words in its comment.
  const char* const kUnits[][2] = {{"mle_mean", "Unit: 1/t0, t0 = sqrt(I1/|mu|)"},
                                   {"sample_mle", "Unit: 1/t0, t0 = sqrt(I1/|mu|)"},
                                   {"gali_alignment_time_mean", "Unit: t0 = sqrt(I1/|mu|)"},
                                   {"energy_drift_max", "Unit: |mu|,"},
                                   {"n_ok", ""}};
  for (const auto& [variable, unit] : kUnits) {
    EXPECT_EQ(TextAttribute(ncid, variable, "units"), "1") << variable;
    const std::string comment = TextAttribute(ncid, variable, "comment");
    EXPECT_EQ(comment, kResultColumns[FindColumn(variable)->index].description) << variable;
    if (*unit != '\0') {
      EXPECT_NE(comment.find(unit), std::string::npos) << variable << ": " << comment;
    } else {
      EXPECT_EQ(comment.find("Unit:"), std::string::npos) << variable << ": " << comment;
    }
  }
  EXPECT_EQ(nc_close(ncid), NC_NOERR);
  fs::remove_all(dir);
}

// A truncated, an altered, a replaced and a deleted atlas.csv: each refused
// with one line naming the file.
TEST(Result, DamagedResultFilesAreRefusedNamingTheFile) {
  const fs::path dir = FreshDirectory("damaged");
  const SweepConfig config = SmallConfig();
  WriteSmallResult(dir, config);
  const std::string csv = Slurp(dir / "atlas.csv");
  auto expect = [&](const std::string& contents, const std::string& words) {
    std::ofstream(dir / "atlas.csv", std::ios::binary) << contents;
    const std::string problem = Problem(dir);
    EXPECT_NE(problem.find((dir / "atlas.csv").string()), std::string::npos) << problem;
    EXPECT_NE(problem.find(words), std::string::npos) << problem;
    EXPECT_EQ(problem.find('\n'), std::string::npos) << problem;
    EXPECT_THROW(LoadResult(dir.string()), ResultError);
  };
  expect(csv.substr(0, csv.size() - 10), "truncated or replaced");
  std::string altered = csv;
  altered[csv.size() - 3] = altered[csv.size() - 3] == '0' ? '1' : '0';
  expect(altered, "altered since it was written");
  fs::remove(dir / "atlas.csv");
  EXPECT_NE(Problem(dir).find("missing"), std::string::npos) << Problem(dir);
  fs::remove_all(dir);
}

// A manifest of another config, another schema, or none at all.
TEST(Result, ForeignOrMalformedManifestsAreRefused) {
  const fs::path dir = FreshDirectory("foreign");
  const SweepConfig config = SmallConfig();
  WriteSmallResult(dir, config);
  const std::string manifest = Slurp(dir / "manifest.json");
  auto with = [&](const std::string& from, const std::string& to) {
    std::string text = manifest;
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    std::ofstream(dir / "manifest.json") << text;
    return Problem(dir);
  };
  EXPECT_NE(with("\"result_schema\": \"", "\"result_schema\": \"0").find("another result schema"),
            std::string::npos);
  EXPECT_NE(with("\"cells\": 6", "\"cells\": 7").find("cell count"), std::string::npos);
  EXPECT_NE(with("nx = 3", "nx = 4").find("config_hash"), std::string::npos);
  std::ofstream(dir / "manifest.json") << "{ not json";
  EXPECT_NE(Problem(dir).find("not valid JSON"), std::string::npos);
  fs::remove(dir / "manifest.json");
  EXPECT_NE(Problem(dir).find("not a finished result"), std::string::npos);
  // A directory opens as an ifstream and reads as "not valid JSON".
  fs::create_directory(dir / "manifest.json");
  EXPECT_EQ(Problem(dir),
            (dir / "manifest.json").string() + ": is a directory, not a regular file");
  fs::remove_all(dir);
}

// The reader never takes the grid from the file: an atlas.nc whose x
// coordinate is not the config's centre, or that belongs to another
// config, is refused, though the manifest was rewritten to match it.
TEST(Result, AtlasNcMustHoldTheConfigsGrid) {
  const fs::path dir = FreshDirectory("grid");
  const SweepConfig config = SmallConfig();
  WriteSmallResult(dir, config);
  const fs::path nc = dir / "atlas.nc";
  auto rewrite_manifest = [&] {
    nlohmann::json manifest = nlohmann::json::parse(Slurp(dir / "manifest.json"));
    const std::string bytes = Slurp(nc);
    manifest["files"]["atlas.nc"] = {{"bytes", bytes.size()}, {"fnv1a64", Hex64(Fnv1a64(bytes))}};
    std::ofstream(dir / "manifest.json") << manifest.dump();
  };
  auto load_error = [&] {
    try {
      LoadResult(dir.string());
    } catch (const ResultError& e) {
      return std::string(e.what());
    }
    return std::string("loaded");
  };
  EXPECT_EQ(load_error(), "loaded");
  int ncid = -1, varid = -1;
  ASSERT_EQ(nc_open(nc.c_str(), NC_WRITE, &ncid), NC_NOERR);
  ASSERT_EQ(nc_inq_varid(ncid, "x", &varid), NC_NOERR);
  const std::size_t at = 1;
  const double off_centre = std::nextafter(1.0, 2.0);  // x_1 = 1 is the centre
  ASSERT_EQ(nc_put_var1_double(ncid, varid, &at, &off_centre), NC_NOERR);
  ASSERT_EQ(nc_close(ncid), NC_NOERR);
  EXPECT_NE(Problem(dir).find("atlas.nc"), std::string::npos);  // size or digest changed
  rewrite_manifest();
  EXPECT_EQ(Problem(dir), "ok");
  EXPECT_NE(load_error().find("atlas.nc: x[1] is not the config's centre"), std::string::npos)
      << load_error();
  // Another config's atlas.nc in its place.
  SweepConfig other = config;
  other.seed = 9;
  const fs::path elsewhere = FreshDirectory("grid-other");
  WriteSmallResult(elsewhere, other);
  fs::copy_file(elsewhere / "atlas.nc", nc, fs::copy_options::overwrite_existing);
  rewrite_manifest();
  EXPECT_NE(load_error().find("atlas.nc: written by another configuration"), std::string::npos)
      << load_error();
  // And a file that is no netCDF at all.
  std::ofstream(nc, std::ios::binary) << "not netCDF";
  rewrite_manifest();
  EXPECT_NE(load_error().find("atlas.nc: not a readable netCDF file"), std::string::npos)
      << load_error();
  fs::remove_all(dir);
  fs::remove_all(elsewhere);
}

// A 712-byte file whose manifest claims a panel of 2¹⁵ × 2¹⁵ cells: refused
// before anything is allocated for them. (The largest grid a config may ask
// for: 2³⁰ cells is within the 2³¹ - 1 rows of atlas.csv, 64 tiles of 4096²
// within a directory's tiles, and 100 steps per orbit keeps the work far
// below CPU-years; a bigger claim is refused by the config reader first.)
TEST(Result, AHugeGridInASmallFileIsRefusedBeforeAllocating) {
  const fs::path dir = FreshDirectory("huge");
  SweepConfig config = SmallConfig();
  config.nx = config.ny = 1 << 15;
  config.tile = 4096;
  config.dt = config.time / 100;
  const std::string csv(712, 'x');
  WriteHandMadeResult(dir, config, csv);
  try {
    LoadResult(dir.string());
    FAIL() << "no ResultError";
  } catch (const ResultError& e) {
    EXPECT_NE(std::string(e.what()).find("712 bytes cannot hold the 1073741824 cells"),
              std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
}

// The commit protocol: a writer started over a finished result removes its
// manifest before it writes anything, so a kill at any later moment (here:
// the writer dropped mid-way) leaves no result, never the new atlas.csv
// beside the old manifest; the old files stay and no temporary is left.
TEST(Result, AWriterStartedOverAResultLeavesNoResultUntilItCommits) {
  const fs::path dir = FreshDirectory("commit");
  const SweepConfig config = SmallConfig();
  WriteSmallResult(dir, config);
  const std::string old_csv = Slurp(dir / "atlas.csv");
  std::ofstream(dir / "atlas.png") << "old figure";
  {
    ResultWriter writer(dir.string(), config);
    EXPECT_FALSE(fs::exists(dir / "manifest.json"));
    EXPECT_FALSE(fs::exists(dir / "atlas.png"));  // the old result's figure goes too
    writer.Append(Cell(config, 0, 0));
  }
  EXPECT_NE(Problem(dir).find("not a finished result"), std::string::npos);
  EXPECT_EQ(Slurp(dir / "atlas.csv"), old_csv);
  for (const auto& entry : fs::directory_iterator(dir)) {
    EXPECT_FALSE(IsTemporaryName(entry.path().filename().string())) << entry.path();
  }
  fs::remove_all(dir);
}

// atlas.nc's temporary is created exclusively: a link planted at its
// predictable name is refused, not followed, and its target keeps its bytes
// (with NC_CLOBBER, HDF5 truncated the target through the link).
TEST(Result, ALinkAtTheNetcdfTemporarysNameIsNotFollowed) {
  const fs::path dir = FreshDirectory("planted");
  testing::ExpectALinkAtTheNextTemporaryIsRefused<std::runtime_error>(
      dir / "atlas.nc", [&] { netcdf::AtomicNetcdf file((dir / "atlas.nc").string()); });
  EXPECT_FALSE(fs::exists(dir / "atlas.nc"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace atlas
