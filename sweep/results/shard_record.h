// A shard's record, DIR/shard.json: what `atlas run --shard K/N` writes when
// its share of the tiles is complete, and what `atlas merge` reads. It is a
// file users can open, copy and edit by hand, so every key merge relies on
// is checked for presence, type and range before anything uses it (a count
// of 0 divided by zero; a missing key was undefined behaviour).
//
//   atlas::ShardRecord shard;
//   std::string error;
//   if (!atlas::ReadShardRecord("out/shards/3", &shard, &error)) throw std::runtime_error(error);
//   // error: "out/shards/3/shard.json: key 'shard.count': must be >= 1, got 0"
#ifndef ATLAS_SWEEP_RESULTS_SHARD_RECORD_H_
#define ATLAS_SWEEP_RESULTS_SHARD_RECORD_H_

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace atlas {

// A shard record names at most 2^24 tiles, each in about 9 bytes, beside
// the config: far below this bound, which is also that of a manifest (the
// same keys, and the shards' timings of a merge).
inline constexpr std::uint64_t kMaxShardRecordBytes = std::uint64_t{1} << 28;

struct ShardRecord {
  std::string config_hash;    // 16 hex digits, of config_toml
  std::string config_toml;    // the canonical config
  std::string config_source;  // where the config came from
  int index = 0;              // K of K/N, 1 ≤ K ≤ N
  int count = 0;              // N
  std::vector<int> tiles;     // the shard's tiles: t mod N = K − 1
  int threads = 0, ranks = 0;
  nlohmann::json timings;  // an object with wall_seconds ≥ 0
};

// Reads and validates DIR/shard.json. False with one line naming the file
// and the key when it is missing, not JSON, or any key is absent, of the
// wrong type or out of range.
bool ReadShardRecord(const std::string& dir, ShardRecord* record, std::string* error);

}  // namespace atlas

#endif  // ATLAS_SWEEP_RESULTS_SHARD_RECORD_H_
