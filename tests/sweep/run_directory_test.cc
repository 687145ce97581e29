#include "sweep/results/run_directory.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "files/digest.h"
#include "files/owned_files.h"
#include "sweep/config/config.h"

namespace atlas {
namespace {

namespace fs = std::filesystem;

class RunDirectoryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = (fs::temp_directory_path() / ("atlas-rundir-" + std::to_string(::getpid()))).string();
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  void Write(const std::string& name, const std::string& text) {
    fs::create_directories((fs::path(dir_) / name).parent_path());
    std::ofstream(fs::path(dir_) / name, std::ios::binary) << text;
  }
  bool Exists(const std::string& name) const { return fs::exists(fs::path(dir_) / name); }

  // Runs `body` in a child process; its exit status.
  template <typename Body>
  static int InChild(Body body) {
    const pid_t pid = ::fork();
    if (pid == 0) ::_exit(body());
    int status = 0;
    ::waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }

  std::string dir_;
  SweepConfig config_;  // the defaults
};

TEST_F(RunDirectoryTest, LockIsSharedWithinTheProcessAndRefusedToAnother) {
  DirectoryLock::Handle first = DirectoryLock::Acquire(dir_);
  EXPECT_EQ(DirectoryLock::Acquire(dir_), first);         // same process: the same lock
  EXPECT_EQ(DirectoryLock::Acquire(dir_ + "/."), first);  // however DIR is spelled
  const std::string parent_pid = std::to_string(::getpid());
  // Another process: refused, with the holder's pid in the message.
  EXPECT_EQ(InChild([&] {
              try {
                DirectoryLock::Acquire(dir_);
              } catch (const std::runtime_error& e) {
                const std::string what = e.what();
                return what.find("in use by another atlas process (pid " + parent_pid + ")") !=
                               std::string::npos
                           ? 0
                           : 2;
              }
              return 1;
            }),
            0);
  first.reset();
  // Released when the last handle goes: the other process gets it.
  EXPECT_EQ(InChild([&] {
              DirectoryLock::Acquire(dir_);
              return 0;
            }),
            0);
}

TEST_F(RunDirectoryTest, LockRefusesAFileWhereTheDirectoryShouldBe) {
  Write("file", "x");
  EXPECT_THROW(DirectoryLock::Acquire(dir_ + "/file"), std::runtime_error);
  EXPECT_THROW(DirectoryLock::Acquire(dir_ + "/file/sub"), std::runtime_error);
}

TEST_F(RunDirectoryTest, AbsentEmptyAndOwnDirectoriesAreFree) {
  EXPECT_EQ(ForeignContents(dir_, config_), "");  // absent
  fs::create_directories(dir_ + "/tiles");        // empty folders hold nothing
  Write(kLockFileName, "123\n");
  EXPECT_EQ(ForeignContents(dir_, config_), "");
  Write("config.toml", CanonicalToml(config_));
  Write("tiles/tile-000000.bin", "whatever: tiles are checked one by one");
  Write(TemporaryPathFor("atlas.csv").string(), "a killed run's temporary");
  EXPECT_EQ(ForeignContents(dir_, config_), "");
}

TEST_F(RunDirectoryTest, AnotherConfigsResultIsForeign) {
  SweepConfig other = config_;
  other.seed = 9;
  Write("config.toml", CanonicalToml(other));
  const std::string why = ForeignContents(dir_, config_);
  EXPECT_NE(why.find("holds the result of another config"), std::string::npos) << why;
  EXPECT_NE(why.find("--resume` and no CONFIG"), std::string::npos) << why;
  EXPECT_NE(why.find("--force"), std::string::npos) << why;
  EXPECT_EQ(ForeignContents(dir_, other), "");
}

TEST_F(RunDirectoryTest, AResultWithoutConfigTomlIsJudgedByItsManifest) {
  Write("manifest.json", R"({"config_hash": ")" + Hex64(ConfigHash(config_)) + R"("})");
  Write("atlas.csv", "panel\n");
  EXPECT_EQ(ForeignContents(dir_, config_), "");
  Write("manifest.json", R"({"config_hash": "0000000000000001"})");
  EXPECT_NE(ForeignContents(dir_, config_).find("another config"), std::string::npos);
  Write("manifest.json", "not json");
  EXPECT_NE(ForeignContents(dir_, config_).find("config is unknown"), std::string::npos);
}

TEST_F(RunDirectoryTest, FilesNoRunWritesAreForeignAndNamed) {
  Write("notes.txt", "mine");
  Write("paper.tex", "mine too");
  const std::string why = ForeignContents(dir_, config_);
  EXPECT_NE(why.find("'notes.txt' and 'paper.tex'"), std::string::npos) << why;
  for (int k = 0; k < 4; ++k) Write("more-" + std::to_string(k), "");
  EXPECT_NE(ForeignContents(dir_, config_).find("and 3 more"),
            std::string::npos);  // 6 named as 3 + 3
}

TEST_F(RunDirectoryTest, AShardRefusesAnotherShardAndAWholeResult) {
  Write("config.toml", CanonicalToml(config_));
  Write("shard.json", R"({"shard": {"index": 1, "count": 3}})");
  EXPECT_EQ(ForeignContents(dir_, config_, 1, 3), "");
  EXPECT_NE(ForeignContents(dir_, config_, 2, 3).find("holds shard 1/3"), std::string::npos);
  EXPECT_NE(ForeignContents(dir_, config_, 1, 4).find("holds shard 1/3"), std::string::npos);
  fs::remove(dir_ + "/shard.json");
  Write("manifest.json", "{}");
  EXPECT_NE(ForeignContents(dir_, config_, 1, 3).find("finished result"), std::string::npos);
  EXPECT_EQ(ForeignContents(dir_, config_), "");  // the whole run may redo it
}

TEST_F(RunDirectoryTest, StaleTemporariesGoAndEverythingElseStays) {
  Write("atlas.csv", "kept");
  Write("tiles/tile-000003.bin", "kept");
  Write("panels/mle_mean_0.png", "kept");
  // A killed writer's temporaries, by the one rule (another pid's).
  const std::vector<std::string> stale = {
      ".atlas-tmp.4242.0.atlas.csv", ".atlas-tmp.4242.1.manifest.json",
      "tiles/.atlas-tmp.4242.2.tile-000003.bin", "panels/.atlas-tmp.4242.3.mle_mean_0.png",
      ".atlas-tmp.77.0.atlas.pdf"};
  for (const std::string& name : stale) Write(name, "");
  // The user's files that the old rules took for temporaries.
  const std::vector<std::string> kept = {"notes.tmp.txt",
                                         ".photo.png.ABC123",
                                         "atlas.csv.tmp.4242.0",
                                         "tiles/tile-000003.bin.tmp.1.2",
                                         "panels/.mle_mean.png.Ab12Cd",
                                         ".atlas-tmp.x.0.atlas.csv"};
  for (const std::string& name : kept) Write(name, "mine");
  EXPECT_EQ(RemoveStaleTemporaries(dir_), static_cast<int>(stale.size()));
  for (const std::string& name : stale) EXPECT_FALSE(Exists(name)) << name;
  for (const std::string& name : kept) EXPECT_TRUE(Exists(name)) << name;
  EXPECT_TRUE(Exists("atlas.csv"));
  EXPECT_TRUE(Exists("tiles/tile-000003.bin"));
  EXPECT_TRUE(Exists("panels/mle_mean_0.png"));
  EXPECT_EQ(RemoveStaleTemporaries(dir_), 0);
}

TEST_F(RunDirectoryTest, FilesOfTheUsersInTilesAndPanelsAreForeignAndSurviveARemoval) {
  Write("config.toml", CanonicalToml(config_));
  Write("tiles/tile-000003.bin", "ours");
  Write("panels/mle_mean_0.png", "ours");
  EXPECT_EQ(ForeignContents(dir_, config_), "");
  Write("tiles/notes.tmp.txt", "mine");
  Write("panels/.photo.png.ABC123", "mine");
  const std::string why = ForeignContents(dir_, config_);
  EXPECT_NE(why.find("'panels/.photo.png.ABC123' and 'tiles/notes.tmp.txt'"), std::string::npos)
      << why;
  RemoveResultEntries(dir_);
  EXPECT_FALSE(Exists("tiles/tile-000003.bin"));
  EXPECT_FALSE(Exists("panels/mle_mean_0.png"));
  EXPECT_TRUE(Exists("tiles/notes.tmp.txt"));
  EXPECT_TRUE(Exists("panels/.photo.png.ABC123"));
  // A tiles/ that is a link is foreign itself, and nothing is removed through it.
  fs::remove_all(dir_ + "/tiles");
  const std::string elsewhere = dir_ + "-elsewhere";
  fs::create_directories(elsewhere);
  std::ofstream(elsewhere + "/tile-000001.bin") << "not ours";
  fs::create_directory_symlink(elsewhere, dir_ + "/tiles");
  EXPECT_NE(ForeignContents(dir_, config_).find("'tiles (a symbolic link)'"), std::string::npos);
  RemoveResultEntries(dir_);
  EXPECT_TRUE(fs::exists(elsewhere + "/tile-000001.bin"));
  fs::remove_all(elsewhere);
}

TEST_F(RunDirectoryTest, FigureListIsARunsOwnAndGoesWithTheFigures) {
  Write("config.toml", CanonicalToml(config_));
  Write(kFigureListFile, "{}");
  Write("atlas.png", "ours");
  Write("panels/mle_mean_0.png", "ours");
  Write("notes.txt", "mine");
  // Only notes.txt is in the way, not the render's record.
  const std::string why = ForeignContents(dir_, config_);
  EXPECT_NE(why.find("holds 'notes.txt', which"), std::string::npos) << why;
  RemoveRenderedFigures(dir_);
  EXPECT_FALSE(Exists(kFigureListFile));
  EXPECT_FALSE(Exists("atlas.png"));
  EXPECT_FALSE(Exists("panels"));
  EXPECT_TRUE(Exists("config.toml"));
  EXPECT_TRUE(Exists("notes.txt"));
}

TEST_F(RunDirectoryTest, RemoveResultEntriesKeepsTheLockAndForeignFiles) {
  Write("config.toml", "x");
  Write("tiles/tile-000000.bin", "x");
  Write("atlas.csv", "x");
  Write(kLockFileName, "1\n");
  Write("notes.txt", "mine");
  RemoveResultEntries(dir_);
  EXPECT_FALSE(Exists("config.toml"));
  EXPECT_FALSE(Exists("tiles"));
  EXPECT_FALSE(Exists("atlas.csv"));
  EXPECT_TRUE(Exists(kLockFileName));
  EXPECT_TRUE(Exists("notes.txt"));
}

TEST_F(RunDirectoryTest, ResumeWithoutConfigReadsTheDirectorysOwn) {
  SweepConfig config, mine = config_;
  mine.nx = 7;  // anything but the default
  std::string source, error;
  EXPECT_FALSE(LoadDirectoryConfig(dir_, {}, &config, &source, &error));
  EXPECT_NE(error.find("holds no run to resume"), std::string::npos) << error;
  Write("config.toml", CanonicalToml(mine));
  ASSERT_TRUE(LoadDirectoryConfig(dir_, {}, &config, &source, &error)) << error;
  EXPECT_EQ(CanonicalToml(config), CanonicalToml(mine));
  EXPECT_EQ(source, dir_ + "/config.toml");
  ASSERT_TRUE(LoadDirectoryConfig(dir_, {"grid.ny=5"}, &config, &source, &error)) << error;
  EXPECT_EQ(config.ny, 5);
}

}  // namespace
}  // namespace atlas
