// The fault suite: a run must survive what happens to long runs — a full
// disk, damaged, deleted and foreign tiles, SIGKILL and SIGTERM at any
// moment, a stop that must not wait for ever — and, once the fault is gone,
// resume to the very bytes of an undisturbed run. Each test counts the
// faults it injected and the ones survived with identical bytes.
//
// Every delay is drawn from a fixed-seed generator, so a failure replays.
#include <gtest/gtest.h>
#include <sys/statvfs.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "files/owned_files.h"
#include "sweep/results/tiles.h"
#include "tests/atlas/sweep_harness.h"

namespace {

namespace fs = std::filesystem;
using atlas::testing::IsOneLineError;
using atlas::testing::RunLogged;
using atlas::testing::Scratch;
using atlas::testing::Slurp;
using atlas::testing::Spawn;
using atlas::testing::Temporaries;
using atlas::testing::TileFiles;
using atlas::testing::Wait;
using atlas::testing::WaitForStopHandler;
using atlas::testing::WaitForStopSignalsHeld;
using Clock = std::chrono::steady_clock;

// The sweep of these tests, as a file (a --resume without CONFIG resumes
// DIR's own config, which a run killed in its first instant has not
// written): 2 panels × 6 × 6 cells in tiles of 2 = 18 tiles, orbits of
// T = 60, about a second on 2 cores.
fs::path SmallConfig() {
  static const fs::path path = [] {
    const fs::path file = Scratch() / "small.toml";
    std::ofstream(file) << "[grid]\nnx = 6\nny = 6\n[ensemble]\nsamples = 2\n"
                           "[integration]\ntime = 60.0\n[sweep]\ntile = 2\n";
    return file;
  }();
  return path;
}

constexpr int kTiles = 18;

// `atlas run small.toml --out DIR --resume` and `more`; --resume on an empty
// DIR is a fresh run, so one command serves every attempt.
std::vector<std::string> Args(const fs::path& out, const std::vector<std::string>& more = {}) {
  std::vector<std::string> args = {
      "run", SmallConfig().string(), "--out", out.string(), "--resume", "--quiet"};
#if !ATLAS_WITH_RENDER
  args.push_back("--no-render");
#endif
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

struct Reference {
  std::string csv;
  double seconds = 0;  // of the whole run, drawing included
};

// The undisturbed run, once per test process.
const Reference& Undisturbed() {
  static const Reference reference = [] {
    Reference r;
    const Clock::time_point start = Clock::now();
    EXPECT_EQ(RunLogged(Args(Scratch() / "reference"), "reference"), 0);
    r.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    r.csv = Slurp(Scratch() / "reference" / "atlas.csv");
    EXPECT_FALSE(r.csv.empty());
    return r;
  }();
  return reference;
}

void SleepMilliseconds(long ms) { std::this_thread::sleep_for(std::chrono::milliseconds(ms)); }

void Report(const char* what, int injected, int survived) {
  ::testing::Test::RecordProperty("faults_injected", injected);
  ::testing::Test::RecordProperty("faults_survived", survived);
  std::printf("%s: %d faults injected, %d survived with identical bytes\n", what, injected,
              survived);
}

// --- Damaged tiles -----------------------------------------------------

using Damage = std::function<void(const fs::path& dir, const fs::path& other)>;

void Rewrite(const fs::path& path, const std::function<void(std::string&)>& edit) {
  std::string bytes = Slurp(path);
  edit(bytes);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

// Each kind of damage to tile 5 (or to all of them), found through the tile
// API (TilePath), so that the test follows the tile format.
TEST(Fault, DamagedDeletedAndForeignTilesAreRecomputed) {
  const std::string& reference = Undisturbed().csv;
  const fs::path base = Scratch() / "damage-base", other = Scratch() / "damage-other";
  ASSERT_EQ(RunLogged(Args(base, {"--keep-tiles", "--no-render"}), "damage-base"), 0);
  ASSERT_EQ(RunLogged(Args(other, {"--keep-tiles", "--no-render", "--set", "ensemble.seed=9"}),
                      "damage-other"),
            0);
  auto tile = [](const fs::path& dir, int t) { return fs::path(atlas::TilePath(dir.string(), t)); };
  struct Kind {
    const char* name;
    Damage damage;
    int reused;  // tiles the resume may reuse
  };
  const std::vector<Kind> kinds = {
      {"one bit flipped",
       [&](const fs::path& d, const fs::path&) {
         Rewrite(tile(d, 5), [](std::string& b) { b[b.size() / 2] ^= 1; });
       },
       kTiles - 1},
      {"checksum altered",
       [&](const fs::path& d, const fs::path&) {
         Rewrite(tile(d, 5), [](std::string& b) { b.back() ^= 0x40; });
       },
       kTiles - 1},
      {"format tag altered",
       [&](const fs::path& d, const fs::path&) {
         Rewrite(tile(d, 5), [](std::string& b) { b[0] ^= 0x20; });
       },
       kTiles - 1},
      {"truncated to half",
       [&](const fs::path& d, const fs::path&) {
         Rewrite(tile(d, 5), [](std::string& b) { b.resize(b.size() / 2); });
       },
       kTiles - 1},
      {"one byte short",
       [&](const fs::path& d, const fs::path&) {
         Rewrite(tile(d, 5), [](std::string& b) { b.pop_back(); });
       },
       kTiles - 1},
      {"one byte too many",
       [&](const fs::path& d, const fs::path&) {
         Rewrite(tile(d, 5), [](std::string& b) { b.push_back('\n'); });
       },
       kTiles - 1},
      {"emptied",
       [&](const fs::path& d, const fs::path&) {
         Rewrite(tile(d, 5), [](std::string& b) { b.clear(); });
       },
       kTiles - 1},
      {"random bytes",
       [&](const fs::path& d, const fs::path&) {
         Rewrite(tile(d, 5), [](std::string& b) {
           std::mt19937 bits(5);  // fixed: the same garbage every run
           for (char& c : b) c = static_cast<char>(bits());
         });
       },
       kTiles - 1},
      {"another tile's file",
       [&](const fs::path& d, const fs::path&) {
         fs::copy_file(tile(d, 6), tile(d, 5), fs::copy_options::overwrite_existing);
       },
       kTiles - 1},
      {"another config's tile",
       [&](const fs::path& d, const fs::path& o) {
         fs::copy_file(tile(o, 5), tile(d, 5), fs::copy_options::overwrite_existing);
       },
       kTiles - 1},
      {"deleted", [&](const fs::path& d, const fs::path&) { fs::remove(tile(d, 5)); }, kTiles - 1},
      {"deleted, a torn temporary beside it",
       [&](const fs::path& d, const fs::path&) {
         const std::string bytes = Slurp(tile(d, 5));
         fs::remove(tile(d, 5));
         std::ofstream(atlas::TemporaryPathFor(tile(d, 5)), std::ios::binary)
             << bytes.substr(0, bytes.size() / 3);
       },
       kTiles - 1},
      {"every tile deleted",
       [&](const fs::path& d, const fs::path&) { fs::remove_all(d / "tiles"); }, 0},
  };
  int survived = 0;
  for (const Kind& kind : kinds) {
    const fs::path dir = Scratch() / ("damage-" + std::to_string(&kind - kinds.data()));
    fs::copy(base, dir, fs::copy_options::recursive);
    // Not finished: the state of a run interrupted after its last tile.
    fs::remove(dir / "manifest.json");
    fs::remove(dir / "atlas.csv");
    kind.damage(dir, other);
    std::vector<std::string> args = Args(dir, {"--no-render"});
    args.erase(std::find(args.begin(), args.end(), "--quiet"));  // the notes are the evidence
    const int status = RunLogged(args, "damage-resume");
    const std::string log = Slurp(Scratch() / "damage-resume.log");
    EXPECT_EQ(status, 0) << kind.name << ": " << log;
    const bool same = Slurp(dir / "atlas.csv") == reference;
    EXPECT_TRUE(same) << kind.name;
    const std::string reused = "resuming: " + std::to_string(kind.reused) + " of " +
                               std::to_string(kTiles) + " tiles reused";
    EXPECT_NE(log.find(reused), std::string::npos) << kind.name << ": " << log;
    if (kind.reused == kTiles - 1 && !std::string(kind.name).starts_with("deleted")) {
      EXPECT_NE(log.find("recomputing tile 5 ("), std::string::npos) << kind.name << ": " << log;
    }
    EXPECT_TRUE(Temporaries(dir).empty()) << kind.name;
    if (status == 0 && same) ++survived;
  }
  Report("damaged tiles", static_cast<int>(kinds.size()), survived);
  EXPECT_EQ(survived, static_cast<int>(kinds.size()));
}

// --- Signals -------------------------------------------------------------

// SIGKILL at seeded random moments over the whole run (start-up, tiles,
// assembly, drawing), each followed by a resume that is killed in turn,
// until one finishes: the bytes are the undisturbed run's, and nothing
// half-written is left.
TEST(Fault, KilledAtRandomMomentsResumesToTheSameBytes) {
  const Reference& reference = Undisturbed();
  const fs::path dir = Scratch() / "killed";
  std::mt19937 rng(20261215);
  const long span_ms = static_cast<long>(1200 * reference.seconds);  // a little past the end
  // A resume has less left to do than the undisturbed run, so some runs
  // finish before their kill (more when the machine is idle): attempts go
  // on until kKills kills have landed, with a bound in case none can.
  constexpr int kKills = 12;
  constexpr int kMaxAttempts = 4 * kKills;
  int kills = 0, finished_before_kill = 0;
  for (int attempt = 0; kills < kKills && attempt < kMaxAttempts; ++attempt) {
    const pid_t pid = Spawn(Args(dir), Scratch() / "killed.log");
    SleepMilliseconds(static_cast<long>(rng() % static_cast<unsigned>(span_ms)));
    ::kill(pid, SIGKILL);
    const int status = Wait(pid);
    if (status == 128 + SIGKILL) {
      ++kills;
    } else {
      EXPECT_EQ(status, 0) << Slurp(Scratch() / "killed.log");
      ++finished_before_kill;
      fs::remove_all(dir);  // start again: the kills are the point
    }
  }
  ASSERT_EQ(RunLogged(Args(dir), "killed-final"), 0) << Slurp(Scratch() / "killed-final.log");
  const bool same = Slurp(dir / "atlas.csv") == reference.csv;
  EXPECT_TRUE(same);
  EXPECT_TRUE(Temporaries(dir).empty());
#if ATLAS_WITH_RENDER
  EXPECT_TRUE(fs::exists(dir / "atlas.png"));
#endif
  EXPECT_EQ(kills, kKills) << "the kills should land before the runs end";
  std::printf("(%d runs finished before their kill and started over)\n", finished_before_kill);
  Report("SIGKILL at random moments", kills, same ? kills : 0);
}

// SIGTERM at seeded random moments once the run has begun: always 75 with
// the resume hint (or 0 had it finished), never 143 or 1; each stop resumes.
// The first lands the instant the handler is there, during MPI's start-up
// (where the hint used to be set only later: a stop there exited 75 without
// it, seen once in CI; this attempt did not hit that window in two runs of
// the old binary, so it guards the earliest moment, not that race).
TEST(Fault, TerminatedAtRandomMomentsExits75AndResumesToTheSameBytes) {
  const Reference& reference = Undisturbed();
  const fs::path dir = Scratch() / "terminated";
  std::mt19937 rng(75);
  const long span_ms = static_cast<long>(1000 * reference.seconds);
  constexpr int kSignals = 8;
  int stops = 0, others = 0;
  for (int attempt = 0; attempt < kSignals; ++attempt) {
    const pid_t pid = Spawn(Args(dir), Scratch() / "terminated.log");
    WaitForStopHandler(pid);
    const long delay_ms = static_cast<long>(rng() % static_cast<unsigned>(span_ms));
    SleepMilliseconds(attempt == 0 ? 0 : delay_ms);
    ::kill(pid, SIGTERM);
    const int status = Wait(pid);
    const std::string log = Slurp(Scratch() / "terminated.log");
    if (status == 75) {
      ++stops;
      EXPECT_NE(log.find("continue with `"), std::string::npos) << log;
    } else {
      EXPECT_EQ(status, 0) << "a SIGTERM must give 75: " << log;
      ++others;
      fs::remove_all(dir);
    }
  }
  ASSERT_EQ(RunLogged(Args(dir), "terminated-final"), 0);
  const bool same = Slurp(dir / "atlas.csv") == reference.csv;
  EXPECT_TRUE(same);
  EXPECT_TRUE(Temporaries(dir).empty());
  EXPECT_EQ(stops + others, kSignals);
  Report("SIGTERM at random moments", stops, same ? stops : 0);
}

// A SIGTERM at the very first instant, pending when the binary starts
// (before its own code runs, let alone the options' loading or MPI): 75 with
// the resume hint, not 143 nor a run that goes on; and nothing written yet.
TEST(Fault, SigtermAtTheFirstInstantExits75WithTheResumeHint) {
  const fs::path dir = Scratch() / "first-instant";
  const fs::path log = Scratch() / "first-instant.log";
  const int status = Wait(Spawn(Args(dir), log, false, {}, /*pending_sigterm=*/true));
  EXPECT_EQ(status, 75) << Slurp(log);
  EXPECT_NE(Slurp(log).find("continue with `"), std::string::npos) << Slurp(log);
  EXPECT_FALSE(fs::exists(dir)) << "stopped before it wrote anything";
}

// A SIGTERM the moment main has the stop signals held (its first statement),
// during the parse of the options and MPI's start-up: 75 with the hint. The
// handlers used to be installed only after the parse, so a signal there
// ended the run with 143.
TEST(Fault, SigtermAsMainBeginsExits75WithTheResumeHint) {
  const fs::path dir = Scratch() / "main-begins";
  const fs::path log = Scratch() / "main-begins.log";
  const pid_t pid = Spawn(Args(dir), log);
  ASSERT_TRUE(WaitForStopSignalsHeld(pid)) << Slurp(log);
  ::kill(pid, SIGTERM);
  EXPECT_EQ(Wait(pid), 75) << Slurp(log);
  EXPECT_NE(Slurp(log).find("continue with `"), std::string::npos) << Slurp(log);
}

// A tile that takes far longer than the grace period: the stop waits for
// it at most --grace seconds, then exits 75 anyway.
TEST(Fault, TheWaitForTilesInFlightIsBoundedByTheGrace) {
  const fs::path dir = Scratch() / "grace";
  // One tile of 4 cells × 16 orbits of T = 4000: tens of seconds.
  const pid_t pid = Spawn({"run",        "--out",
                           dir.string(), "--threads",
                           "1",          "--grace",
                           "1",          "--no-render",
                           "--set",      "grid.nx=2",
                           "--set",      "grid.ny=2",
                           "--set",      "body.mu=[[1,0,0]]",
                           "--set",      "ensemble.samples=16",
                           "--set",      "integration.time=4000",
                           "--set",      "layers.balance=false"},
                          Scratch() / "grace.log");
  WaitForStopHandler(pid);
  SleepMilliseconds(500);  // into the tile
  const Clock::time_point signalled = Clock::now();
  ::kill(pid, SIGTERM);
  EXPECT_EQ(Wait(pid), 75) << Slurp(Scratch() / "grace.log");
  const double waited = std::chrono::duration<double>(Clock::now() - signalled).count();
  EXPECT_LT(waited, 6.0);  // 1 s of grace and a loaded machine's slack, not the tile's time
  EXPECT_NE(Slurp(Scratch() / "grace.log").find("continue with `"), std::string::npos);
  EXPECT_EQ(TileFiles(dir), 0);  // the tile in flight was dropped, not half-written
}

// Under mpirun a stop is SIGUSR1 (mpirun forwards it; on SIGTERM it ends the
// ranks itself and exits 1): every rank stops, mpirun exits 75, and the
// resume gives the same bytes.
TEST(Fault, TwoRanksStopOnSigusr1With75AndResume) {
  if (std::system("command -v mpirun >/dev/null 2>&1") != 0) GTEST_SKIP() << "no mpirun";
  const Reference& reference = Undisturbed();
  if (Slurp(Scratch() / "reference" / "manifest.json").find("\"mpi\": \"not built\"") !=
      std::string::npos) {
    GTEST_SKIP() << "atlas built without MPI";
  }
  const fs::path dir = Scratch() / "ranks";
  std::vector<std::string> args = Args(dir, {"--threads", "1", "--no-render"});
  const pid_t pid = Spawn(args, Scratch() / "ranks.log", /*mpi=*/true);
  atlas::testing::WaitForTiles(dir, 2);
  ::kill(pid, SIGUSR1);
  EXPECT_EQ(Wait(pid), 75) << Slurp(Scratch() / "ranks.log");
  EXPECT_FALSE(fs::exists(dir / "atlas.csv"));
  ASSERT_EQ(RunLogged(args, "ranks-resume", /*mpi=*/true), 0)
      << Slurp(Scratch() / "ranks-resume.log");
  EXPECT_EQ(Slurp(dir / "atlas.csv"), reference.csv);
}

// What a run killed while writing outside tiles/ leaves (the result's and
// the figures' temporaries, named as every writer names them) is gone after
// the next run, a plain resume: --force would remove the ones in tiles/ and
// panels/ with the old result whether or not the stale temporaries are
// removed. (That the user's look-alikes survive is
// SpecialFiles.UsersFilesThatLookLikeTemporariesSurviveARun's and
// RunDirectoryTest's.)
TEST(Fault, TemporariesOfAKilledRunAreRemovedByTheNext) {
  const Reference& reference = Undisturbed();
  const fs::path dir = Scratch() / "temporaries";
  const pid_t pid = Spawn(Args(dir, {"--threads", "1"}), Scratch() / "temporaries.log");
  atlas::testing::WaitForTiles(dir, 3);
  ::kill(pid, SIGKILL);
  Wait(pid);
  fs::create_directories(dir / "panels");
  for (const char* name : {"atlas.csv", "manifest.json", "config.toml", "atlas.png",
                           "panels/mle_mean_0.png", "tiles/tile-000017.bin"}) {
    std::ofstream(atlas::TemporaryPathFor(dir / name)) << "half";
  }
  const std::size_t planted = Temporaries(dir).size();
  ASSERT_GE(planted, 6u);  // the six above, and any the kill itself left
  ASSERT_EQ(RunLogged(Args(dir), "temporaries-resume"), 0)
      << Slurp(Scratch() / "temporaries-resume.log");
  EXPECT_TRUE(Temporaries(dir).empty());
  const bool same = Slurp(dir / "atlas.csv") == reference.csv;
  EXPECT_TRUE(same);
  Report("temporaries of a killed run", static_cast<int>(planted),
         same && Temporaries(dir).empty() ? static_cast<int>(planted) : 0);
}

// --- A full disk ---------------------------------------------------------

// The disk that fills up: a tmpfs of the given size where root may mount one
// (a real file system's ENOSPC, metadata included), else the LD_PRELOAD
// shim that fails writes after a byte budget (tests/atlas/full_disk_shim.cc).
class FullDisk {
 public:
  explicit FullDisk(const fs::path& mount_point) : point_(mount_point) {
    fs::create_directories(point_);
    const char* forced = std::getenv("ATLAS_TEST_FULL_DISK");  // "shim" to test the shim here
    tmpfs_ = ::geteuid() == 0 && !(forced && std::string(forced) == "shim") && Mount("size=64m") &&
             Unmount();
  }
  ~FullDisk() {
    if (mounted_) Unmount();
  }
  bool tmpfs() const { return tmpfs_; }
  const fs::path& dir() const { return point_; }

  // Room for `bytes` from now on; the environment of the run that fills it.
  // Whatever an earlier run left there is gone first.
  std::vector<std::string> Limit(long long bytes) {
    if (mounted_) Unmount();
    fs::remove_all(point_);
    fs::create_directories(point_);
    if (tmpfs_) {
      const long long kib = std::max(4LL, bytes / 1024);  // tmpfs counts whole 4 KiB pages
      EXPECT_TRUE(Mount("size=" + std::to_string(kib) + "k"));
      return {};
    }
    return {"LD_PRELOAD=" ATLAS_FULL_DISK_SHIM, "ATLAS_FULL_DISK_DIR=" + point_.string(),
            "ATLAS_FULL_DISK_BYTES=" + std::to_string(bytes)};
  }
  // Space is back: the files stay where they are.
  void Lift() {
    if (tmpfs_) {
      EXPECT_EQ(std::system(("mount -o remount,size=64m '" + point_.string() + "'").c_str()), 0);
    }
  }
  // Bytes in use below the mount point (what a run needs).
  long long Used() const {
    if (tmpfs_) {
      struct statvfs info {};
      ::statvfs(point_.c_str(), &info);
      return static_cast<long long>(info.f_blocks - info.f_bfree) * info.f_frsize;
    }
    long long bytes = 0;
    for (const auto& entry : fs::recursive_directory_iterator(point_)) {
      if (entry.is_regular_file()) bytes += static_cast<long long>(entry.file_size());
    }
    return bytes;
  }
  bool Mount(const std::string& options) {
    mounted_ = std::system(("mount -t tmpfs -o " + options + " atlas-full-disk '" +
                            point_.string() + "' 2>/dev/null")
                               .c_str()) == 0;
    return mounted_;
  }
  bool Unmount() {
    mounted_ = false;
    return std::system(("umount '" + point_.string() + "' 2>/dev/null").c_str()) == 0;
  }

 private:
  fs::path point_;
  bool tmpfs_ = false, mounted_ = false;
};

TEST(Fault, AFullDiskFailsCleanlyAndResumesToTheSameBytes) {
  const Reference& reference = Undisturbed();
  FullDisk disk(Scratch() / "disk");
  std::printf("full disk by %s\n", disk.tmpfs() ? "a tmpfs" : "the LD_PRELOAD shim");
  // What a whole run needs there: tiles kept, so that every byte ever
  // written is counted.
  disk.Limit(64LL << 20);
  const fs::path out = disk.dir() / "out";
  ASSERT_EQ(RunLogged(Args(out, {"--keep-tiles"}), "disk-measure"), 0);
  const long long needed = disk.Used();
  ASSERT_GT(needed, 0);
  // From a disk that is full at once to one that almost suffices.
  const std::vector<double> fractions = {0.0, 0.05, 0.15, 0.3, 0.5, 0.7, 0.85, 0.97};
  int survived = 0;
  for (double fraction : fractions) {
    const long long bytes = static_cast<long long>(fraction * static_cast<double>(needed));
    const std::vector<std::string> environment = disk.Limit(bytes);
    const pid_t pid = Spawn(Args(out), Scratch() / "disk.log", false, environment);
    const int status = Wait(pid);
    const std::string log = Slurp(Scratch() / "disk.log");
    // Failed cleanly: one error line (or, when only the drawing failed, a
    // warning and a finished result), never a crash.
    // The wall, hit while writing, or foreseen: a disk with less room than
    // the run's planned bytes (statvfs) is refused before anything is written.
    const bool full = log.find("No space left on device") != std::string::npos ||
                      log.find("free on its file system") != std::string::npos;
    if (status != 0) {
      EXPECT_EQ(status, 1) << fraction << ": " << log;
      EXPECT_TRUE(IsOneLineError(log)) << fraction << ": " << log;
      EXPECT_TRUE(full) << fraction << ": " << log;
    }
    if (fraction < 0.5) {  // half the room cannot hold the run: it must have hit the wall
      const bool hit = full || log.find("drawing the figures failed") != std::string::npos;
      EXPECT_TRUE(hit) << fraction << ": " << log;
    }
    if (fs::exists(out / "manifest.json")) {  // a finished result is the right one
      EXPECT_EQ(Slurp(out / "atlas.csv"), reference.csv) << fraction;
    }
    disk.Lift();
    const int resumed = RunLogged(Args(out), "disk-resume");
    const bool same = Slurp(out / "atlas.csv") == reference.csv;
    EXPECT_EQ(resumed, 0) << fraction << ": " << Slurp(Scratch() / "disk-resume.log");
    EXPECT_TRUE(same) << fraction;
    EXPECT_TRUE(Temporaries(out).empty()) << fraction;
    if (resumed == 0 && same) ++survived;
  }
  Report("full disk", static_cast<int>(fractions.size()), survived);
  EXPECT_EQ(survived, static_cast<int>(fractions.size()));
}

}  // namespace

// A merge on a disk that fills up fails in one line, and leaves neither a
// temporary nor the --out it created (an atlas.nc.tmp.PID and an empty
// directory were left); with room again, it gives the undisturbed bytes.
TEST(Fault, AMergeOnAFullDiskLeavesNothingAndSucceedsOnceThereIsRoom) {
  const fs::path s1 = Scratch() / "merge-s1", s2 = Scratch() / "merge-s2";
  for (const auto& [dir, shard] : {std::pair{s1, "1/2"}, std::pair{s2, "2/2"}}) {
    std::vector<std::string> args = Args(dir, {"--shard", shard});
    ASSERT_EQ(RunLogged(args, "merge-shard"), 0) << Slurp(Scratch() / "merge-shard.log");
  }
  FullDisk disk(Scratch() / "merge-disk");
  const fs::path out = disk.dir() / "merged";
  const std::vector<std::string> merge = {"merge", s1.string(),  s2.string(),
                                          "--out", out.string(), "--no-render"};
  disk.Limit(64LL << 20);
  ASSERT_EQ(RunLogged(merge, "merge-measure"), 0) << Slurp(Scratch() / "merge-measure.log");
  const long long needed = disk.Used();
  // The undisturbed merge's bytes (that they are a plain run's is
  // AtlasRun.ShardedThenMergedGivesTheSameBytes').
  Reference reference;
  reference.csv = Slurp(out / "atlas.csv");
  ASSERT_FALSE(reference.csv.empty());
  // From no room at all to almost enough.
  const std::vector<double> fractions = {0.0, 0.2, 0.5, 0.8, 0.97};
  int survived = 0;
  for (double fraction : fractions) {
    const std::vector<std::string> environment =
        disk.Limit(static_cast<long long>(fraction * static_cast<double>(needed)));
    const int status = Wait(Spawn(merge, Scratch() / "merge-disk.log", false, environment));
    const std::string log = Slurp(Scratch() / "merge-disk.log");
    bool clean = true;
    if (status != 0) {
      clean = status == 1 && IsOneLineError(log) &&
              log.find("No space left on device") != std::string::npos && !fs::exists(out);
      EXPECT_TRUE(clean) << fraction << ": status " << status << ", exists " << fs::exists(out)
                         << ", " << log;
    } else {
      EXPECT_EQ(Slurp(out / "atlas.csv"), reference.csv) << fraction;
    }
    EXPECT_TRUE(Temporaries(disk.dir()).empty()) << fraction;
    disk.Lift();
    const int merged = RunLogged(merge, "merge-again");
    const bool same = Slurp(out / "atlas.csv") == reference.csv;
    EXPECT_EQ(merged, 0) << fraction << ": " << Slurp(Scratch() / "merge-again.log");
    EXPECT_TRUE(same) << fraction;
    if (clean && merged == 0 && same && Temporaries(disk.dir()).empty()) ++survived;
  }
  Report("merge on a full disk", static_cast<int>(fractions.size()), survived);
  EXPECT_EQ(survived, static_cast<int>(fractions.size()));
}

#if ATLAS_WITH_RENDER
// `figures` on a disk that fills up leaves no part of its set of tables and
// figures (and no temporary): all of them, or none.
TEST(Fault, FiguresOnAFullDiskWriteTheWholeSetOrNone) {
  const fs::path from = Scratch() / "figures-from";  // a result without figures: quicker
  ASSERT_EQ(RunLogged(Args(from, {"--no-render"}), "figures-from"), 0);
  FullDisk disk(Scratch() / "figures-disk");
  const fs::path out = disk.dir() / "figs";
  const std::vector<std::string> figures = {"figures", "--from", from.string(), "--out",
                                            out.string()};
  disk.Limit(64LL << 20);
  ASSERT_EQ(RunLogged(figures, "figures-measure"), 0) << Slurp(Scratch() / "figures-measure.log");
  std::vector<std::string> set;
  for (const auto& entry : fs::directory_iterator(out)) set.push_back(entry.path().filename());
  ASSERT_EQ(set.size(), 5u);  // table_a7.{md,tex}, figure1.{png,pdf,svg}
  const long long needed = disk.Used();
  const std::vector<double> fractions = {0.0, 0.3, 0.6, 0.9};
  int survived = 0;
  for (double fraction : fractions) {
    const std::vector<std::string> environment =
        disk.Limit(static_cast<long long>(fraction * static_cast<double>(needed)));
    const int status = Wait(Spawn(figures, Scratch() / "figures-disk.log", false, environment));
    const std::string log = Slurp(Scratch() / "figures-disk.log");
    int present = 0;
    for (const std::string& name : set) present += fs::exists(out / name) ? 1 : 0;
    const bool whole_or_none = status == 0 ? present == 5 : present == 0;
    EXPECT_TRUE(whole_or_none) << fraction << ": status " << status << ", " << present << " files, "
                               << log;
    if (status != 0) {
      EXPECT_TRUE(IsOneLineError(log)) << fraction << ": " << log;
    }
    EXPECT_TRUE(Temporaries(disk.dir()).empty()) << fraction;
    disk.Lift();
    if (whole_or_none && Temporaries(disk.dir()).empty()) ++survived;
  }
  Report("figures on a full disk", static_cast<int>(fractions.size()), survived);
  EXPECT_EQ(survived, static_cast<int>(fractions.size()));
}
#endif
