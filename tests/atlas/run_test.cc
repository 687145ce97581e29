// The sweep driven through the binary, as users and batch systems drive it:
// the bytes of atlas.csv must not depend on threads, ranks, shards, or on an
// interruption (SIGKILL or SIGTERM) followed by --resume.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "tests/atlas/sweep_harness.h"

namespace {

namespace fs = std::filesystem;
using atlas::testing::ExpectOneLineError;
using atlas::testing::RunAtlas;
using atlas::testing::RunLogged;
using atlas::testing::Scratch;
using atlas::testing::Slurp;
using atlas::testing::Spawn;
using atlas::testing::TileFiles;
using atlas::testing::Wait;
using atlas::testing::WaitForTiles;

// A small sweep: 2 panels × 6 × 6 cells in tiles of 2 = 18 tiles, each
// tile's orbits long enough (T = 60) that a kill lands mid-run.
const std::vector<std::string> kSmall = {
    "--quiet", "--no-render",  "--set", "grid.nx=6",          "--set", "grid.ny=6",
    "--set",   "sweep.tile=2", "--set", "ensemble.samples=2", "--set", "integration.time=60"};

// `atlas run --out DIR` with the small sweep and `more`.
std::vector<std::string> RunArgs(const fs::path& out, const std::vector<std::string>& more = {}) {
  std::vector<std::string> args = {"run", "--out", out.string()};
  args.insert(args.end(), kSmall.begin(), kSmall.end());
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

// The straight run on one thread, computed once and shared by the tests.
const std::string& ReferenceCsv() {
  static const std::string csv = [] {
    const fs::path out = Scratch() / "reference";
    EXPECT_EQ(RunLogged(RunArgs(out, {"--threads", "1"}), "reference"), 0);
    return Slurp(out / "atlas.csv");
  }();
  return csv;
}

// atlas.nc of `out` holds the reference run's data.
void ExpectSameNetcdfData(const fs::path& out) {
  atlas::testing::ExpectSameNetcdfData(Scratch() / "reference", out);
}

TEST(AtlasRun, ReferenceHasEveryCell) {
  const std::string& csv = ReferenceCsv();
  // A header and 2 panels × 36 cells.
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 72);
  EXPECT_FALSE(fs::exists(Scratch() / "reference" / "tiles"));  // gone once complete
  EXPECT_TRUE(fs::exists(Scratch() / "reference" / "manifest.json"));
}

TEST(AtlasRun, TwoThreadsGiveTheSameBytesAsOne) {
  const fs::path out = Scratch() / "two-threads";
  ASSERT_EQ(RunLogged(RunArgs(out, {"--threads", "2"}), "two-threads"), 0);
  EXPECT_EQ(Slurp(out / "atlas.csv"), ReferenceCsv());
  ExpectSameNetcdfData(out);
}

TEST(AtlasRun, KilledMidwayThenResumedGivesTheSameBytes) {
  const fs::path out = Scratch() / "killed";
  const pid_t pid = Spawn(RunArgs(out, {"--threads", "1"}), Scratch() / "killed.log");
  // Kill once some tiles, but not all 18, are on disk.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (TileFiles(out) < 3 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ::kill(pid, SIGKILL);
  EXPECT_EQ(Wait(pid), 128 + SIGKILL);
  const int done = TileFiles(out);
  EXPECT_GE(done, 3);
  EXPECT_LT(done, 18) << "the run finished before the kill; make the tiles slower";
  EXPECT_FALSE(fs::exists(out / "atlas.csv"));
  ASSERT_EQ(RunLogged(RunArgs(out, {"--threads", "2", "--resume"}), "killed-resume"), 0);
  EXPECT_EQ(Slurp(out / "atlas.csv"), ReferenceCsv());
  ExpectSameNetcdfData(out);
}

// `ATLAS_BATCH=value atlas run` of a sweep whose cells hold a full batch
// group of 16 orbits and a partial one (18 samples); its exit status.
int RunWithBatch(const std::string& value, const fs::path& out) {
  const std::string command = "ATLAS_BATCH=" + value + " " + std::string(ATLAS_BINARY) +
                              " run --out " + out.string() +
                              " --quiet --no-render --threads 1 --set grid.nx=3 --set grid.ny=3"
                              " --set sweep.tile=2 --set ensemble.samples=18"
                              " --set integration.time=20 2>" +
                              out.string() + ".log";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

TEST(AtlasRun, EveryBatchLevelGivesTheBytesOfOrbitsRunOneByOne) {
  // The ensemble in SIMD lockstep (each level this CPU runs) and one orbit
  // at a time by the scalar engine: atlas.csv byte for byte the same.
  const fs::path off = Scratch() / "batch-off";
  ASSERT_EQ(RunWithBatch("off", off), 0) << Slurp(off.string() + ".log");
  const std::string expected = Slurp(off / "atlas.csv");
  ASSERT_FALSE(expected.empty());
  int levels = 0;
  for (const std::string level : {"baseline", "avx2", "avx512", "auto"}) {
    const fs::path out = Scratch() / ("batch-" + level);
    const int status = RunWithBatch(level, out);
    if (status != 0) {
      // Only a level this machine lacks may refuse, with its one-line reason.
      EXPECT_NE(Slurp(out.string() + ".log")
                    .find("ATLAS_BATCH=" + level + ": this binary or this CPU has no"),
                std::string::npos)
          << level << ": " << Slurp(out.string() + ".log");
      continue;
    }
    ++levels;
    EXPECT_EQ(Slurp(out / "atlas.csv"), expected) << "ATLAS_BATCH=" << level;
  }
  EXPECT_GE(levels, 2);  // the baseline and auto run everywhere
}

TEST(AtlasRun, UnknownBatchValueIsOneLineError) {
  const fs::path out = Scratch() / "batch-bogus";
  EXPECT_NE(RunWithBatch("sse9", out), 0);
  const std::string log = Slurp(out.string() + ".log");
  EXPECT_TRUE(atlas::testing::IsOneLineError(log)) << log;
  EXPECT_EQ(log.rfind("atlas: error: ATLAS_BATCH=sse9: expected auto, off, baseline", 0), 0) << log;
  EXPECT_FALSE(fs::exists(out / "atlas.csv"));
}

// SIGTERM (a batch system's warning) finishes the tile in flight and exits
// with 75, EX_TEMPFAIL: resumable.
TEST(AtlasRun, TerminatedRunSaysResumableAndResumes) {
  const fs::path out = Scratch() / "terminated";
  const pid_t pid = Spawn(RunArgs(out, {"--threads", "1"}), Scratch() / "terminated.log");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (TileFiles(out) < 2 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ::kill(pid, SIGTERM);
  EXPECT_EQ(Wait(pid), 75);
  EXPECT_FALSE(fs::exists(out / "atlas.csv"));
  ASSERT_EQ(RunLogged(RunArgs(out, {"--resume"}), "terminated-resume"), 0);
  EXPECT_EQ(Slurp(out / "atlas.csv"), ReferenceCsv());
  ExpectSameNetcdfData(out);
}

// Another config over a finished result is refused, --resume or not, and
// leaves the result as it was; --force replaces it, and the old atlas.csv and
// manifest.json go at once, so that an interrupted forced run does not leave
// another config's result in DIR looking like its own.
TEST(AtlasRun, AnotherConfigOverAResultIsRefusedUnlessForced) {
  const fs::path out = Scratch() / "stale";
  ReferenceCsv();  // Scratch()/reference holds a finished result
  fs::copy(Scratch() / "reference", out, fs::copy_options::recursive);
  ASSERT_TRUE(fs::exists(out / "atlas.csv"));
  for (const char* resume : {"--resume", "--keep-tiles"}) {
    EXPECT_EQ(RunLogged(RunArgs(out, {resume, "--set", "ensemble.seed=9"}), "stale-refused"), 1);
    const std::string log = Slurp(Scratch() / "stale-refused.log");
    EXPECT_NE(log.find("holds the result of another config"), std::string::npos) << log;
    EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1) << log;
    EXPECT_EQ(Slurp(out / "atlas.csv"), ReferenceCsv());
  }
  const pid_t pid =
      Spawn(RunArgs(out, {"--threads", "1", "--resume", "--force", "--set", "ensemble.seed=9"}),
            Scratch() / "stale.log");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (TileFiles(out) < 1 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ::kill(pid, SIGTERM);
  EXPECT_EQ(Wait(pid), 75) << "the run finished before the signal; make the tiles slower";
  EXPECT_FALSE(fs::exists(out / "atlas.csv"));
  EXPECT_FALSE(fs::exists(out / "manifest.json"));
}

// The interruption names the command that continues the run, word for word,
// and that command (run by a shell, as the user would paste it) finishes it.
// It resumes DIR's own config: a plain `--out DIR --resume` does too.
TEST(AtlasRun, InterruptionPrintsTheRealResumeCommandWhichFinishesTheRun) {
  const fs::path out = Scratch() / "hint dir";  // a space: the hint must quote it
  std::vector<std::string> args = RunArgs(out, {"--threads", "1"});
  const pid_t pid = Spawn(args, Scratch() / "hint.log");
  WaitForTiles(out, 2);
  ::kill(pid, SIGTERM);
  ASSERT_EQ(Wait(pid), 75);
  const std::string log = Slurp(Scratch() / "hint.log");
  const std::size_t open = log.find("continue with `"), close = log.rfind('`');
  ASSERT_NE(open, std::string::npos) << log;
  const std::string command = log.substr(open + 15, close - open - 15);
  EXPECT_EQ(command.find("…"), std::string::npos);
  EXPECT_EQ(command.rfind(ATLAS_BINARY, 0), 0u) << command;  // argv[0] as it was given
  const std::string quoted_out = std::string(1, '\'').append(out.string()).append(1, '\'');
  EXPECT_NE(command.find(quoted_out), std::string::npos) << command;
  EXPECT_NE(command.find(" --resume"), std::string::npos) << command;
  ASSERT_EQ(std::system((command + " 2>/dev/null").c_str()), 0) << command;
  EXPECT_EQ(Slurp(out / "atlas.csv"), ReferenceCsv());
}

// The small sweep on one thread into `out`, stopped by SIGTERM once 2 tiles
// are there (exit 75, resumable); its log is Scratch()/<log>.log.
void InterruptedRun(const fs::path& out, const std::string& log) {
  const pid_t pid = Spawn(RunArgs(out, {"--threads", "1"}), Scratch() / (log + ".log"));
  WaitForTiles(out, 2);
  ::kill(pid, SIGTERM);
  ASSERT_EQ(Wait(pid), 75);
}

TEST(AtlasRun, ResumeWithoutConfigContinuesTheDirectorysOwnConfig) {
  const fs::path out = Scratch() / "own-config";
  ASSERT_NO_FATAL_FAILURE(InterruptedRun(out, "own-config"));
  const std::string config = Slurp(out / "config.toml");
  // No CONFIG and no --set: the embedded default would be another config.
  ASSERT_EQ(RunLogged({"run", "--out", out.string(), "--resume", "--quiet", "--no-render"},
                      "own-config-resume"),
            0)
      << Slurp(Scratch() / "own-config-resume.log");
  EXPECT_EQ(Slurp(out / "config.toml"), config);
  EXPECT_EQ(Slurp(out / "atlas.csv"), ReferenceCsv());
  // A directory with no run in it: refused in one line, nothing written.
  const fs::path empty = Scratch() / "no-run-here";
  EXPECT_EQ(RunLogged({"run", "--out", empty.string(), "--resume"}, "no-run"), 1);
  EXPECT_EQ(Slurp(Scratch() / "no-run.log"),
            "atlas: error: " + empty.string() +
                " holds no run to resume (no config.toml); give the CONFIG to start one\n");
  EXPECT_FALSE(fs::exists(empty));
}

// Tiles of a run cannot be resumed by a config whose layers differ: an
// opt-in layer switched on is another config (its hash), refused in one line
// before a tile is touched; the run resumed as it was finishes with the
// default columns, none of the opt-in layer's.
TEST(AtlasRun, ResumingTilesWithOtherLayersIsRefused) {
  const fs::path out = Scratch() / "other-layers";
  ASSERT_NO_FATAL_FAILURE(InterruptedRun(out, "other-layers-interrupted"));
  const int tiles = TileFiles(out);
  EXPECT_EQ(RunLogged(RunArgs(out, {"--resume", "--set", "layers.ofli=true"}), "other-layers"), 1);
  const std::string log = Slurp(Scratch() / "other-layers.log");
  EXPECT_NE(log.find("holds the result of another config"), std::string::npos) << log;
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1) << log;
  EXPECT_EQ(TileFiles(out), tiles);
  ASSERT_EQ(RunLogged(RunArgs(out, {"--resume"}), "other-layers-resumed"), 0);
  EXPECT_EQ(Slurp(out / "atlas.csv"), ReferenceCsv());
  EXPECT_EQ(ReferenceCsv().find("ofli"), std::string::npos);
  EXPECT_EQ(ReferenceCsv().find("gali"), std::string::npos);
}

TEST(AtlasRun, ASecondWriterIsRefusedInOneLine) {
  const fs::path out = Scratch() / "locked";
  // Orbits ten times as long as the small sweep's: the first run is still
  // at work when the second comes.
  const std::vector<std::string> slow = {"--threads", "1", "--set", "integration.time=600"};
  const pid_t pid = Spawn(RunArgs(out, slow), Scratch() / "locked.log");
  WaitForTiles(out, 1);
  std::vector<std::string> second = RunArgs(out, slow);
  second.push_back("--resume");
  EXPECT_EQ(RunLogged(second, "second-writer"), 1);
  const std::string log = Slurp(Scratch() / "second-writer.log");
  EXPECT_EQ(log, "atlas: error: " + out.string() + " is in use by another atlas process (pid " +
                     std::to_string(pid) +
                     "); wait for it to finish or write into another directory\n");
  ::kill(pid, SIGTERM);
  EXPECT_EQ(Wait(pid), 75);
}

TEST(AtlasRun, CorruptTileIsDetectedAndRecomputed) {
  const fs::path out = Scratch() / "corrupt";
  ASSERT_EQ(RunLogged(RunArgs(out, {"--keep-tiles"}), "corrupt"), 0);
  const fs::path tile = out / "tiles" / "tile-000005.bin";
  std::string text = Slurp(tile);
  ASSERT_FALSE(text.empty());
  text[text.size() / 2] ^= 1;  // one flipped bit in a row
  std::ofstream(tile, std::ios::binary) << text;
  fs::remove(out / "atlas.csv");
  // Without --quiet, which also silences the notes on reused and recomputed tiles.
  std::vector<std::string> args = RunArgs(out, {"--resume"});
  args.erase(std::find(args.begin(), args.end(), "--quiet"));
  ASSERT_EQ(RunLogged(args, "corrupt-resume"), 0);
  EXPECT_NE(Slurp(Scratch() / "corrupt-resume.log").find("recomputing tile 5 (checksum mismatch)"),
            std::string::npos);
  EXPECT_EQ(Slurp(out / "atlas.csv"), ReferenceCsv());
  ExpectSameNetcdfData(out);
}

// A finished result whose atlas.csv lost its tail is not "already
// complete": --resume says so and computes it again, to the same bytes.
TEST(AtlasRun, ResumeOverATruncatedResultComputesItAgain) {
  const fs::path out = Scratch() / "truncated";
  ReferenceCsv();
  fs::copy(Scratch() / "reference", out, fs::copy_options::recursive);
  const std::string csv = Slurp(out / "atlas.csv");
  std::ofstream(out / "atlas.csv", std::ios::binary) << csv.substr(0, csv.size() / 2);
  ASSERT_EQ(RunLogged(RunArgs(out, {"--resume"}), "truncated"), 0);
  const std::string log = Slurp(Scratch() / "truncated.log");
  EXPECT_NE(log.find("(truncated or replaced); computing the result again"), std::string::npos)
      << log;
  EXPECT_EQ(Slurp(out / "atlas.csv"), ReferenceCsv());
  ExpectSameNetcdfData(out);
  // And render refuses such a file with one line naming it (a build
  // without rendering refuses every render with one line saying so).
  std::ofstream(out / "atlas.csv", std::ios::binary) << csv.substr(0, 100);
  EXPECT_EQ(RunLogged({"render", out.string()}, "truncated-render"), 1);
  const std::string render_log = Slurp(Scratch() / "truncated-render.log");
  EXPECT_EQ(std::count(render_log.begin(), render_log.end(), '\n'), 1) << render_log;
  const std::string named = ATLAS_WITH_RENDER ? (out / "atlas.csv").string() : "without rendering";
  EXPECT_NE(render_log.find(named), std::string::npos) << render_log;
}

TEST(AtlasRun, ShardedThenMergedGivesTheSameBytes) {
  const fs::path a = Scratch() / "shard-1", b = Scratch() / "shard-2", c = Scratch() / "shard-3";
  ASSERT_EQ(RunLogged(RunArgs(a, {"--shard", "1/3"}), "shard-1"), 0);
  ASSERT_EQ(RunLogged(RunArgs(b, {"--shard", "2/3"}), "shard-2"), 0);
  ASSERT_EQ(RunLogged(RunArgs(c, {"--shard", "3/3"}), "shard-3"), 0);
  EXPECT_FALSE(fs::exists(a / "atlas.csv"));  // a shard alone is not a result
  const fs::path merged = Scratch() / "merged";
  ASSERT_EQ(RunLogged({"merge", c.string(), a.string(), b.string(), "--out", merged.string(),
                       "--no-render"},
                      "merge"),
            0);
  EXPECT_EQ(Slurp(merged / "atlas.csv"), ReferenceCsv());
  ExpectSameNetcdfData(merged);

  // Merged again into a directory holding another config's result: refused
  // as a run refuses it, the result untouched; with --force that result is
  // replaced whole (manifest included), and the old one's figures go.
  const fs::path over = Scratch() / "merged-over";
  ASSERT_EQ(RunLogged(RunArgs(over, {"--set", "ensemble.seed=7"}), "merged-over-run"), 0);
  std::ofstream(over / "atlas.png") << "the old result's figure";
  const std::string other_csv = Slurp(over / "atlas.csv");
  EXPECT_EQ(RunLogged({"merge", a.string(), b.string(), c.string(), "--out", over.string(),
                       "--no-render"},
                      "merge-over-refused"),
            1);
  EXPECT_NE(Slurp(Scratch() / "merge-over-refused.log").find("holds the result of another config"),
            std::string::npos);
  EXPECT_EQ(Slurp(over / "atlas.csv"), other_csv);
  ASSERT_EQ(RunLogged({"merge", a.string(), b.string(), c.string(), "--out", over.string(),
                       "--no-render", "--force"},
                      "merge-over"),
            0);
  EXPECT_EQ(Slurp(over / "atlas.csv"), ReferenceCsv());
  EXPECT_EQ(Slurp(over / "manifest.json").find("\"seed\": 7"), std::string::npos);
  EXPECT_FALSE(fs::exists(over / "atlas.png"));
  // --resume with the shards' config calls it complete; it is.
  ASSERT_EQ(RunLogged(RunArgs(over, {"--resume"}), "merge-over-resume"), 0);
  EXPECT_NE(Slurp(Scratch() / "merge-over-resume.log").find("already complete"), std::string::npos);

  // Refused: a missing shard, and a shard of another configuration.
  EXPECT_EQ(RunLogged({"merge", a.string(), b.string(), "--out", merged.string(), "--no-render"},
                      "merge-incomplete"),
            1);
  EXPECT_NE(Slurp(Scratch() / "merge-incomplete.log").find("shard 3/3 is missing"),
            std::string::npos);
  const fs::path other = Scratch() / "shard-3-other";
  ASSERT_EQ(
      RunLogged(RunArgs(other, {"--shard", "3/3", "--set", "ensemble.seed=9"}), "shard-other"), 0);
  EXPECT_EQ(RunLogged({"merge", a.string(), b.string(), other.string(), "--out", merged.string(),
                       "--no-render"},
                      "merge-mismatch"),
            1);
  EXPECT_NE(Slurp(Scratch() / "merge-mismatch.log").find("another configuration"),
            std::string::npos);
}

TEST(AtlasRun, TwoMpiRanksGiveTheSameBytesAsOne) {
  if (std::system("command -v mpirun >/dev/null 2>&1") != 0) GTEST_SKIP() << "no mpirun";
  const std::string& reference = ReferenceCsv();
  if (Slurp(Scratch() / "reference" / "manifest.json").find("\"mpi\": \"not built\"") !=
      std::string::npos) {
    GTEST_SKIP() << "atlas built without MPI";
  }
  const fs::path out = Scratch() / "mpi";
  ASSERT_EQ(RunLogged(RunArgs(out, {"--threads", "1"}), "mpi", /*mpi=*/true), 0)
      << Slurp(Scratch() / "mpi.log");
  EXPECT_EQ(Slurp(out / "atlas.csv"), reference);
  ExpectSameNetcdfData(out);
  EXPECT_NE(Slurp(out / "manifest.json").find("\"ranks\": 2"), std::string::npos);
}

TEST(AtlasRun, BadConfigIsOneLineNamingFileLineAndKey) {
  const fs::path config = Scratch() / "bad.toml";
  std::ofstream(config) << "[grid]\nnx = 4\n[ensemble]\nsamples = -1\n";
  EXPECT_EQ(RunLogged({"run", config.string(), "--out", (Scratch() / "bad").string()}, "bad"), 1);
  EXPECT_EQ(Slurp(Scratch() / "bad.log"),
            "atlas: error: " + config.string() +
                ":4: key 'ensemble.samples': must be in [1, 1048576], got -1\n");
}

// A Slurm step started without --cpus-per-task may see one CPU while the
// script asks for --threads "$SLURM_CPUS_PER_TASK": under taskset -c 0 (one
// CPU in the affinity mask) --threads 16 runs on 1 thread, saying so in one
// line, instead of refusing. The prefix runs the binary under taskset.
TEST(AtlasRun, MoreThreadsThanItsCpusRunOnTheCpusItHasWithOneWarning) {
  const fs::path out = Scratch() / "affinity";
  const auto [status, out_text, err] =
      RunAtlas("run --out " + out.string() +
                   " --quiet --no-render --set grid.nx=2 --set grid.ny=2"
                   " --set ensemble.samples=2 --set integration.time=20 --threads 16",
               "", "taskset -c 0");
  EXPECT_EQ(status, 0) << err;
  EXPECT_EQ(err,
            "atlas: warning: --threads 16, but this process may run on 1 CPU(s) (its "
            "affinity: Slurm's --cpus-per-task, taskset); using 1 thread(s)\n");
  EXPECT_EQ(nlohmann::json::parse(Slurp(out / "manifest.json"))["threads"], 1);
}

// 2 panels × 6 × 6 cells = 72; tiles of 4 → ⌈6/4⌉² = 4 per panel, 8 in all.
TEST(AtlasPlan, CountsCellsAndTilesAndTimesACell) {
  const auto [status, out, err] = RunAtlas(
      "plan --set grid.nx=6 --set grid.ny=6 --set sweep.tile=4 --set integration.time=20 --cells "
      "1");
  EXPECT_EQ(status, 0) << err;
  EXPECT_NE(out.find("cells          72 (6 x 6 per panel)"), std::string::npos) << out;
  EXPECT_NE(out.find("tiles          8 (4 x 4 cells)"), std::string::npos) << out;
  EXPECT_NE(out.find("s CPU (1 timed cell)"), std::string::npos) << out;
}

TEST(AtlasPlan, SuggestsASlurmArrayThatFitsTheTimeLimit) {
  // 8 tiles of a short sweep fit one task of 2 CPUs within a day: one
  // shard, and a time limit in whole minutes (at least the 60 s of startup).
  const auto [status, out, err] = RunAtlas(
      "plan --set grid.nx=6 --set grid.ny=6 --set sweep.tile=4 --set integration.time=20"
      " --set ensemble.samples=2 --cells 1 --array-cpus 2 --time-limit 1-00:00:00");
  EXPECT_EQ(status, 0) << err;
  EXPECT_NE(out.find("slurm array    --array=1-1 --cpus-per-task=2 --time=00:0"), std::string::npos)
      << out;
  EXPECT_EQ(out.find("does NOT fit"), std::string::npos) << out;
}

// 72 cells at a given 1 ms each: 0.072 s of CPU, far below the ranks'
// start-up (kRankStartupSeconds, 0.6 s), whatever the host's cores: on one
// core the ranks save nothing, on two 0.036 s.
TEST(AtlasPlan, SaysWhenAJobIsTooShortToGainFromRanks) {
  const auto [status, out, err] =
      RunAtlas("plan --set grid.nx=6 --set grid.ny=6 --cell-seconds 0.001 --threads 1 --ranks 2");
  EXPECT_EQ(status, 0) << err;
  EXPECT_NE(out.find("cpu time       0.072 s\n"), std::string::npos) << out;
  EXPECT_NE(out.find(" s on 2 ranks x 1 thread(s), assuming a free core for each of up to "),
            std::string::npos)
      << out;
  EXPECT_NE(out.find(", the ranks' start-up of 0.6 s included (assumed: measured with Open MPI "
                     "4.1 on a 2-core host, BENCHMARKS.md)\n"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("ranks          too short to gain from 2 ranks: their start-up of 0.6 s "
                     "exceeds the "),
            std::string::npos)
      << out;
  EXPECT_NE(out.find(" s they save over 1 rank of 1 thread(s) (0.072 s); run without mpirun\n"),
            std::string::npos)
      << out;
  // One rank (the default) says nothing of ranks.
  const auto [one_status, one_rank, one_err] =
      RunAtlas("plan --set grid.nx=6 --set grid.ny=6 --cell-seconds 0.001 --threads 1");
  EXPECT_EQ(one_status, 0) << one_err;
  EXPECT_EQ(one_rank.find("ranks "), std::string::npos) << one_rank;
  EXPECT_EQ(one_rank.find("start-up"), std::string::npos) << one_rank;
}

TEST(AtlasPlan, BadTimeLimitIsOneLineError) {
  ExpectOneLineError("plan --cells 1 --array-cpus 2 --time-limit 1:2:3:4",
                     "--time-limit: '1:2:3:4' is not a Slurm time");
}

}  // namespace
