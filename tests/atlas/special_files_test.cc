// The bad-input and fault suite over special files and foreign files: every
// file a command reads (a result's manifest.json, atlas.csv, atlas.nc and
// config.toml; a shard's shard.json and tiles; a run's tiles under
// --resume) is replaced in turn by each special file of the shared table
// (tests/special_files.h: a FIFO, links to /dev/zero and /dev/null, a
// directory, a link to a FIFO, a socket). The command must not block and
// must not read without bound: it either refuses in one line
// "atlas: error: …", writing nothing, or (a run resuming over a damaged
// tile or manifest) recomputes and gives the undisturbed bytes. Then
// merge's guards (its --out: an input, locked, another config's, foreign
// files), writes through symbolic links, and the files of a user's that the
// old rule for temporaries deleted.
//
// Each test prints its counts: tried, refused in one line, survived.
#include "tests/special_files.h"

#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <future>
#include <map>
#include <string>
#include <vector>

#include "files/owned_files.h"
#include "sweep/results/run_directory.h"
#include "tests/atlas/sweep_harness.h"

namespace {

namespace fs = std::filesystem;
using atlas::testing::RunAtlas;
using atlas::testing::Scratch;
using atlas::testing::Slurp;
using atlas::testing::Temporaries;
using Clock = std::chrono::steady_clock;

// 2 panels × 2 × 2 cells in tiles of one cell: 8 tiles, a fraction of a
// second.
constexpr const char* kConfig =
    "[grid]\nnx = 2\nny = 2\n[ensemble]\nsamples = 2\n[integration]\ntime = 20.0\n"
    "[sweep]\ntile = 1\n";

// A finished result with its tiles (R), and the two shards of the same
// config (S1, S2), once per test process.
struct Base {
  fs::path dir, config;
  std::string csv;
};

const Base& Prepared() {
  static const Base base = [] {
    Base b;
    b.dir = Scratch() / "special-base";
    fs::create_directories(b.dir);
    b.config = b.dir / "c.toml";
    std::ofstream(b.config) << kConfig;
    const std::string c = b.config.string(), d = b.dir.string();
    EXPECT_EQ(RunAtlas("run " + c + " --out " + d + "/R --keep-tiles --no-render --quiet").status,
              0);
    EXPECT_EQ(RunAtlas("run " + c + " --out " + d + "/S1 --shard 1/2 --quiet").status, 0);
    EXPECT_EQ(RunAtlas("run " + c + " --out " + d + "/S2 --shard 2/2 --quiet").status, 0);
    b.csv = Slurp(b.dir / "R" / "atlas.csv");
    EXPECT_FALSE(b.csv.empty());
    return b;
  }();
  return base;
}

// A fresh copy of the base in `dir`: D (the result), S1, S2, c.toml.
void CopyBase(const fs::path& dir) {
  const Base& base = Prepared();
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy(base.dir / "R", dir / "D", fs::copy_options::recursive);
  fs::copy(base.dir / "S1", dir / "S1", fs::copy_options::recursive);
  fs::copy(base.dir / "S2", dir / "S2", fs::copy_options::recursive);
  fs::copy_file(base.config, dir / "c.toml");
}

bool OneLineError(const atlas::testing::Result& r) {
  return r.status != 0 && r.out.empty() && atlas::testing::IsOneLineError(r.err);
}

struct Counts {
  int tried = 0, refused = 0, survived = 0;
  void Print(const char* what) const {
    ::testing::Test::RecordProperty("tried", tried);
    ::testing::Test::RecordProperty("refused_in_one_line", refused);
    ::testing::Test::RecordProperty("survived", survived);
    std::printf("%s: %d tried, %d refused in one line, %d survived with identical bytes\n", what,
                tried, refused, survived);
  }
};

struct Timed {
  atlas::testing::Result result;
  double seconds = 0;
};

// `atlas COMMAND` in `dir`, its stdout and stderr in files beside `dir` (so
// that several run at once), timed.
Timed RunIn(const std::string& command, const fs::path& dir) {
  const std::string out = dir.string() + ".out", err = dir.string() + ".err";
  const Clock::time_point start = Clock::now();
  const int raw = std::system(("cd '" + dir.string() + "' && " + ATLAS_BINARY + " " + command +
                               " >'" + out + "' 2>'" + err + "'")
                                  .c_str());
  Timed timed{{WEXITSTATUS(raw), Slurp(out), Slurp(err)},
              std::chrono::duration<double>(Clock::now() - start).count()};
  fs::remove(out);
  fs::remove(err);
  return timed;
}

// A command that reads `target` (relative to the case's directory), with
// what it may do about a special file there.
struct Reader {
  std::string command;  // shell text, run in the case's directory
  std::string target;
  bool may_recompute = false;    // a run: recomputing gives the undisturbed bytes
  std::string unfinished = "";   // removed first ("D/manifest.json": the run is not finished)
  std::string not_created = "";  // a directory the command must not create on refusal
};

TEST(SpecialFiles, EveryReaderRefusesInOneLineOrRecomputesWithoutBlocking) {
  std::vector<Reader> readers = {
      {"merge S1 S2 --out M --no-render", "S1/shard.json", false, "", "M"},
      // Shard 2 holds the tiles t with t mod 2 = 1.
      {"merge S1 S2 --out M --no-render", "S2/tiles/tile-000003.bin", false, "", "M"},
      {"run --out D --resume --no-render --quiet", "D/config.toml"},
      {"run c.toml --out D --resume --no-render --quiet", "D/tiles/tile-000002.bin", true,
       "D/manifest.json"},
      {"run c.toml --out D --resume --no-render --quiet", "D/manifest.json", true},
  };
#if ATLAS_WITH_RENDER
  for (const char* file : {"manifest.json", "atlas.csv", "atlas.nc", "config.toml"}) {
    readers.push_back({"render D", std::string("D/") + file});
  }
  for (const char* file : {"manifest.json", "atlas.csv", "atlas.nc"}) {
    readers.push_back({"figures --from D --out F", std::string("D/") + file, false, "", "F"});
  }
#endif
  const Base& base = Prepared();
  Counts counts;
  int case_number = 0;
  // The kinds of one reader run at once, each in its own directory with its
  // own output files: the commands are independent, and most of their time
  // is the program's start.
  for (const Reader& reader : readers) {
    const auto& specials = atlas::testing::SpecialFiles();
    std::vector<fs::path> dirs;
    for (const atlas::testing::SpecialFile& special : specials) {
      const fs::path dir = Scratch() / ("special-" + std::to_string(case_number++));
      CopyBase(dir);
      if (!reader.unfinished.empty()) fs::remove(dir / reader.unfinished);
      fs::remove_all(dir / reader.target);
      ASSERT_TRUE(special.make(dir / reader.target)) << special.name;
      dirs.push_back(dir);
    }
    std::vector<std::future<Timed>> running;
    for (const fs::path& dir : dirs) {
      running.push_back(std::async(std::launch::async, RunIn, reader.command, dir));
    }
    for (std::size_t k = 0; k < specials.size(); ++k) {
      const fs::path& dir = dirs[k];
      const std::string what = reader.command + " with " + reader.target + " " + specials[k].name;
      const Timed timed = running[k].get();
      const atlas::testing::Result& r = timed.result;
      ++counts.tried;
      EXPECT_LT(timed.seconds, 60.0) << what;  // a blocked read would never return at all
      const bool refused = OneLineError(r);
      const bool survived =
          reader.may_recompute && r.status == 0 && Slurp(dir / "D" / "atlas.csv") == base.csv;
      EXPECT_TRUE(refused || survived) << what << ": status " << r.status << ", " << r.err;
      if (refused && !reader.may_recompute) {
        // It names the file it refused, in the open helper's words (no
        // reader's own check of the file's kind comes first).
        const std::string name = fs::path(reader.target).filename().string();
        EXPECT_NE(r.err.find(name), std::string::npos) << what << ": " << r.err;
        EXPECT_NE(r.err.find(specials[k].refusal), std::string::npos) << what << ": " << r.err;
      }
      if (!reader.not_created.empty()) {
        EXPECT_FALSE(fs::exists(dir / reader.not_created)) << what;
      }
      EXPECT_TRUE(Temporaries(dir).empty()) << what;
      counts.refused += refused ? 1 : 0;
      counts.survived += survived ? 1 : 0;
      fs::remove_all(dir);
    }
  }
  counts.Print("special files where a command reads");
  EXPECT_EQ(counts.refused + counts.survived, counts.tried);
}

// --- merge's guards --------------------------------------------------------

TEST(SpecialFiles, MergeFollowsRunsRulesForItsOut) {
  const Base& base = Prepared();
  const fs::path dir = Scratch() / "merge-guards";
  Counts counts;
  struct Guard {
    const char* what;
    std::function<void(const fs::path&)> prepare;
    std::string arguments;
    std::string named;  // in the one-line refusal
    std::string must_not_exist;
  };
  const std::vector<Guard> guards = {
      {"--out is an input", [](const fs::path&) {}, "merge S1 S2 --out S1 --no-render",
       "is the shard directory S1", ""},
      {"--out is an input by another name",
       [](const fs::path& d) { fs::create_directory_symlink("S2", d / "L"); },
       "merge S1 S2 --out L --no-render", "is the shard directory", ""},
      {"--out holds another config's result",
       [](const fs::path& d) {
         fs::create_directories(d / "M" / "tiles");
         std::ofstream(d / "M" / "config.toml") << "[ensemble]\nseed = 9\n";
       },
       "merge S1 S2 --out M --no-render", "holds the result of another config", "M/atlas.csv"},
      {"--out holds a user's file",
       [](const fs::path& d) {
         fs::create_directories(d / "M");
         std::ofstream(d / "M" / "notes.tmp.txt") << "mine";
       },
       "merge S1 S2 --out M --no-render", "'notes.tmp.txt', which no atlas run writes",
       "M/atlas.csv"},
      {"--out holds a user's file in tiles/",
       [](const fs::path& d) {
         fs::create_directories(d / "M" / "tiles");
         std::ofstream(d / "M" / "tiles" / ".photo.png.ABC123") << "mine";
       },
       "merge S1 S2 --out M --no-render", "'tiles/.photo.png.ABC123'", "M/atlas.csv"},
      {"--out is a symbolic link",
       [](const fs::path& d) {
         fs::create_directories(d / "elsewhere");
         fs::create_directory_symlink("elsewhere", d / "M");
       },
       "merge S1 S2 --out M --no-render", "is a symbolic link", "elsewhere/atlas.csv"},
      // What --force does not override (the result would go through a link).
      {"--out is a symbolic link, forced",
       [](const fs::path& d) {
         fs::create_directories(d / "elsewhere");
         fs::create_directory_symlink("elsewhere", d / "M");
       },
       "merge S1 S2 --out M --no-render --force", "is a symbolic link", "elsewhere/atlas.csv"},
      {"--out's panels/ is a symbolic link, forced",
       [](const fs::path& d) {
         fs::create_directories(d / "elsewhere");
         fs::create_directories(d / "M");
         fs::create_directory_symlink("../elsewhere", d / "M" / "panels");
       },
       "merge S1 S2 --out M --no-render --force", "'panels (a symbolic link)'", "M/atlas.csv"},
      {"a tile of a shard is missing",
       [](const fs::path& d) { fs::remove(d / "S2" / "tiles" / "tile-000005.bin"); },
       "merge S1 S2 --out M --no-render", "tile 5", "M"},
  };
  for (const Guard& guard : guards) {
    CopyBase(dir);
    guard.prepare(dir);
    std::map<std::string, std::string> shard_json = {{"S1", Slurp(dir / "S1" / "shard.json")},
                                                     {"S2", Slurp(dir / "S2" / "shard.json")}};
    const atlas::testing::Result r = RunAtlas(guard.arguments, dir.string());
    ++counts.tried;
    const bool refused = OneLineError(r) && r.err.find(guard.named) != std::string::npos;
    EXPECT_TRUE(refused) << guard.what << ": " << r.err;
    if (!guard.must_not_exist.empty()) {
      EXPECT_FALSE(fs::exists(dir / guard.must_not_exist)) << guard.what;
    }
    for (const auto& [shard, json] : shard_json) {
      EXPECT_EQ(Slurp(dir / shard / "shard.json"), json) << guard.what;
      EXPECT_FALSE(fs::exists(dir / shard / "atlas.csv")) << guard.what;
    }
    EXPECT_TRUE(Temporaries(dir).empty()) << guard.what;
    counts.refused += refused ? 1 : 0;
  }

  // Another process holds --out (a run under way): refused, and that run's
  // directory is as it was.
  CopyBase(dir);
  fs::create_directories(dir / "M");
  {
    const atlas::DirectoryLock::Handle held = atlas::DirectoryLock::Acquire((dir / "M").string());
    const atlas::testing::Result r = RunAtlas("merge S1 S2 --out M --no-render", dir.string());
    ++counts.tried;
    const bool refused =
        OneLineError(r) && r.err.find("in use by another atlas process") != std::string::npos;
    EXPECT_TRUE(refused) << r.err;
    EXPECT_FALSE(fs::exists(dir / "M" / "manifest.json"));
    counts.refused += refused ? 1 : 0;
  }

  // With --force: the user's files stay, the result is the undisturbed run's.
  // Two of them are named with the words of the refusals --force cannot
  // override (a link, not a directory): the names are not the causes.
  CopyBase(dir);
  fs::create_directories(dir / "M" / "tiles");
  const std::vector<std::string> users = {"notes.tmp.txt", "tiles/.photo.png.ABC123",
                                          "symbolic link notes.txt", "is not a directory.txt"};
  for (const std::string& name : users) std::ofstream(dir / "M" / name) << "mine";
  const atlas::testing::Result forced =
      RunAtlas("merge S1 S2 --out M --no-render --force", dir.string());
  ++counts.tried;
  EXPECT_EQ(forced.status, 0) << forced.err;
  bool survived = forced.status == 0 && Slurp(dir / "M" / "atlas.csv") == base.csv;
  for (const std::string& name : users) {
    EXPECT_EQ(Slurp(dir / "M" / name), "mine") << name;
    survived = survived && Slurp(dir / "M" / name) == "mine";
  }
  EXPECT_TRUE(survived);
  counts.survived += survived ? 1 : 0;
  fs::remove_all(dir);
  counts.Print("merge's --out");
  EXPECT_EQ(counts.refused + counts.survived, counts.tried);
}

// --- Writes through links, and a killed render's leftovers --------------------

#if ATLAS_WITH_RENDER
TEST(SpecialFiles, RenderWritesThroughNoLinkAndRemovesOnlyItsOwnTemporaries) {
  const fs::path dir = Scratch() / "render-links";
  Counts counts;
  // panels/ a link into another directory: refused, that directory empty.
  CopyBase(dir);
  fs::create_directories(dir / "elsewhere");
  fs::create_directory_symlink("../elsewhere", dir / "D" / "panels");
  // SVG only: no GL context to start, the same writer and the same checks.
  const std::string render_svg = " --set 'render.formats=[\"svg\"]'";
  atlas::testing::Result r = RunAtlas("render D" + render_svg, dir.string());
  ++counts.tried;
  bool refused = OneLineError(r) && r.err.find("panels is a symbolic link") != std::string::npos;
  EXPECT_TRUE(refused) << r.err;
  EXPECT_TRUE(fs::is_empty(dir / "elsewhere"));
  counts.refused += refused ? 1 : 0;
  // DIR itself a link: refused, nothing written through it.
  fs::remove(dir / "D" / "panels");
  fs::create_directory_symlink("D", dir / "L");
  r = RunAtlas("render L", dir.string());
  ++counts.tried;
  refused = OneLineError(r) && r.err.find("is a symbolic link") != std::string::npos;
  EXPECT_TRUE(refused) << r.err;
  EXPECT_FALSE(fs::exists(dir / "D" / "atlas.png"));
  counts.refused += refused ? 1 : 0;
  // What a killed render left (its temporaries, by the one rule) is removed
  // by the next; the user's look-alikes stay.
  fs::create_directories(dir / "D" / "panels");
  for (const char* name : {"atlas.png", "atlas.svg", "panels/mle_mean_0.pdf"}) {
    std::ofstream(atlas::TemporaryPathFor(dir / "D" / name)) << "half";
  }
  const std::vector<std::string> users = {"D/notes.tmp.txt", "D/.photo.png.ABC123",
                                          "D/panels/.mle.png.Zz9Zz9", "D/panels/my_plot.png.bak"};
  for (const std::string& name : users) std::ofstream(dir / name) << "mine";
  r = RunAtlas("render D" + render_svg, dir.string());
  ++counts.tried;
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(Temporaries(dir).empty());
  bool kept = true;
  for (const std::string& name : users) kept = kept && Slurp(dir / name) == "mine";
  EXPECT_TRUE(kept);
  EXPECT_TRUE(fs::exists(dir / "D" / "atlas.svg"));
  counts.survived += r.status == 0 && kept && Temporaries(dir).empty() ? 1 : 0;
  fs::remove_all(dir);
  counts.Print("render and links");
  EXPECT_EQ(counts.refused + counts.survived, counts.tried);
}
#endif

// A run's foreign files: the names the old rule took for temporaries are
// refused without --force, and survive --force and --resume, at the top of
// DIR, in tiles/ and in panels/.
TEST(SpecialFiles, UsersFilesThatLookLikeTemporariesSurviveARun) {
  const Base& base = Prepared();
  const fs::path dir = Scratch() / "users-files";
  Counts counts;
  for (const char* name : {"D/notes.tmp.txt", "D/.photo.png.ABC123", "D/tiles/notes.tmp.txt",
                           "D/panels/.x.svg.q1w2e3"}) {
    CopyBase(dir);
    fs::remove(dir / "D" / "manifest.json");  // interrupted after its last tile
    fs::create_directories((dir / name).parent_path());
    std::ofstream(dir / name) << "mine";
    atlas::testing::Result r = RunAtlas("run c.toml --out D --resume --no-render", dir.string());
    ++counts.tried;
    const bool refused =
        OneLineError(r) && r.err.find("which no atlas run writes") != std::string::npos;
    EXPECT_TRUE(refused) << name << ": " << r.err;
    counts.refused += refused ? 1 : 0;
    r = RunAtlas("run c.toml --out D --resume --no-render --force --quiet", dir.string());
    ++counts.tried;
    const bool survived =
        r.status == 0 && Slurp(dir / "D" / "atlas.csv") == base.csv && Slurp(dir / name) == "mine";
    EXPECT_TRUE(survived) << name << ": " << r.err;
    counts.survived += survived ? 1 : 0;
  }
  fs::remove_all(dir);
  counts.Print("users' files in a run's directory");
  EXPECT_EQ(counts.refused + counts.survived, counts.tried);
}

}  // namespace
