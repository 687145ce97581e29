#include "sweep/results/shard_record.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

namespace atlas {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

class ShardRecordTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = (fs::temp_directory_path() / ("atlas-shard-" + std::to_string(::getpid()))).string();
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // What `atlas run --shard 2/3` writes for a sweep of 8 tiles (2 and 5 are
  // its t mod 3 = 1), less the manifest keys merge does not read.
  static Json Valid() {
    return {{"config_hash", "0123456789abcdef"},
            {"config_toml", "[grid]\nnx = 4\n"},
            {"config_source", "mine.toml"},
            {"threads", 2},
            {"ranks", 1},
            {"timings", {{"wall_seconds", 1.5}}},
            {"shard", {{"index", 2}, {"count", 3}, {"tiles", {1, 4, 7}}}}};
  }
  void Write(const std::string& text) { std::ofstream(dir_ + "/shard.json") << text; }
  std::string Error(const Json& json) {
    Write(json.dump());
    ShardRecord record;
    std::string error;
    EXPECT_FALSE(ReadShardRecord(dir_, &record, &error)) << json.dump();
    return error;
  }

  std::string dir_;
};

TEST_F(ShardRecordTest, AValidRecordReadsBack) {
  Write(Valid().dump(2));
  ShardRecord record;
  std::string error;
  ASSERT_TRUE(ReadShardRecord(dir_, &record, &error)) << error;
  EXPECT_EQ(record.index, 2);
  EXPECT_EQ(record.count, 3);
  EXPECT_EQ(record.tiles, (std::vector<int>{1, 4, 7}));
  EXPECT_EQ(record.config_hash, "0123456789abcdef");
  EXPECT_EQ(record.timings["wall_seconds"].get<double>(), 1.5);
}

// Each hand edit is refused with the file and the key; none crashes (count
// 0 divided by zero in merge, a missing key was undefined behaviour).
TEST_F(ShardRecordTest, EveryKeyIsCheckedAndNamed) {
  struct Edit {
    std::function<void(Json&)> apply;
    std::string named;
  };
  const std::vector<Edit> edits = {
      {[](Json& j) { j["shard"]["count"] = 0; },
       "key 'shard.count': must be in [1, 16777216], got 0"},
      {[](Json& j) { j["shard"]["count"] = -3; }, "key 'shard.count'"},
      {[](Json& j) { j["shard"]["count"] = 1099511627776; }, "key 'shard.count'"},  // 2^40
      {[](Json& j) { j["shard"]["count"] = 18446744073709551615u; }, "key 'shard.count'"},
      {[](Json& j) { j["shard"]["count"] = "3"; }, "key 'shard.count': expected an integer"},
      {[](Json& j) { j["shard"]["count"] = 2.5; }, "key 'shard.count': expected an integer"},
      {[](Json& j) { j["shard"].erase("count"); }, "key 'shard.count' is missing"},
      {[](Json& j) { j["shard"]["index"] = 0; }, "key 'shard.index': must be in [1, 3]"},
      {[](Json& j) { j["shard"]["index"] = 4; }, "key 'shard.index': must be in [1, 3]"},
      {[](Json& j) { j["shard"]["index"] = nullptr; }, "key 'shard.index': expected an integer"},
      {[](Json& j) { j["shard"].erase("index"); }, "key 'shard.index' is missing"},
      {[](Json& j) { j["shard"]["tiles"] = 5; }, "key 'shard.tiles': expected an array"},
      {[](Json& j) {
         j["shard"]["tiles"] = {1, 5};
       },
       "tile 5 is not the next of shard 2/3"},
      {[](Json& j) {
         j["shard"]["tiles"] = {4, 1};
       },
       "tile 1 is not the next of shard 2/3"},
      {[](Json& j) { j["shard"]["tiles"] = {-2}; }, "key 'shard.tiles': must be in"},
      {[](Json& j) { j["shard"] = Json::array(); }, "key 'shard': expected an object"},
      {[](Json& j) { j.erase("shard"); }, "key 'shard' is missing"},
      {[](Json& j) { j.erase("config_hash"); }, "key 'config_hash' is missing"},
      {[](Json& j) { j["config_hash"] = 7; }, "key 'config_hash': expected a string"},
      {[](Json& j) { j["config_hash"] = "xyz"; }, "key 'config_hash': expected 16 hexadecimal"},
      {[](Json& j) { j.erase("config_toml"); }, "key 'config_toml' is missing"},
      {[](Json& j) { j["config_toml"] = Json::object(); }, "key 'config_toml': expected a string"},
      {[](Json& j) { j.erase("config_source"); }, "key 'config_source' is missing"},
      {[](Json& j) { j["threads"] = 0; }, "key 'threads': must be in [1,"},
      {[](Json& j) { j.erase("ranks"); }, "key 'ranks' is missing"},
      {[](Json& j) { j.erase("timings"); }, "key 'timings' is missing"},
      {[](Json& j) { j["timings"] = 3; }, "key 'timings': expected an object"},
      {[](Json& j) { j["timings"].erase("wall_seconds"); },
       "key 'timings.wall_seconds' is missing"},
      {[](Json& j) { j["timings"]["wall_seconds"] = -1; }, "key 'timings.wall_seconds'"},
      {[](Json& j) { j = Json::array(); }, "expected a JSON object"},
  };
  for (const Edit& edit : edits) {
    Json json = Valid();
    edit.apply(json);
    const std::string error = Error(json);
    EXPECT_EQ(error.rfind(dir_ + "/shard.json: ", 0), 0u) << error;
    EXPECT_NE(error.find(edit.named), std::string::npos) << error;
  }
}

TEST_F(ShardRecordTest, MissingGarbageAndDirectoriesAreRefused) {
  ShardRecord record;
  std::string error;
  EXPECT_FALSE(ReadShardRecord(dir_, &record, &error));
  EXPECT_EQ(error, dir_ + ": no shard.json (not a finished shard)");
  for (const std::string text : {"", "{", "\x01\x02\xff", "{\"shard\": }"}) {
    Write(text);
    EXPECT_FALSE(ReadShardRecord(dir_, &record, &error));
    EXPECT_NE(error.find("not JSON"), std::string::npos) << error;
  }
  fs::remove(dir_ + "/shard.json");
  fs::create_directories(dir_ + "/shard.json");
  EXPECT_FALSE(ReadShardRecord(dir_, &record, &error));
  EXPECT_EQ(error, dir_ + "/shard.json: is a directory, not a regular file");
}

}  // namespace
}  // namespace atlas
