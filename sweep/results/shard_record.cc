#include "sweep/results/shard_record.h"

#include <cctype>
#include <cstdint>
#include <optional>

#include "files/owned_files.h"
#include "sweep/config/config.h"
#include "sweep/results/manifest_keys.h"

namespace atlas {
namespace {

using Json = nlohmann::json;

// The value at `key` (dotted for messages) of `object`, or why not.
const Json* Member(const Json& object, const std::string& prefix, const char* key,
                   std::string* why) {
  if (!object.is_object() || !object.contains(key)) {
    *why = "key '" + prefix + key + "' is missing";
    return nullptr;
  }
  return &object[key];
}

std::optional<std::int64_t> Integer(const Json& value, const std::string& key, std::int64_t lower,
                                    std::int64_t upper, std::string* why) {
  std::optional<std::int64_t> number;
  if (value.is_number_unsigned()) {
    if (value.get<std::uint64_t>() <= static_cast<std::uint64_t>(upper)) {
      number = static_cast<std::int64_t>(value.get<std::uint64_t>());
    }
  } else if (value.is_number_integer()) {
    number = value.get<std::int64_t>();
  } else {
    *why = "key '" + key + "': expected an integer, got " + value.dump().substr(0, 40);
    return std::nullopt;
  }
  if (!number || *number < lower || *number > upper) {
    *why = "key '" + key + "': must be in [" + std::to_string(lower) + ", " +
           std::to_string(upper) + "], got " + value.dump();
    return std::nullopt;
  }
  return number;
}

bool String(const Json& value, const std::string& key, std::string* out, std::string* why) {
  if (!value.is_string()) {
    *why = "key '" + key + "': expected a string, got " + value.dump().substr(0, 40);
    return false;
  }
  *out = value.get<std::string>();
  return true;
}

bool Validate(const Json& json, ShardRecord* record, std::string* why) {
  if (!json.is_object()) {
    *why = "expected a JSON object";
    return false;
  }
  const Json* value = nullptr;
  if (!(value = Member(json, "", manifest_key::kConfigHash, why)) ||
      !String(*value, manifest_key::kConfigHash, &record->config_hash, why)) {
    return false;
  }
  bool hex = record->config_hash.size() == 16;
  for (char c : record->config_hash) hex = hex && std::isxdigit(static_cast<unsigned char>(c));
  if (!hex) {
    *why = "key 'config_hash': expected 16 hexadecimal digits, got '" + record->config_hash + "'";
    return false;
  }
  if (!(value = Member(json, "", manifest_key::kConfigToml, why)) ||
      !String(*value, manifest_key::kConfigToml, &record->config_toml, why)) {
    return false;
  }
  if (!(value = Member(json, "", manifest_key::kConfigSource, why)) ||
      !String(*value, manifest_key::kConfigSource, &record->config_source, why)) {
    return false;
  }
  for (auto [key, out] : {std::pair{manifest_key::kThreads, &record->threads},
                          {manifest_key::kRanks, &record->ranks}}) {
    if (!(value = Member(json, "", key, why))) return false;
    const auto number = Integer(*value, key, 1, 1 << 30, why);
    if (!number) return false;
    *out = static_cast<int>(*number);
  }
  if (!(value = Member(json, "", manifest_key::kTimings, why))) return false;
  if (!value->is_object()) {
    *why = "key 'timings': expected an object";
    return false;
  }
  record->timings = *value;
  if (!(value = Member(record->timings, "timings.", "wall_seconds", why))) return false;
  if (!value->is_number() || !(value->get<double>() >= 0)) {
    *why = "key 'timings.wall_seconds': expected a number >= 0, got " + value->dump();
    return false;
  }

  const Json* shard = Member(json, "", manifest_key::kShard, why);
  if (shard == nullptr) return false;
  if (!shard->is_object()) {
    *why = "key 'shard': expected an object {index, count, tiles}";
    return false;
  }
  if (!(value = Member(*shard, "shard.", "count", why))) return false;
  const auto count = Integer(*value, "shard.count", 1, kMaxSweepTiles, why);
  if (!count) return false;
  if (!(value = Member(*shard, "shard.", "index", why))) return false;
  const auto index = Integer(*value, "shard.index", 1, *count, why);
  if (!index) return false;
  record->count = static_cast<int>(*count);
  record->index = static_cast<int>(*index);
  if (!(value = Member(*shard, "shard.", "tiles", why))) return false;
  if (!value->is_array()) {
    *why = "key 'shard.tiles': expected an array of tile numbers";
    return false;
  }
  record->tiles.clear();
  for (const Json& tile : *value) {
    const auto t = Integer(tile, "shard.tiles", 0, kMaxSweepTiles - 1, why);
    if (!t) return false;
    if (*t % *count != *index - 1 || (!record->tiles.empty() && *t <= record->tiles.back())) {
      *why = "key 'shard.tiles': tile " + std::to_string(*t) + " is not the next of shard " +
             std::to_string(*index) + "/" + std::to_string(*count) +
             " (its tiles t have t mod N = K - 1, in increasing order)";
      return false;
    }
    record->tiles.push_back(static_cast<int>(*t));
  }
  return true;
}

}  // namespace

bool ReadShardRecord(const std::string& dir, ShardRecord* record, std::string* error) {
  const std::string path = dir + "/shard.json";
  InputFile file;
  std::string text;
  if (!file.Open(path, error)) {
    if (file.missing()) *error = dir + ": no shard.json (not a finished shard)";
    return false;
  }
  if (!file.ReadAll(kMaxShardRecordBytes, &text, error)) return false;
  const Json json = Json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (json.is_discarded()) {
    *error = path + ": not JSON (a shard record is written by `atlas run --shard K/N`)";
    return false;
  }
  std::string why;
  if (!Validate(json, record, &why)) {
    *error = path + ": " + why;
    return false;
  }
  return true;
}

}  // namespace atlas
