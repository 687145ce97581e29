// The bad-input suite: a table of malformed command lines, configs and
// files, each of which must give exactly one line "atlas: error: …" naming
// the culprit, a non-zero exit, nothing on stdout, and nothing written.
//
// Every case runs in a directory of its own holding only its inputs; that
// directory must be the same afterwards (names, sizes and contents), so a
// half-created --out, a tile, a temporary or a default out/atlas would be
// caught. Any change to the command line or the config reader must keep
// this table passing; add a row for every new way in.
#include <sys/stat.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "tests/atlas/run_atlas.h"

namespace {

namespace fs = std::filesystem;
using atlas::testing::RunAtlas;
using atlas::testing::Slurp;
using atlas::testing::TempPath;

// What the case's directory holds before the command runs.
enum class Input {
  kNone,         // nothing
  kConfig,       // c.toml with `text`
  kFifo,         // c.toml is a FIFO (opening it for reading would block)
  kDirectory,    // c.toml is a directory
  kBigConfig,    // c.toml is 2 MiB of comments
  kGarbage,      // c.toml is 4 KiB of seeded random bytes
  kForeignOut,   // out/ holds a file no run writes
  kOtherResult,  // out/ holds another config's run (its config.toml)
  kShard,        // shard/ holds shard.json with `text`
  kEmptyDir,     // empty/ is an empty directory
  kFile,         // file is a regular file
  kManifestDir,  // result/manifest.json is a directory
};

struct Case {
  std::string arguments;  // shell text, run in the case's directory
  std::string named;      // what the error line must contain
  Input input = Input::kNone;
  std::string text = "";
  std::string environment = "";  // "NAME=value" for the command
};

// The directory's contents, file by file.
std::map<std::string, std::string> Snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    const std::string name = fs::relative(entry.path(), dir).string();
    if (entry.is_fifo()) {
      files[name] = "(fifo)";
    } else if (entry.is_directory()) {
      files[name] = "(directory)";
    } else {
      files[name] = Slurp(entry.path().string());
    }
  }
  return files;
}

// 4 KiB from a fixed-seed xorshift: the same garbage every run.
std::string Garbage() {
  std::string bytes(4096, '\0');
  std::uint64_t state = 0x9e3779b97f4a7c15ull;
  for (char& byte : bytes) {
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    byte = static_cast<char>(state >> 56);
  }
  return bytes;
}

// A shard record as `atlas run --shard 1/2` writes it, less what merge
// does not read; the cases edit it.
std::string ShardJson(const std::string& shard, const std::string& hash = "0123456789abcdef") {
  return R"({"config_hash": ")" + hash +
         R"(", "config_toml": "", "config_source": "x", "threads": 1, "ranks": 1,
            "timings": {"wall_seconds": 1.0}, "shard": )" +
         shard + "}";
}

void Prepare(const Case& c, const fs::path& dir) {
  fs::create_directories(dir);
  const fs::path config = dir / "c.toml";
  switch (c.input) {
    case Input::kNone:
      break;
    case Input::kConfig:
      std::ofstream(config, std::ios::binary) << c.text;
      break;
    case Input::kFifo:
      ASSERT_EQ(::mkfifo(config.c_str(), 0644), 0);
      break;
    case Input::kDirectory:
      fs::create_directories(config);
      break;
    case Input::kBigConfig: {
      std::ofstream file(config);
      for (int line = 0; line < 2 * 16384; ++line) file << "# " << std::string(61, 'x') << "\n";
      break;
    }
    case Input::kGarbage:
      std::ofstream(config, std::ios::binary) << Garbage();
      break;
    case Input::kForeignOut:
      fs::create_directories(dir / "out");
      std::ofstream(dir / "out" / "thesis.tex") << "mine\n";
      break;
    case Input::kOtherResult:
      fs::create_directories(dir / "out" / "tiles");
      std::ofstream(dir / "out" / "config.toml") << "[ensemble]\nseed = 9\n";
      break;
    case Input::kShard:
      fs::create_directories(dir / "shard");
      std::ofstream(dir / "shard" / "shard.json") << c.text;
      break;
    case Input::kEmptyDir:
      fs::create_directories(dir / "empty");
      break;
    case Input::kFile:
      std::ofstream(dir / "file") << "not a directory\n";
      break;
    case Input::kManifestDir:
      fs::create_directories(dir / "result" / "manifest.json");
      break;
  }
}

// Runs every case of `table`; returns how many held. With `max_seconds`,
// each must also be refused within that time.
int RunTable(const std::string& name, const std::vector<Case>& table, double max_seconds = 0) {
  int held = 0;
  for (std::size_t k = 0; k < table.size(); ++k) {
    const Case& c = table[k];
    const fs::path dir = TempPath(name + "-" + std::to_string(k));
    fs::remove_all(dir);
    Prepare(c, dir);
    const std::map<std::string, std::string> before = Snapshot(dir);
    const auto started = std::chrono::steady_clock::now();
    const atlas::testing::Result r = RunAtlas(c.arguments, dir.string(), c.environment);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    const bool in_time = max_seconds == 0 || seconds < max_seconds;
    EXPECT_TRUE(in_time) << c.arguments << ": refused after " << seconds << " s";
    const bool one_line = atlas::testing::IsOneLineError(r.err);
    const bool named = r.err.find(c.named) != std::string::npos;
    const bool unchanged = Snapshot(dir) == before;
    EXPECT_NE(r.status, 0) << c.arguments;
    EXPECT_TRUE(r.out.empty()) << c.arguments << ": stdout " << r.out;
    EXPECT_TRUE(one_line) << c.arguments << ": stderr " << r.err;
    EXPECT_TRUE(named) << c.arguments << ": '" << c.named << "' not in " << r.err;
    EXPECT_TRUE(unchanged) << c.arguments << ": wrote into its directory";
    if (r.status != 0 && r.out.empty() && one_line && named && unchanged && in_time) ++held;
    fs::remove_all(dir);
  }
  // For the record of the suite: how many bad inputs were tried and refused.
  ::testing::Test::RecordProperty("bad_inputs", static_cast<int>(table.size()));
  std::printf("%s: %d of %zu bad inputs refused cleanly\n", name.c_str(), held, table.size());
  return held;
}

constexpr const char* kSmallRun = "--set grid.nx=2 --set grid.ny=2 --out out --no-render";

TEST(BadInput, ConfigFilesAreRefusedInOneLine) {
  const Input C = Input::kConfig;
  const std::vector<Case> table = {
      // Numbers a double cannot be, or should not be.
      {"run c.toml --out out", "c.toml:2: key 'integration.dt': must be a number, got nan", C,
       "[integration]\ndt = nan\n"},
      {"run c.toml --out out", "key 'integration.dt': must be finite, got inf", C,
       "[integration]\ndt = inf\n"},
      {"run c.toml --out out", "key 'integration.time': must be finite, got -inf", C,
       "[integration]\ntime = -inf\n"},
      {"run c.toml --out out", "c.toml:2: '1e400' is out of range", C,
       "[integration]\ntime = 1e400\n"},
      {"run c.toml --out out", "key 'integration.dt': is subnormal", C,
       "[integration]\ndt = 1e-310\n"},
      {"run c.toml --out out", "key 'ensemble.energy': must be a number, got nan", C,
       "[ensemble]\nenergy = nan\n"},
      {"run c.toml --out out", "key 'grid.x': must be a number, got nan", C,
       "[grid]\nx = [nan, 1.0]\n"},
      {"run c.toml --out out", "key 'body.mu': panel 0: must be finite, got inf", C,
       "[body]\nmu = [[inf, 0, 0]]\n"},
      // Sizes no sweep should have: tiles beyond the int numbering, cells
      // beyond atlas.csv, steps beyond any plan, work of CPU-years.
      {"run c.toml --out out", "key 'sweep.tile': the sweep would have 2.2e+12 tiles", C,
       "[grid]\nnx = 1048576\nny = 1048576\n[sweep]\ntile = 1\n"},
      {"run c.toml --out out", "key 'grid.nx': the sweep would have 1.1e+12 cells", C,
       "[grid]\nnx = 1048576\nny = 1048576\n[body]\nmu = [[1, 0, 0]]\n[sweep]\ntile = 4096\n"},
      {"run c.toml --out out",
       "key 'integration.time': time / dt = 1e+12 / 0.05 = 2e+13 steps, more than the 1e+09 of one "
       "orbit",
       C, "[integration]\ntime = 1e12\n"},
      {"run c.toml --out out",
       "key 'integration.dt': time / dt = 100 / 1e-18 = 1e+20 steps, more than the 1e+09 of one "
       "orbit",
       C, "[integration]\ntime = 100.0\ndt = 1e-18\n"},
      {"run c.toml --out out",
       "key 'integration.time': cells x samples x time / dt = 2.52e+09 x 5e+04 = 1.26e+14 orbit "
       "steps, more than the 1e+14 of one computation (CPU-years)",
       C, "[ensemble]\nsamples = 1048576\n[integration]\ndt = 0.02\ntime = 1000.0\n"},
      {"plan c.toml", "the sweep would have 2.2e+12 tiles", C,
       "[grid]\nnx = 1048576\nny = 1048576\n[sweep]\ntile = 1\n"},
      // Wrong types.
      {"run c.toml --out out", "key 'grid.nx': expected an integer, got a string", C,
       "[grid]\nnx = \"4\"\n"},
      {"run c.toml --out out", "key 'grid.nx': expected an integer, got a float", C,
       "[grid]\nnx = 4.5\n"},
      {"run c.toml --out out", "key 'grid.nx': expected an integer, got a boolean", C,
       "[grid]\nnx = true\n"},
      {"run c.toml --out out", "key 'grid.nx': expected an integer, got a date or time", C,
       "[grid]\nnx = 1979-05-27\n"},
      {"run c.toml --out out", "key 'grid.nx': expected an integer, got an array", C,
       "[grid]\nnx = [4]\n"},
      {"run c.toml --out out", "key 'grid.x': expected an array of two numbers", C,
       "[grid]\nx = [1, 2, 3]\n"},
      {"run c.toml --out out", "key 'body.mu': expected a non-empty array", C,
       "[body]\nmu = \"e1\"\n"},
      {"run c.toml --out out", "key 'body.mu': expected a non-empty array", C,
       "[body]\nmu = { m1 = 1 }\n"},
      {"run c.toml --out out", "key 'body.mu': panel 0: expected [m1, m2, m3]", C,
       "[body]\nmu = [[1, 0]]\n"},
      {"run c.toml --out out", "key 'integration.integrator': expected a string", C,
       "[integration]\nintegrator = 3\n"},
      {"run c.toml --out out", "key 'layers.balance': expected true or false, got an integer", C,
       "[layers]\nbalance = 1\n"},
      // Out of range.
      {"run c.toml --out out", "key 'grid.nx': must be in [1, 1048576], got 0", C,
       "[grid]\nnx = 0\n"},
      {"run c.toml --out out", "'99999999999999999999' is not representable in 64 bits", C,
       "[grid]\nnx = 99999999999999999999\n"},
      {"run c.toml --out out", "key 'grid.x': must satisfy 0 < min <= max", C,
       "[grid]\nx = [2.0, 1.0]\n"},
      {"run c.toml --out out", "key 'grid.y': must satisfy 0 < min <= max", C,
       "[grid]\ny = [0, 1.0]\n"},
      {"run c.toml --out out", "key 'body.mu': expected a non-empty array", C, "[body]\nmu = []\n"},
      {"run c.toml --out out", "key 'ensemble.samples': must be in", C,
       "[ensemble]\nsamples = -1\n"},
      {"run c.toml --out out", "key 'ensemble.seed': must be >= 0", C, "[ensemble]\nseed = -1\n"},
      {"run c.toml --out out", "key 'ensemble.energy': must exceed", C,
       "[ensemble]\nenergy = -5.0\n"},
      {"run c.toml --out out", "key 'integration.integrator': unknown integrator 'euler'", C,
       "[integration]\nintegrator = \"euler\"\n"},
      {"run c.toml --out out", "key 'integration.dt': must be > 0", C, "[integration]\ndt = 0\n"},
      {"run c.toml --out out", "key 'integration.time': must be > 0", C,
       "[integration]\ntime = -1.0\n"},
      {"run c.toml --out out", "key 'integration.rtol': must be > 0", C,
       "[integration]\nrtol = 0.0\n"},
      {"run c.toml --out out", "key 'indicators.rqa_recurrence_rate': must be <= 1", C,
       "[indicators]\nrqa_recurrence_rate = 2.0\n"},
      {"run c.toml --out out", "key 'indicators.transient': must be shorter", C,
       "[indicators]\ntransient = 1000.0\n"},
      {"run c.toml --out out", "key 'indicators.rqa_sample_interval': must leave at least 10", C,
       "[indicators]\nrqa_sample_interval = 50.0\n"},
      {"run c.toml --out out", "key 'indicators.rqa_theiler': must be in", C,
       "[indicators]\nrqa_theiler = 0\n"},
      {"run c.toml --out out", "key 'balance.starts': must be in", C, "[balance]\nstarts = -1\n"},
      {"run c.toml --out out", "key 'sweep.tile': must be in [1, 4096], got 0", C,
       "[sweep]\ntile = 0\n"},
      // Structure.
      {"run c.toml --out out", "c.toml:3: Error while parsing key-value pair: cannot redefine", C,
       "[integration]\ndt = 0.1\ndt = 0.2\n"},
      {"run c.toml --out out", "c.toml:3: ", C, "[grid]\nnx = 4\n[grid]\nny = 4\n"},
      {"run c.toml --out out", "c.toml:2: unknown key 'gird.nx' (did you mean 'grid.nx'?)", C,
       "[gird]\nnx = 4\n"},
      {"run c.toml --out out", "c.toml:2: unknown key 'grid.nz'", C, "[grid]\nnz = 4\n"},
      {"run c.toml --out out", "keys live in tables", C, "nx = 4\n"},
      {"run c.toml --out out", "c.toml:1: ", C, "[grid\nnx = 4\n"},
      {"run c.toml --out out", "c.toml:2: ", C, "[grid]\nnx = \n"},
      {"run c.toml --out out", "c.toml:1: ", C, std::string("[grid]\0nx = 4\n", 13)},
      {"run c.toml --out out", "c.toml:1: Encountered invalid utf-8", C, "\xff\xfe[grid]\n"},
      {"run c.toml --out out", "c.toml:", Input::kGarbage},
      {"plan c.toml", "c.toml:", Input::kGarbage},
      // Not a config file at all.
      {"run c.toml --out out", "c.toml: is a directory, not a regular file", Input::kDirectory},
      {"run c.toml --out out", "c.toml: is a FIFO, not a regular file", Input::kFifo},
      {"plan c.toml", "c.toml: is a FIFO, not a regular file", Input::kFifo},
      {"run missing.toml --out out", "missing.toml: cannot read the config file"},
      {"run /dev/zero --out out", "/dev/zero: is a character device, not a regular file"},
      {"run /dev/null --out out", "/dev/null: is a character device, not a regular file"},
      {"run c.toml --out out", "bytes, more than the 1048576 such a file can hold",
       Input::kBigConfig},
  };
  EXPECT_EQ(RunTable("config", table), static_cast<int>(table.size()));
}

TEST(BadInput, RunCommandLinesAreRefusedInOneLine) {
  const std::string run = std::string("run ") + kSmallRun;
  const std::vector<Case> table = {
      {run + " --threads -1", "--threads: must be >= 0"},
      {run + " --threads abc", "--threads"},
      {run + " --threads 2.5", "--threads"},
      {run + " --shard 0/2", "--shard: expected K/N with 1 <= K <= N, got '0/2'"},
      {run + " --shard 3/2", "--shard"},
      {run + " --shard 1/0", "--shard"},
      {run + " --shard 1/2x", "--shard"},
      {run + " --shard 2", "--shard"},
      {run + " --shard -1/2", "--shard"},
      {run + " --shard ''", "--shard"},
      {run + " --set grid.nx=0", "--set grid.nx=0: key 'grid.nx': must be in"},
      {run + " --set grid.nxx=3",
       "--set grid.nxx=3: unknown key 'grid.nxx' (did you mean 'grid.nx'?)"},
      // A line break would add TOML lines no --set names ([body], I1 = 2).
      {run + " --set \"$(printf 'grid.nx=4\\n[body]\\nI1 = 2')\"",
       "--set grid.nx=4\\x0a[body]\\x0aI1 = 2: a --set must be one line"},
      {run + " --set gridnx", "--set gridnx: expected key=value"},
      {run + " --set =4", "--set =4: expected key=value"},
      {run + " --set grid.nz=4", "unknown key 'grid.nz'"},
      {run + " --set integration.dt=1e400", "'1e400' is out of range"},
      {run + " --set integration.dt=-1e400", "is out of range"},
      {run + " --set integration.dt=1e-320", "is subnormal"},
      {run + " --set integration.dt=nan", "must be a number, got nan"},
      {run + " --set integration.time=inf", "must be finite, got inf"},
      {run + " --set grid.nx=1e400", "'1e400' is out of range"},
      {run + " --set integration.dt=1e-18", "steps, more than the 1e+09 of one orbit"},
      {run + " --set 'body.mu=[[1,0,0],[0,1]]'", "panel 1: expected [m1, m2, m3]"},
      {run + " --grace -1", "--grace: must be between 0 and 86400"},
      {run + " --grace nan", "--grace"},
      {run + " --frobnicate", "frobnicate"},
      {"run a.toml b.toml --out out", "b.toml"},
      {"run --out ''", "--out: must name a directory"},
      {"run --set grid.nx=2 --out file/sub", "file/sub", Input::kFile},
      {"run --set grid.nx=2 --out file", "file: exists and is not a directory", Input::kFile},
      {"run --out empty --resume", "empty holds no run to resume", Input::kEmptyDir},
      {"run --out missing --resume", "missing holds no run to resume"},
      {run, "out holds 'thesis.tex', which no atlas run writes", Input::kForeignOut},
      {run + " --resume", "out holds the result of another config", Input::kOtherResult},
      {"frobnicate", "frobnicate"},
  };
  EXPECT_EQ(RunTable("run", table), static_cast<int>(table.size()));
}

TEST(BadInput, OrbitAndBalanceCommandLinesAreRefusedInOneLine) {
  const std::vector<Case> table = {
      {"orbit --inertia 1,2", "--inertia: expected 3 comma-separated"},
      {"orbit --inertia 1,2,3,4", "--inertia: expected 3 comma-separated"},
      {"orbit --inertia 1,2,", "--inertia"},
      {"orbit --inertia 1,,2", "--inertia: '' is not a number"},
      {"orbit --inertia a,b,c", "--inertia: 'a' is not a number"},
      {"orbit --inertia 1e400,1,1", "--inertia: '1e400' is out of range"},
      {"orbit --inertia 1e-310,1,1", "--inertia: '1e-310' is subnormal"},
      {"orbit --inertia nan,1,1", "--inertia: must be a number, got nan"},
      {"orbit --inertia 0,1,1", "inertia"},
      {"orbit --inertia -1,1,1", "inertia"},
      {"orbit --mu 1,2", "--mu: expected 3 comma-separated"},
      {"orbit --omega inf,0,0", "--omega: must be finite, got inf"},
      {"orbit --gamma 0,0,0", "--gamma: the field direction must not be zero"},
      {"orbit --dt 1e-18", "orbit: time / dt = 10 / 1e-18 = 1e+19 steps"},
      // HDF5 said "Permission denied" for a directory that is not there.
      {"orbit --output missing/o.nc", "missing/o.nc: cannot create: no directory 'missing'"},
      {"orbit --output missing/o.csv", "cannot create a temporary for missing/o.csv: No such file"},
      // One step past the end left RQA two samples, and the error blamed it.
      {"orbit --dt 100 --time 1", "orbit: dt = 100 is longer than the orbit (time 1)"},
      {"orbit --dt 0", "dt"},
      {"orbit --dt -1", "dt"},
      {"orbit --dt nan", "dt"},
      {"orbit --time -1", "--time"},
      {"orbit --time inf", "--time"},
      {"orbit --time nan", "--time"},
      {"orbit --time 1e12", "steps"},
      {"orbit --integrator nope", "--integrator: unknown integrator 'nope'"},
      {"orbit --indicators bogus", "--indicators"},
      {"orbit --rqa-rate 2", "rqa"},
      {"orbit --time abc", "--time"},
      {"balance --inertia 1,1 --mu 1,0,0", "--inertia: expected 3 comma-separated"},
      {"balance --inertia 1,2,3 --mu a,0,0", "--mu: 'a' is not a number"},
      {"balance --inertia 1,2,3 --mu 1,0,0 --energy nan", "--energy"},
      {"balance --inertia 1,2,3 --mu 1,0,0 --energy inf", "--energy"},
      {"balance --mu 1,0,0", "--inertia is required"},
      // A seed is 0 to 2^64 - 1: -1 and 2^64 wrapped to 2^64 - 1 silently.
      {"balance --inertia 1,2,3 --mu 1,0,0 --seed -1",
       "--seed: must be an integer from 0 to 18446744073709551615, got '-1'"},
      {"balance --inertia 1,2,3 --mu 1,0,0 --seed 18446744073709551616",
       "--seed: must be an integer from 0 to 18446744073709551615, got '18446744073709551616'"},
      {"section --inertia 1,2,3 --mu 1,0,0 --seed -1", "--seed: must be an integer from 0"},
      {"section --inertia 1,2,3 --mu 1,0,0 --seed 0x10", "got '0x10'"},
  };
  EXPECT_EQ(RunTable("orbit", table), static_cast<int>(table.size()));
}

TEST(BadInput, PlanMergeRenderAndFiguresAreRefusedInOneLine) {
  const Input S = Input::kShard;
  // A build without rendering refuses render and figures before it looks
  // at their arguments, with one line that says so.
  const auto drawn = [](const char* named) {
    return ATLAS_WITH_RENDER ? std::string(named) : std::string("built without rendering");
  };
  const std::string tiles = R"({"index": 1, "count": 2, "tiles": [0, 2]})";
  const std::vector<Case> table = {
      {"plan --cells 0", "--cells: must be >= 1"},
      {"plan --threads -1", "--threads: must be >= 0"},
      {"plan --ranks 0", "--ranks: must be from 1 to 4096, got 0"},
      {"plan missing.toml", "missing.toml: cannot read"},
      // Given, --array-cpus asks for an array: 0 CPUs per task is none (it
      // printed no array and said nothing).
      {"plan --cells 1 --array-cpus 0",
       "--array-cpus: must be from 1 to 4096 CPUs per task, got 0"},
      {"plan --cells 1 --array-cpus 5000", "--array-cpus: must be from 1 to 4096"},
      // A limit past any cluster's, fields out of range, or a limit without
      // an array to size were taken without a word.
      {"plan --cells 1 --array-cpus 2 --time-limit 400-00:00:00",
       "--time-limit: '400-00:00:00' is more than 365 days"},
      {"plan --cells 1 --array-cpus 2 --time-limit 99999999999999999999",
       "--time-limit: '99999999999999999999' is not a Slurm time"},
      {"plan --cells 1 --array-cpus 2 --time-limit 2:75:00",
       "--time-limit: '2:75:00' is not a Slurm time"},
      {"plan --cells 1 --array-cpus 2 --time-limit 1-24:00:00", "'1-24:00:00' is not a Slurm time"},
      {"plan --cells 1 --time-limit 02:00:00", "--time-limit: only sizes an array"},
      {"plan --cells 1 --cell-seconds -1", "--cell-seconds: must be between 0 and 1e6"},
      {"help nope", "help: no command 'nope'"},
      {"merge", "DIR"},
      {"merge empty --out merged", "empty: no shard.json", Input::kEmptyDir},
      {"merge missing --out merged", "missing: no shard.json"},
      // Hand-edited shard records: count 0 divided by zero, missing keys
      // were undefined behaviour.
      {"merge shard --out merged", "key 'shard.count': must be in [1,", S,
       ShardJson(R"({"index": 1, "count": 0, "tiles": []})")},
      {"merge shard --out merged", "key 'shard.count' is missing", S,
       ShardJson(R"({"index": 1, "tiles": []})")},
      {"merge shard --out merged", "key 'shard.index': must be in [1, 2]", S,
       ShardJson(R"({"index": 3, "count": 2, "tiles": []})")},
      {"merge shard --out merged", "key 'shard' is missing", S,
       R"({"config_hash": "0123456789abcdef", "config_toml": "", "config_source": "x",
           "threads": 1, "ranks": 1, "timings": {"wall_seconds": 1}})"},
      {"merge shard --out merged", "key 'config_hash': expected 16 hexadecimal digits", S,
       ShardJson(tiles, "nothex")},
      {"merge shard --out merged", "key 'shard.tiles'", S,
       ShardJson(R"({"index": 1, "count": 2, "tiles": [1]})")},
      {"merge shard --out merged", "shard.json: not JSON", S, "{\"shard\": "},
      {"merge shard --out merged", "shard.json: not JSON", S, Garbage()},
      {"merge shard --out merged", "shard 2/2 is missing", S, ShardJson(tiles)},
      {"render missing", drawn("render: 'missing' is not a directory")},
      {"render empty", drawn("'empty' holds no finished result"), Input::kEmptyDir},
      {"render file", drawn("file"), Input::kFile},
      // It said "basic_filebuf::underflow error reading the file: Is a
      // directory", naming no file; now the open helper's refusal.
      {"render result", drawn("render: result/manifest.json: is a directory, not a regular file"),
       Input::kManifestDir},
      {"figures --from empty --out figs", drawn("--from"), Input::kEmptyDir},
      {"figures --out file/figs", drawn("file"), Input::kFile},
  };
  EXPECT_EQ(RunTable("other", table), static_cast<int>(table.size()));
}

// Work past the limits, at every entry point: each refusal is one line that
// names the limit, comes from the validation of the options (no output, no
// temporary: the case's directory is unchanged), and comes at once. The
// smallest work refused here is 10⁹ orbit steps, 17 s even at the batched
// step's 17 ns, and most are 10¹⁴ and beyond; so a refusal within 5 s (the
// start-up of the binary on a loaded machine is a fraction of that) was not
// preceded by the work. ctest's TIMEOUT of 30 s for these tests is only a
// backstop.
TEST(BoundedWork, WorkPastTheLimitsIsRefusedBeforeAnyStep) {
  constexpr double kRefusedWithin = 5.0;  // seconds; see above
  const std::string small = "--set grid.nx=2 --set grid.ny=2 --out out --no-render";
  const std::vector<Case> table = {
      // section: samples (the sweep's 2^20), steps per orbit, steps in all.
      {"section --samples 1000000000 --csv s.csv", "samples = 1000000000 is more than the 1048576"},
      {"section --time 1e15 --output s.nc",
       "orbit: time / dt = 1e+15 / 0.01 = 1e+17 steps, more "
       "than the 1e+09 of one orbit"},
      {"section --dt 1e-300 --csv s.csv", "5e+302 steps, more than the 1e+09 of one orbit"},
      // 2^20 samples x 10^8 steps = 1.05e14 > 10^14.
      {"section --samples 1048576 --time 1e6 --csv s.csv",
       "samples x time / dt = 1.05e+06 x 1e+08 = 1.05e+14 orbit steps, more than the 1e+14"},
      // |area| is at most sqrt(2 (h + |mu|) max I) = sqrt(2 x 2.5 x 2) = sqrt(10)
      // here (h = 1.5, mu = e1, I = (2, 2, 1), the defaults).
      {"section --area 1e308 --csv s.csv", "|area| = 1e+308 is more than sqrt(2 (h + |mu|) max I)"},
      {"section --area 3.2 --csv s.csv", "= 3.16228, the largest <I omega, gamma>"},
      // balance: starts (the sweep's balance.starts), the drift's steps.
      {"balance --inertia 1,2,3 --mu 1,0,0 --starts 1000000000",
       "starts = 1000000000 is more than the 100000"},
      {"balance --inertia 1,2,3 --mu 1,0,0 --drift-time 1e15",
       "drift: time / dt = 1e+15 / 0.01 = 1e+17 steps"},
      // orbit: steps per orbit; a row of --output at most every step.
      {"orbit --time 1e15 --output o.nc", "orbit: time / dt = 1e+15 / 0.01 = 1e+17 steps"},
      {"orbit --output o.csv --output-interval 1e-300",
       "--output-interval: 1e-300 is shorter than one step (dt = 0.01)"},
      // run: memory per thread past sweep.max_memory (a tile of 64 x 64
      // cells of 2.5 KiB at 16 samples is 10 MiB, on a grid of 1024 x 1024
      // that holds whole tiles: 2 panels x 2^20 cells x 16 samples x 200 /
      // 0.02 steps = 3.4e11 orbit steps, genuine work within the 1e14), and
      // past the available memory (a tile of 4096 x 4096 cells of 128.5 KiB
      // at 1024 samples is 2 TiB; one panel of that grid, T = 2 of 100
      // steps: 1.7e12 orbit steps).
      {"run --set grid.nx=1024 --set grid.ny=1024 --set sweep.tile=64 --set "
       "sweep.max_memory=1MiB --out out --no-render",
       "sweep.max_memory: a thread would hold"},
      {"run --set grid.nx=4096 --set grid.ny=4096 --set 'body.mu=[[1,0,0]]' --set "
       "sweep.tile=4096 --set ensemble.samples=1024 --set integration.time=2 --out out "
       "--no-render",
       "sweep.max_memory = auto: the available"},
      // Disk: 2^20 x 2047 cells (2.1e9) of one sample are terabytes (more
      // than any test machine's free space), but 2e11 steps (T = 2), and in
      // tiles of 64 x 64 cells 5.2e5 tiles.
      {"run --set grid.nx=1048576 --set grid.ny=2047 --set 'body.mu=[[1,0,0]]' --set "
       "ensemble.samples=1 --set integration.time=2 --set sweep.tile=64 --set "
       "sweep.max_memory=1TiB --out out --no-render",
       "free on its file system"},
      {"run " + small + " --set sweep.max_memory=lots",
       "key 'sweep.max_memory': expected \"auto\""},
      {"run " + small + " --set sweep.max_memory=1KiB",
       "key 'sweep.max_memory': must be at least 1MiB"},
  };
  EXPECT_EQ(RunTable("bounded", table, kRefusedWithin), static_cast<int>(table.size()));
}

}  // namespace
