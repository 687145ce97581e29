#include "draw/png_io.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "draw/render_error.h"
#include "files/atomic_file.h"
#include "tests/sweep/planted_link.h"

namespace atlas {
namespace {

namespace fs = std::filesystem;

fs::path FreshDirectory(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("atlas_render_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string Slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

int EntriesIn(const fs::path& dir) {
  return static_cast<int>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

// A 7×5 image with every byte distinct enough to catch a row or channel swap.
Image Pattern() {
  Image image(7, 5);
  for (int y = 0; y < 5; ++y) {
    for (int x = 0; x < 7; ++x) {
      image.Set(x, y,
                {static_cast<std::uint8_t>(30 * x), static_cast<std::uint8_t>(50 * y),
                 static_cast<std::uint8_t>(x * y), static_cast<std::uint8_t>(255 - 3 * x)});
    }
  }
  return image;
}

TEST(PngIo, RoundTripsPixelsAndTextChunks) {
  const fs::path dir = FreshDirectory("roundtrip");
  const Image image = Pattern();
  const std::vector<PngText> text = {
      {"Software", "atlas 0.1.0"},
      {"Config digest", "9f86d081884c7d65"},
      {"Command line", "atlas render out/atlas"},
      {"Title", "MEGNO, \u03bc = (1, 0, 0)"},  // UTF-8: stored as iTXt
  };
  WritePngAtomically(dir / "p.png", image, text);
  const PngFile back = ReadPng(dir / "p.png");
  EXPECT_EQ(back.image.width(), 7);
  EXPECT_EQ(back.image.height(), 5);
  EXPECT_EQ(back.image.bytes(), image.bytes());  // bit for bit, alpha included
  EXPECT_EQ(back.text, text);
  EXPECT_EQ(EntriesIn(dir), 1);  // no temporary left beside it
  // Readable by others as a plainly created file would be (umask 022 → 0644),
  // not a private 0600.
  const mode_t mask = ::umask(022);
  WritePngAtomically(dir / "q.png", image);
  ::umask(mask);
  EXPECT_EQ(fs::status(dir / "q.png").permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read |
                fs::perms::others_read);
  fs::remove_all(dir);
}

TEST(PngIo, PhysChunkRecordsTheResolution) {
  const fs::path dir = FreshDirectory("phys");
  WritePngAtomically(dir / "300.png", Pattern(), {}, 300);
  // 300 dpi = 300/0.0254 = 11811.02 px/m, stored as the integer 11811:
  // back as 11811 × 0.0254 = 299.9994 dpi.
  EXPECT_NEAR(ReadPng(dir / "300.png").dpi, 300, 1e-3);
  WritePngAtomically(dir / "none.png", Pattern());
  EXPECT_EQ(ReadPng(dir / "none.png").dpi, 0);  // no pHYs chunk
  fs::remove_all(dir);
}

// Limits the size of files this process may write, for one scope: writes
// past it fail with EFBIG (SIGXFSZ is ignored meanwhile), as on a full disk.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    getrlimit(RLIMIT_FSIZE, &saved_);
    previous_handler_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit limited = saved_;
    limited.rlim_cur = bytes;
    setrlimit(RLIMIT_FSIZE, &limited);
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &saved_);
    std::signal(SIGXFSZ, previous_handler_);
  }

 private:
  rlimit saved_{};
  void (*previous_handler_)(int) = nullptr;
};

TEST(PngIo, FailedWriteLeavesNoPartialFileAndKeepsTheOldOne) {
  const fs::path dir = FreshDirectory("failed");
  const fs::path target = dir / "atlas.png";
  WritePngAtomically(target, Pattern(), {{"Software", "old"}});
  const std::string before = Slurp(target);
  // 256×256 pixels of noise compress to far more than the 4096 bytes the
  // limit lets through, so the write fails after the header is out.
  Image noise(256, 256);
  std::uint32_t state = 12345;
  for (std::uint8_t& byte : noise.bytes()) {
    state = state * 1664525u + 1013904223u;  // Numerical Recipes LCG
    byte = static_cast<std::uint8_t>(state >> 24);
  }
  std::string message;
  {
    const FileSizeLimit limit(4096);
    try {
      WritePngAtomically(target, noise, {{"Software", "new"}});
    } catch (const RenderError& e) {
      message = e.what();
    }
  }
  EXPECT_NE(message.find(target.string()), std::string::npos)
      << "no error, or unnamed: " << message;
  EXPECT_EQ(Slurp(target), before);  // the old file, byte for byte
  EXPECT_EQ(EntriesIn(dir), 1);      // and no temporary beside it
  fs::remove_all(dir);
}

TEST(PngIo, BadKeywordIsRefusedBeforeAnythingIsWritten) {
  const fs::path dir = FreshDirectory("keyword");
  // PNG keywords are 1–79 characters (PNG spec §11.3.4).
  EXPECT_THROW(WritePngAtomically(dir / "k.png", Pattern(), {{std::string(80, 'k'), "v"}}),
               RenderError);
  EXPECT_THROW(WritePngAtomically(dir / "k.png", Pattern(), {{"", "v"}}), RenderError);
  EXPECT_EQ(EntriesIn(dir), 0);
  fs::remove_all(dir);
}

TEST(PngIo, MissingDirectoryIsAClearError) {
  const fs::path target = fs::temp_directory_path() / "atlas_no_such_dir_xyz" / "a.png";
  try {
    WritePngAtomically(target, Pattern());
    FAIL() << "expected a RenderError";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("atlas_no_such_dir_xyz"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(target));
}

// One writer for the drawings and the sweep's files: under an
// AtomicFileSet a PNG and an AtomicFile of the sweep's kind are both staged.
// Destroyed before Commit, the set leaves neither (the directory is empty);
// committed, both appear, and only they (2 entries, no temporary).
TEST(PngIo, AnAtomicFileSetStagesTheSweepsFilesWithTheDrawings) {
  const fs::path dir = FreshDirectory("set");
  const std::string csv = (dir / "atlas.csv").string();
  {
    AtomicFileSet files;
    WritePngAtomically(dir / "a.png", Pattern());
    WriteFileAtomically(csv, "panel\n");
    EXPECT_FALSE(fs::exists(dir / "a.png"));
    EXPECT_FALSE(fs::exists(csv));
  }
  EXPECT_EQ(EntriesIn(dir), 0);
  {
    AtomicFileSet files;
    WritePngAtomically(dir / "a.png", Pattern());
    AtomicFile file(csv);
    file.Write("panel\n");
    file.Commit();
    files.Commit();
  }
  EXPECT_EQ(Slurp(csv), "panel\n");
  EXPECT_EQ(ReadPng(dir / "a.png").image.bytes(), Pattern().bytes());
  EXPECT_EQ(EntriesIn(dir), 2);
  fs::remove_all(dir);
}

// A link planted at the temporary's predictable name is refused for a
// drawing as for the sweep's files (O_EXCL|O_NOFOLLOW): a RenderError, the
// link's target keeps its bytes, and no PNG appears.
TEST(PngIo, ALinkAtTheTemporarysNameIsRefused) {
  const fs::path dir = FreshDirectory("link");
  testing::ExpectALinkAtTheNextTemporaryIsRefused<RenderError>(
      dir / "p.png", [&] { WritePngAtomically(dir / "p.png", Pattern()); });
  EXPECT_FALSE(fs::exists(dir / "p.png"));
  fs::remove_all(dir);
}

TEST(PngIo, ReadingGarbageIsAClearError) {
  const fs::path dir = FreshDirectory("garbage");
  std::ofstream(dir / "bad.png") << "not a png at all";
  EXPECT_THROW(ReadPng(dir / "bad.png"), RenderError);
  EXPECT_THROW(ReadPng(dir / "missing.png"), RenderError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace atlas
