#include "sweep/config/config.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <string>

#include "files/digest.h"
#include "sweep/config/result_schema.h"  // CsvHeader, ResultColumns
#include "sweep/results/cell_codec.h"

namespace atlas {
namespace {

SweepConfig Load(const std::string& text, const std::vector<std::string>& overrides = {}) {
  SweepConfig config;
  std::string error;
  EXPECT_TRUE(LoadSweepConfig(text, "test.toml", overrides, &config, &error)) << error;
  return config;
}

std::string LoadError(const std::string& text, const std::vector<std::string>& overrides = {}) {
  SweepConfig config;
  std::string error;
  EXPECT_FALSE(LoadSweepConfig(text, "test.toml", overrides, &config, &error));
  return error;
}

// data/default.toml (embedded) and the struct's in-place defaults are the
// same config: two sources that must not drift apart.
TEST(SweepConfig, EmbeddedDefaultEqualsStructDefaults) {
  EXPECT_EQ(CanonicalToml(Load(std::string(DefaultConfigText()))), CanonicalToml(SweepConfig{}));
}

TEST(SweepConfig, CanonicalTextParsesBackToTheSameConfig) {
  SweepConfig config = Load("[grid]\nx = [0.3, 0.7]\nnx = 3\n[ensemble]\nenergy = 0.1\n");
  config.dt = 0.1 + 0.2;  // not a short decimal: the text must keep all 17 digits
  const std::string text = CanonicalToml(config);
  EXPECT_EQ(CanonicalToml(Load(text)), text);
  EXPECT_EQ(ConfigHash(Load(text)), ConfigHash(config));
}

TEST(SweepConfig, FileSetsKeysAndOverridesWin) {
  const SweepConfig config = Load("[grid]\nnx = 5\nny = 6\n[body]\nmu = [[0, 0, 2]]\n",
                                  {"grid.nx=16", "integration.integrator=dopri5"});
  EXPECT_EQ(config.nx, 16);  // the override beats the file's 5
  EXPECT_EQ(config.ny, 6);
  EXPECT_EQ(config.integrator, "dopri5");  // a bare word is a string
  ASSERT_EQ(config.mu.size(), 1u);
  EXPECT_EQ(config.mu[0], Vec3(0, 0, 2));
  EXPECT_EQ(config.seed, SweepConfig{}.seed);  // unset keys keep their defaults
}

// The truncated file ends inside the μ array that starts on line 3.
TEST(SweepConfig, TruncatedFileIsRejectedWithItsLine) {
  const std::string error = LoadError("[grid]\nnx = 4\n[body]\nmu = [[1.0, 0.0,");
  EXPECT_NE(error.find("test.toml:4"), std::string::npos) << error;
}

TEST(SweepConfig, UnknownKeyIsRejectedWithFileLineAndKey) {
  const std::string error = LoadError("[grid]\nnx = 4\n\nnz = 4\n");
  EXPECT_EQ(error, "test.toml:4: unknown key 'grid.nz' (did you mean 'grid.nx'?)");
}

// The nearest schema key within an edit distance of 2 (a third of the
// length for long keys): one insertion from grid.nx, a swap (2 edits) from
// grid.nx; 'grid.zzzzzz' is 5 or more edits from every key, so no guess.
TEST(SweepConfig, UnknownKeySuggestsTheNearestSchemaKey) {
  EXPECT_EQ(LoadError("", {"grid.nxx=3"}),
            "--set grid.nxx=3: unknown key 'grid.nxx' (did you mean 'grid.nx'?)");
  EXPECT_EQ(LoadError("[gird]\nnx = 4\n"),
            "test.toml:2: unknown key 'gird.nx' (did you mean 'grid.nx'?)");
  EXPECT_EQ(LoadError("[integration]\nintegrater = \"rk4\"\n"),
            "test.toml:2: unknown key 'integration.integrater' (did you mean "
            "'integration.integrator'?)");
  EXPECT_EQ(LoadError("[grid]\nzzzzzz = 1\n"), "test.toml:2: unknown key 'grid.zzzzzz'");
}

// A line break in --set would start TOML lines of its own: here a [body]
// table and a key no --set names.
TEST(SweepConfig, OverrideWithALineBreakIsRefused) {
  EXPECT_EQ(LoadError("", {"grid.nx=4\n[body]\nI1 = 2"}),
            "--set grid.nx=4\n[body]\nI1 = 2: a --set must be one line (it holds a line break)");
  EXPECT_EQ(LoadError("", {"grid.nx=4\r"}),
            "--set grid.nx=4\r: a --set must be one line (it holds a line break)");
}

TEST(SweepConfig, WrongTypeIsRejectedWithFileLineAndKey) {
  const std::string error = LoadError("[ensemble]\nsamples = \"eight\"\n");
  EXPECT_EQ(error, "test.toml:2: key 'ensemble.samples': expected an integer, got a string");
}

TEST(SweepConfig, OutOfRangeIsRejectedWithFileLineAndKey) {
  EXPECT_EQ(LoadError("[integration]\ndt = -0.5\n"),
            "test.toml:2: key 'integration.dt': must be > 0.0, got -0.5");
  EXPECT_EQ(LoadError("[grid]\nx = [2.0, 1.0]\n"),
            "test.toml:2: key 'grid.x': must satisfy 0 < min <= max, got [2.0, 1.0]");
  EXPECT_EQ(LoadError("[integration]\nintegrator = \"euler\"\n")
                .rfind("test.toml:2: key 'integration.integrator': unknown integrator 'euler'", 0),
            0u);
}

// |μ| = 1, so H = −2 < −|μ| leaves no point with ½⟨IΩ,Ω⟩ = H + ⟨μ,Γ⟩ > 0.
TEST(SweepConfig, EmptyEnergySurfaceIsRejectedAtTheEnergyKey) {
  const std::string error = LoadError("[body]\nmu = [[1, 0, 0]]\n[ensemble]\nenergy = -2\n");
  EXPECT_EQ(error.rfind("test.toml:4: key 'ensemble.energy': must exceed -|mu|", 0), 0u) << error;
}

TEST(SweepConfig, MeasureIsMicrocanonicalByDefaultAndNamesItsLeaf) {
  EXPECT_EQ(SweepConfig{}.measure, EnsembleMeasure::kMicrocanonical);
  EXPECT_EQ(Load("").measure, EnsembleMeasure::kMicrocanonical);
  EXPECT_EQ(Load("[ensemble]\nmeasure = \"legacy\"\n").measure, EnsembleMeasure::kLegacy);
  const SweepConfig leaf = Load("[ensemble]\nmeasure = \"leaf\"\narea = -0.25\n");
  EXPECT_EQ(leaf.measure, EnsembleMeasure::kLeaf);
  EXPECT_EQ(leaf.area, -0.25);
  // The canonical text has the area only on a leaf, and reads back.
  EXPECT_NE(CanonicalToml(leaf).find("measure = \"leaf\"\narea = -0.25\n"), std::string::npos);
  EXPECT_EQ(CanonicalToml(Load("")).find("area ="), std::string::npos);
  EXPECT_EQ(CanonicalToml(Load(CanonicalToml(leaf))), CanonicalToml(leaf));
  // Another measure is another run.
  EXPECT_NE(ConfigHash(Load("[ensemble]\nmeasure = \"legacy\"\n")), ConfigHash(Load("")));
}

TEST(SweepConfig, BadMeasureOrAreaIsRejectedWithFileLineAndKey) {
  EXPECT_EQ(LoadError("[ensemble]\nmeasure = \"uniform\"\n"),
            "test.toml:2: key 'ensemble.measure': unknown measure 'uniform' (known: "
            "microcanonical, leaf, legacy)");
  EXPECT_EQ(LoadError("[ensemble]\nmeasure = 3\n"),
            "test.toml:2: key 'ensemble.measure': expected a string, got an integer");
  // A leaf without its area: the measure's line.
  EXPECT_EQ(LoadError("[ensemble]\nseed = 2\nmeasure = \"leaf\"\n"),
            "test.toml:3: key 'ensemble.measure': \"leaf\" needs ensemble.area, the leaf's "
            "<I omega, gamma> = l");
  // An area with another measure (here the default): the area's line.
  EXPECT_EQ(LoadError("[ensemble]\narea = 0.5\n"),
            "test.toml:2: key 'ensemble.area': is the leaf of ensemble.measure = \"leaf\", not "
            "of \"microcanonical\"");
  EXPECT_EQ(LoadError("[ensemble]\nmeasure = \"leaf\"\narea = nan\n"),
            "test.toml:3: key 'ensemble.area': must be a number, got nan");
  EXPECT_EQ(LoadError("[ensemble]\nmeasure = \"leaf\"\narea = \"big\"\n"),
            "test.toml:3: key 'ensemble.area': expected a number, got a string");
  // The default grid's largest moment is I1 · 3.0 (x up to 3): at h = 1.5,
  // |μ| = 1 the leaf meets some surface only for ℓ² < 2 · 2.5 · 3 = 15.
  EXPECT_EQ(LoadError("[ensemble]\nmeasure = \"leaf\"\narea = 3.9\n"),
            "test.toml:3: key 'ensemble.area': l^2 = 15.2 must be below 2(h + |mu|) max(I) = 15 "
            "of panel 0 (the leaf misses the energy surface of every cell)");
  Load("[ensemble]\nmeasure = \"leaf\"\narea = 3.8\n");  // ℓ² = 14.44 < 15
  // An override names itself.
  EXPECT_EQ(LoadError("[ensemble]\nmeasure = \"leaf\"\narea = 1\n", {"ensemble.area=4"})
                .rfind("--set ensemble.area=4: key 'ensemble.area': l^2 = 16", 0),
            0u);
}

TEST(SweepConfig, OverrideErrorsNameTheOverride) {
  EXPECT_EQ(LoadError("", {"grid.nx=0"}),
            "--set grid.nx=0: key 'grid.nx': must be in [1, 1048576], got 0");
  EXPECT_EQ(LoadError("", {"nx"}), "--set nx: expected key=value");
}

// A directory opens as an ifstream on Linux and reads as empty text; without
// the check it would run the all-defaults config under the directory's name.
TEST(SweepConfig, DirectoryGivenAsConfigIsRejected) {
  SweepConfig config;
  std::string source, error;
  EXPECT_FALSE(LoadSweepConfigFile(ATLAS_SOURCE_DIR, {}, &config, &source, &error));
  EXPECT_EQ(error, std::string(ATLAS_SOURCE_DIR) + ": is a directory, not a regular file");
}

TEST(SweepConfig, MissingFileIsRejectedWithItsPath) {
  SweepConfig config;
  std::string source, error;
  EXPECT_FALSE(LoadSweepConfigFile("/nonexistent/atlas.toml", {}, &config, &source, &error));
  EXPECT_EQ(error,
            "/nonexistent/atlas.toml: cannot read the config file (No such file or directory)");
}

// Only a regular file is read: a FIFO would block the open for ever,
// /dev/zero would be read until memory runs out, a directory reads as empty.
TEST(SweepConfig, OnlyARegularFileOfBoundedSizeIsRead) {
  SweepConfig config;
  std::string source, error;
  EXPECT_FALSE(LoadSweepConfigFile("/dev/zero", {}, &config, &source, &error));
  EXPECT_EQ(error, "/dev/zero: is a character device, not a regular file");
  EXPECT_FALSE(LoadSweepConfigFile("/", {}, &config, &source, &error));
  EXPECT_EQ(error, "/: is a directory, not a regular file");
  const std::string big = ::testing::TempDir() + "/big-" + std::to_string(::getpid()) + ".toml";
  {
    std::ofstream file(big);
    file << "# " << std::string(kMaxConfigBytes, 'x') << "\n";  // a comment one byte too many
  }
  EXPECT_FALSE(LoadSweepConfigFile(big, {}, &config, &source, &error));
  // "# ", the comment and its newline: kMaxConfigBytes + 3 bytes.
  EXPECT_EQ(error, big + ": " + std::to_string(kMaxConfigBytes + 3) + " bytes, more than the " +
                       std::to_string(kMaxConfigBytes) + " such a file can hold");
  std::remove(big.c_str());
}

// A sweep whose tiles would not fit the int numbering, whose orbits ask for
// more steps than any plan would, or that would take CPU-years, is refused
// before anything is allocated, naming the key to change.
TEST(SweepConfig, SweepsBeyondTheLimitsAreRefusedNamingTheKey) {
  // 2 panels × (2^20)² cells in tiles of 1: 2.2e12 tiles (the int tile
  // numbering overflowed: SIGFPE, `plan` said 0 tiles).
  EXPECT_NE(LoadError("[grid]\nnx = 1048576\nny = 1048576\n[sweep]\ntile = 1\n")
                .find("key 'sweep.tile': the sweep would have 2.2e+12 tiles"),
            std::string::npos);
  // T/dt = 100/1e-18 = 1e20 steps (the step count's cast overflowed).
  EXPECT_NE(LoadError("[integration]\ntime = 100.0\ndt = 1e-18\n")
                .find("key 'integration.dt': time / dt = 100 / 1e-18 = 1e+20 steps"),
            std::string::npos);
  // The later of time and dt is named: here time, set by --set.
  EXPECT_NE(LoadError("", {"integration.time=1e12"}).find("key 'integration.time'"),
            std::string::npos);
  // 2 × 30 × 40 cells × 2^20 samples × 1000/0.02 steps = 1.26e14 > 1e14 steps
  // (dt set before time, so that time is the later key named).
  EXPECT_NE(LoadError("[ensemble]\nsamples = 1048576\n[integration]\ndt = 0.02\ntime = 1000\n")
                .find("key 'integration.time': cells x samples x time / dt = 2.52e+09 x 5e+04 = "
                      "1.26e+14 orbit steps"),
            std::string::npos);
  // The publication atlas is far inside: 3 × 119 × 79 × 16 × 40000 = 1.8e10 steps.
  SweepConfig config;
  std::string source, error;
  EXPECT_TRUE(LoadSweepConfigFile(std::string(ATLAS_SOURCE_DIR) + "/data/publication.toml", {},
                                  &config, &source, &error))
      << error;
}

// Numbers a double cannot hold are named for what they are, not "not a number".
TEST(SweepConfig, OutOfRangeSubnormalAndNanNumbersAreNamed) {
  EXPECT_EQ(LoadError("[integration]\ndt = 1e400\n"),
            "test.toml:2: '1e400' is out of range (beyond +-1.8e308)");
  EXPECT_NE(LoadError("", {"integration.dt=-1e400"}).find("--set integration.dt=-1e400: "),
            std::string::npos);
  EXPECT_NE(LoadError("", {"integration.dt=-1e400"}).find("is out of range"), std::string::npos);
  EXPECT_NE(LoadError("[integration]\ndt = 1e-310\n").find("is subnormal"), std::string::npos);
  EXPECT_EQ(LoadError("[integration]\ndt = nan\n"),
            "test.toml:2: key 'integration.dt': must be a number, got nan");
  EXPECT_EQ(LoadError("[integration]\ntime = -inf\n"),
            "test.toml:2: key 'integration.time': must be finite, got -inf");
}

TEST(SweepConfig, EveryKeyIsDocumented) {
  // data/config.md documents each key as a `table.key` entry.
  const std::string path = std::string(ATLAS_SOURCE_DIR) + "/data/config.md";
  std::FILE* file = std::fopen(path.c_str(), "r");
  ASSERT_NE(file, nullptr) << path;
  std::string doc;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, file)) > 0;) doc.append(buffer, n);
  std::fclose(file);
  for (const std::string& key : ConfigKeys()) {
    EXPECT_NE(doc.find("`" + key + "`"), std::string::npos) << key << " is not in data/config.md";
  }
}

TEST(SweepConfig, RenderWidthTakesAUnitAndChangesNoResultHash) {
  const SweepConfig base = Load("");
  // 180 mm = 180/25.4 in = 510.236… pt; 18 cm the same; 7 in = 504 pt.
  EXPECT_NEAR(Load("[render]\nwidth = \"180mm\"\n").render.width_pt, 180 / 25.4 * 72, 1e-9);
  EXPECT_NEAR(Load("[render]\nwidth = \"18cm\"\n").render.width_pt, 180 / 25.4 * 72, 1e-9);
  EXPECT_DOUBLE_EQ(base.render.width_pt, 504);
  // The figures' settings are not part of the result's identity.
  const SweepConfig redrawn =
      Load("[render]\nwidth = \"3.5in\"\ndpi = 600\nlimits = { mle_mean = [0.0, 0.3] }\n");
  EXPECT_EQ(ConfigHash(redrawn), ConfigHash(base));
  EXPECT_NE(CanonicalToml(redrawn), CanonicalToml(base));
  EXPECT_EQ(redrawn.render.limits.at("mle_mean"), std::make_pair(0.0, 0.3));
  // …and they read back from the canonical text.
  EXPECT_EQ(CanonicalToml(Load(CanonicalToml(redrawn))), CanonicalToml(redrawn));
}

TEST(SweepConfig, MaxMemoryTakesASizeAndChangesNoResultHash) {
  const SweepConfig base = Load("");
  EXPECT_EQ(base.max_memory, "auto");
  EXPECT_EQ(base.max_memory_bytes, 0);  // auto: decided by the run
  // 2 GiB = 2·2^30 bytes; 1.5 TiB = 1.5·2^40.
  EXPECT_EQ(Load("[sweep]\nmax_memory = \"2GiB\"\n").max_memory_bytes, 2.0 * (1 << 30));
  EXPECT_EQ(Load("[sweep]\nmax_memory = \"1.5TiB\"\n").max_memory_bytes, 1.5 * (1ll << 40));
  const SweepConfig budgeted = Load("", {"sweep.max_memory=512MiB"});
  EXPECT_EQ(budgeted.max_memory_bytes, 512.0 * (1 << 20));
  EXPECT_EQ(ConfigHash(budgeted), ConfigHash(base));
  EXPECT_EQ(CanonicalToml(Load(CanonicalToml(budgeted))), CanonicalToml(budgeted));
  // A result written before the key existed (its config_toml without the
  // line) keeps its hash: FNV-1a of that text up to [render], as it was.
  std::string old = CanonicalToml(base);
  const std::size_t line = old.find("max_memory = \"auto\"\n");
  ASSERT_NE(line, std::string::npos);
  old.erase(line, std::string("max_memory = \"auto\"\n").size());
  EXPECT_EQ(ConfigHash(Load(old)), Fnv1a64(old.substr(0, old.find("\n[render]\n"))));
  EXPECT_EQ(LoadError("[sweep]\nmax_memory = \"lots\"\n")
                .rfind("test.toml:2: key 'sweep.max_memory': expected \"auto\" or a size", 0),
            0u);
  EXPECT_EQ(LoadError("[sweep]\nmax_memory = 4096\n")
                .rfind("test.toml:2: key 'sweep.max_memory': expected \"auto\"", 0),
            0u);
  EXPECT_EQ(LoadError("[sweep]\nmax_memory = \"512KiB\"\n"),
            "test.toml:2: key 'sweep.max_memory': must be at least 1MiB, got 512KiB");
}

TEST(SweepConfig, BadRenderKeysNameTheKey) {
  SweepConfig config;
  std::string error;
  EXPECT_FALSE(
      LoadSweepConfig("[render]\nwidth = \"7 furlongs\"\n", "r.toml", {}, &config, &error));
  EXPECT_NE(error.find("r.toml:2: key 'render.width'"), std::string::npos) << error;
  EXPECT_FALSE(LoadSweepConfig("[render]\nlayers = [\"mle_mean\", \"fli\"]\n", "r.toml", {},
                               &config, &error));
  EXPECT_NE(error.find("'fli' is no column of the result, not a drawable layer"), std::string::npos)
      << error;
  EXPECT_FALSE(LoadSweepConfig("[render]\ncolormaps = { mle_mean = \"jet\" }\n", "r.toml", {},
                               &config, &error));
  EXPECT_NE(error.find("render.colormaps"), std::string::npos) << error;
  EXPECT_FALSE(LoadSweepConfig("[render]\nformats = [\"jpg\"]\n", "r.toml", {}, &config, &error));
  EXPECT_FALSE(LoadSweepConfig("[render]\npercentiles = [98, 2]\n", "r.toml", {}, &config, &error));
}

TEST(SweepConfig, RenderLayersAreThePerCellNumbersOfTheSchema) {
  // Every column of atlas.csv, tried as render.layers on its own: the ones
  // refused are exactly the contract's index and coordinate columns (panel,
  // mu, i, j, x, y: not per cell) and its text columns (regime and status),
  // and each refusal is one line that lists exactly the ones accepted.
  const std::string header = CsvHeader(ResultColumns::All());  // every layer's columns
  std::vector<std::string> accepted, refused, messages;
  for (std::size_t at = 0; at <= header.size();) {
    const std::size_t comma = std::min(header.find(',', at), header.size());
    const std::string name = header.substr(at, comma - at);
    at = comma + 1;
    SweepConfig config;
    std::string error;
    if (LoadSweepConfig("", "test.toml", {"render.layers=[\"" + name + "\"]"}, &config, &error)) {
      EXPECT_EQ(config.render.layers, std::vector<std::string>{name});
      accepted.push_back(name);
    } else {
      refused.push_back(name);
      messages.push_back(error);
    }
  }
  // The indices and coordinates (those of the energy axis too) and the text
  // columns (regime, status, onset_status) are no layers.
  EXPECT_EQ(refused, (std::vector<std::string>{"panel", "mu_1", "mu_2", "mu_3", "i", "j", "x", "y",
                                               "regime", "status", "energy_index", "energy",
                                               "energy_absolute", "onset_status"}));
  std::string list;
  for (const std::string& name : accepted) list += (list.empty() ? "" : ", ") + name;
  for (const std::string& message : messages) {
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_NE(message.find("(drawable: " + list + ")"), std::string::npos) << message;
  }
  // What each refused kind is called.
  EXPECT_NE(messages[0].find("'panel' is an index column"), std::string::npos) << messages[0];
  EXPECT_NE(messages[6].find("'x' is a coordinate column"), std::string::npos) << messages[6];
  EXPECT_NE(messages[8].find("'regime' is a text column"), std::string::npos) << messages[8];
  EXPECT_NE(LoadError("", {"render.layers=[\"sample_mle\"]"}).find("a per-sample column"),
            std::string::npos);
  // render.limits and render.colormaps name layers the same way.
  EXPECT_NE(LoadError("[render]\nlimits = { x = [0.0, 1.0] }\n").find("'x' is a coordinate column"),
            std::string::npos);
  EXPECT_EQ(
      Load("[render]\ncolormaps = { fli_mean = \"cool-warm\" }\n").render.colormaps.at("fli_mean"),
      "cool-warm");
}

}  // namespace
}  // namespace atlas
