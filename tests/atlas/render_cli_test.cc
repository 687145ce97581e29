// `atlas render DIR` over an earlier render, as the user sees it: what it
// says about the files it kept, and its refusal of a malformed figures.json.
// (What it removes and records: tests/figures/atlas_figure_test.cc.)
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/atlas/run_atlas.h"

namespace atlas {
namespace {

namespace fs = std::filesystem;
using testing::ExpectOneLineError;
using testing::Result;
using testing::RunAtlas;
using testing::Scratch;
using testing::Slurp;

// A finished result without figures: 2 μ panels of 3 × 3 cells, 2 samples
// of T = 20 (a fraction of a second).
fs::path SmallResult(const std::string& name) {
  const fs::path out = Scratch() / name;
  const Result r = RunAtlas("run --out " + out.string() +
                            " --quiet --no-render --set grid.nx=3 --set grid.ny=3 --set "
                            "ensemble.samples=2 --set integration.time=20");
  EXPECT_EQ(r.status, 0) << r.err;
  return out;
}

// `atlas render OUT` of `layers` in `formats` (TOML arrays), at 50 dpi.
std::string RenderArguments(const fs::path& out, const std::string& layers,
                            const std::string& formats) {
  return "render " + out.string() + " --set 'render.layers=" + layers +
         "' --set 'render.formats=" + formats + "' --set render.dpi=50";
}

// Every file under `dir` but the lock (each command rewrites its pid) and
// its bytes.
std::map<std::string, std::string> Contents(const fs::path& dir) {
  std::map<std::string, std::string> contents;
  for (const fs::directory_entry& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file() && entry.path().filename() != ".atlas.lock")
      contents[entry.path().lexically_relative(dir).string()] = Slurp(entry.path().string());
  }
  return contents;
}

TEST(AtlasRender, AFigureChangedSinceItWasDrawnIsKeptWithOneWarningNamingIt) {
  if (!ATLAS_WITH_RENDER) GTEST_SKIP() << "built without rendering";
  const fs::path out = SmallResult("changed");
  const std::string manifest = Slurp((out / "manifest.json").string());
  const Result first =
      RunAtlas(RenderArguments(out, R"(["mle_mean","chaotic_fraction"])", R"(["png","pdf"])"));
  ASSERT_EQ(first.status, 0) << first.err;
  EXPECT_EQ(first.err, "");
  // The user edits a panel the first render wrote (two layers of μ, each on
  // both panels: the scalar curvature would be drawn once).
  const fs::path edited = out / "panels" / "chaotic_fraction_1.png";
  std::ofstream(edited, std::ios::app | std::ios::binary) << "edited";
  const std::string edited_bytes = Slurp(edited.string());

  const Result second = RunAtlas(RenderArguments(out, R"(["mle_mean"])", R"(["png"])"));
  ASSERT_EQ(second.status, 0) << second.err;
  EXPECT_EQ(second.err, "atlas: warning: " + edited.string() +
                            ": changed since the render that wrote it; kept (figures.json no "
                            "longer lists it)\n");
  // 1 layer × 2 panels and the atlas written; of the first render's 10, the
  // 3 written again and the edited one aside, 6 removed.
  EXPECT_NE(second.out.find("wrote 3 files"), std::string::npos) << second.out;
  EXPECT_NE(second.out.find("removed the previous render's 6 others"), std::string::npos)
      << second.out;
  EXPECT_EQ(Slurp(edited.string()), edited_bytes);
  EXPECT_FALSE(fs::exists(out / "atlas.pdf"));
  EXPECT_FALSE(fs::exists(out / "panels" / "chaotic_fraction_0.png"));
  // Neither render rewrote the manifest.
  EXPECT_EQ(Slurp((out / "manifest.json").string()), manifest);
}

TEST(AtlasRender, AMalformedFigureListIsOneLineErrorAndChangesNothing) {
  if (!ATLAS_WITH_RENDER) GTEST_SKIP() << "built without rendering";
  const fs::path out = SmallResult("malformed");
  ASSERT_EQ(RunAtlas(RenderArguments(out, R"(["mle_mean"])", R"(["png"])")).status, 0);
  std::ofstream(out / "figures.json", std::ios::binary) << R"({"files": [)";
  const std::map<std::string, std::string> before = Contents(out);
  ExpectOneLineError(RenderArguments(out, R"(["scalar_curvature"])", R"(["pdf"])"),
                     (out / "figures.json").string() + ": not valid JSON; remove it to render");
  // No file written, changed or removed.
  EXPECT_EQ(Contents(out), before);
}

}  // namespace
}  // namespace atlas
