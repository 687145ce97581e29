// The sweep's subcommands (run, plan, merge, render, figures) hold to the
// interface contract for bad input: one line "atlas: error: …" naming the culprit,
// a non-zero exit, nothing on stdout. Every case fails before any cell is
// computed, so the whole test takes well under a second.
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/atlas/run_atlas.h"

namespace {

using atlas::testing::ExpectOneLineError;
using atlas::testing::TempPath;

// A regular file where a directory is expected: writing below it fails with
// ENOTDIR even for root, which a read-only directory would not stop.
std::string RegularFile() {
  const std::string path = TempPath("a-file");
  std::ofstream(path) << "not a directory\n";
  return path;
}

std::string EmptyDirectory() {
  const std::string path = TempPath("empty-dir");
  std::filesystem::create_directories(path);
  return path;
}

TEST(SweepCli, RunRejectsBadInput) {
  const std::string out = " --out " + TempPath("run-out");
  const std::string file = RegularFile();
  ExpectOneLineError("run /nonexistent/atlas.toml" + out, "/nonexistent/atlas.toml");
  ExpectOneLineError(std::string("run ") + ATLAS_SOURCE_DIR + out, "is a directory");
  ExpectOneLineError("run --threads -1" + out, "--threads");
  ExpectOneLineError("run --shard 3/2" + out, "--shard");  // K > N
  ExpectOneLineError("run --shard 0/2" + out, "--shard");  // K counts from 1
  ExpectOneLineError("run --shard 1/2x" + out, "--shard");
  ExpectOneLineError("run --set grid.nx=0" + out, "grid.nx");
  ExpectOneLineError("run --set grid.nz=4" + out, "grid.nz");
  ExpectOneLineError("run --set grid.nx=2 --set grid.ny=2 --out " + file + "/sub", file);
}

TEST(SweepCli, PlanRejectsBadInput) {
  ExpectOneLineError("plan /nonexistent/atlas.toml", "/nonexistent/atlas.toml");
  ExpectOneLineError("plan --cells 0", "--cells");
  ExpectOneLineError("plan --threads -1", "--threads");
}

TEST(SweepCli, MergeRejectsADirectoryThatIsNoShard) {
  const std::string dir = EmptyDirectory();
  ExpectOneLineError("merge " + dir + " --out " + TempPath("merged"), "no shard.json");
}

TEST(SweepCli, RenderRejectsADirectoryWithoutResult) {
  const std::string dir = EmptyDirectory();
  if (!ATLAS_WITH_RENDER) {
    ExpectOneLineError("render " + dir, "without rendering");
    return;
  }
  ExpectOneLineError("render " + dir, "no finished result");
  ExpectOneLineError("render /nonexistent/result", "not a directory");
}

TEST(SweepCli, FiguresRejectsBadInput) {
  const std::string file = RegularFile();
  if (!ATLAS_WITH_RENDER) {
    ExpectOneLineError("figures --out " + TempPath("figures"), "without rendering");
    return;
  }
  ExpectOneLineError("figures --out " + TempPath("figures") + " --from " + EmptyDirectory(),
                     "--from");
  ExpectOneLineError("figures --out " + file + "/figures", file);
}

}  // namespace
