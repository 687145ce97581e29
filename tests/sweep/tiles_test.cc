#include "sweep/results/tiles.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "files/atomic_file.h"
#include "sweep/results/cell_codec.h"
#include "tests/sweep/planted_link.h"

namespace atlas {
namespace {

namespace fs = std::filesystem;

class TileFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("atlas-tiles-" + std::to_string(::getpid()));
    fs::create_directories(dir_ / "tiles");
    tile_.index = 3;
    tile_.config_hash = 0x1234;
    tile_.rect = TileRect{.panel = 1, .energy = 0, .i0 = 4, .ni = 2, .j0 = 0, .nj = 1};
    tile_.samples = 2;
    for (int k = 0; k < 2; ++k) {
      CellResult cell(2);
      cell.Set(Col("i"), 4 + k);
      cell.Set(Col("x"), 0.1 + 0.2 * k);  // 0.30000000000000004: every bit must survive
      cell.Set(Col("regime"), 4);
      cell.SetSample(Col("sample_mle"), 1, -0.0);
      tile_.cells.push_back(cell);
    }
    tile_.seconds = 0.5;
    path_ = TilePath(dir_.string(), 3);
    WriteFileAtomically(path_, SerializeTile(tile_));
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Read(std::string* reason) {
    TileData tile;
    if (ReadTile(path_, 3, tile_.rect, 0x1234, 2, &tile, reason)) {
      *reason = "ok";
      return FormatCsvRow(tile.cells[0]) + "|" + FormatCsvRow(tile.cells[1]) + "|" +
             (std::signbit(tile.cells[0].GetSample(Col("sample_mle"), 1)) ? "-0" : "+0");
    }
    return "";
  }
  std::string Contents() {
    std::ifstream file(path_, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(file), {});
  }
  void Overwrite(const std::string& text) { std::ofstream(path_, std::ios::binary) << text; }

  fs::path dir_;
  TileData tile_;
  std::string path_;
};

TEST_F(TileFileTest, RoundTrips) {
  std::string reason;
  EXPECT_EQ(Read(&reason),
            FormatCsvRow(tile_.cells[0]) + "|" + FormatCsvRow(tile_.cells[1]) + "|-0");
  EXPECT_NE(Read(&reason).find(",0.30000000000000004,"), std::string::npos);
  EXPECT_EQ(reason, "ok");
  // Nothing but the tile is left beside it: the temporary was renamed.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_ / "tiles"), fs::directory_iterator()), 1);
}

TEST_F(TileFileTest, DetectsAFlippedByte) {
  std::string text = Contents();
  text[text.size() / 2] ^= 0x10;
  Overwrite(text);
  std::string reason;
  EXPECT_EQ(Read(&reason), "");
  EXPECT_EQ(reason, "checksum mismatch");
}

TEST_F(TileFileTest, DetectsATornWrite) {
  const std::string text = Contents();
  Overwrite(text.substr(0, text.size() - 7));
  std::string reason;
  EXPECT_EQ(Read(&reason), "");
  EXPECT_NE(reason.find("truncated"), std::string::npos) << reason;
}

TEST_F(TileFileTest, RefusesATileOfAnotherConfigOrPlace) {
  TileData other;
  std::string reason;
  EXPECT_FALSE(ReadTile(path_, 3, tile_.rect, 0x9999, 2, &other, &reason));
  EXPECT_EQ(reason, "written by another configuration");
  EXPECT_FALSE(ReadTile(path_, 4, tile_.rect, 0x1234, 2, &other, &reason));
  EXPECT_EQ(reason, "holds another tile");
  fs::remove(path_);
  EXPECT_FALSE(ReadTile(path_, 3, tile_.rect, 0x1234, 2, &other, &reason));
  EXPECT_EQ(reason, "missing");
}

// A 10 × 7 panel in tiles of 4: 3 × 2 tiles, the last column 2 wide and
// the last row 3 high; panel 1 starts at tile 6.
// An AtomicFile dropped before Commit (a failure mid-write) leaves the old
// file as it was and no temporary beside it: the directory holds exactly the
// one tile SetUp wrote.
TEST_F(TileFileTest, UncommittedWriteLeavesTheOldFileAndNoTemporary) {
  const std::string before = Contents();
  {
    AtomicFile file(path_);
    file.Write("half a tile");
  }
  EXPECT_EQ(Contents(), before);
  int entries = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir_ / "tiles")) ++entries;
  EXPECT_EQ(entries, 1);
}

// A link planted at the temporary's predictable name is not followed: the
// write is refused and the link's target keeps its bytes (opened with
// O_TRUNC, the temporary truncated it through the link).
TEST_F(TileFileTest, ALinkAtTheTemporarysNameIsNotFollowed) {
  testing::ExpectALinkAtTheNextTemporaryIsRefused<std::runtime_error>(
      path_, [&] { AtomicFile file(path_); });
}

// A directory that does not exist is an error naming the temporary's path,
// and nothing is created.
TEST_F(TileFileTest, WriteIntoAMissingDirectoryThrowsAndCreatesNothing) {
  const std::string missing = (dir_ / "no-such-dir" / "file").string();
  try {
    WriteFileAtomically(missing, "x");
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir_ / "no-such-dir"));
}

TEST(TileLayout, CoversEveryCellOnce) {
  SweepConfig config;
  config.nx = 10;
  config.ny = 7;
  config.tile = 4;
  config.mu = {Vec3(1, 0, 0), Vec3(0, 0, 1)};
  const TileLayout layout(config);
  ASSERT_EQ(layout.count(), 12);
  std::vector<int> hits(2 * 10 * 7, 0);
  for (int t = 0; t < layout.count(); ++t) {
    const TileRect r = layout.Rect(t);
    for (int j = r.j0; j < r.j0 + r.nj; ++j) {
      for (int i = r.i0; i < r.i0 + r.ni; ++i) ++hits[(r.panel * 7 + j) * 10 + i];
    }
  }
  for (int hit : hits) EXPECT_EQ(hit, 1);
  EXPECT_EQ(layout.Rect(5).ni, 2);
  EXPECT_EQ(layout.Rect(5).nj, 3);
  EXPECT_EQ(layout.Rect(6).panel, 1);
}

}  // namespace
}  // namespace atlas
