// The keys of a result's manifest.json (and of a shard's shard.json, the
// same record before the merge), each spelled once. Its writers
// (ResultWriter::Commit here, RunSweep and MergeShards in sweep/engine) and
// its readers (VerifyResult, run_directory's RecordedHash, the shard record,
// figures' provenance, the python module) name a key by these constants.
//
//   const std::string key = atlas::manifest_key::kConfigHash;  // "config_hash"
//   for (const char* read : atlas::manifest_key::kReadKeys) (void)read;  // each one written
#ifndef ATLAS_SWEEP_RESULTS_MANIFEST_KEYS_H_
#define ATLAS_SWEEP_RESULTS_MANIFEST_KEYS_H_

#include <array>

namespace atlas::manifest_key {

// What built the program (sweep/engine's BuildInfo).
inline constexpr char kVersion[] = "version";
inline constexpr char kGitCommit[] = "git_commit";
// The config and what follows from it: what RunSweep and MergeShards both
// write (ConfigManifest in sweep/engine/sweep.cc).
inline constexpr char kConfig[] = "config";
inline constexpr char kConfigToml[] = "config_toml";
inline constexpr char kConfigHash[] = "config_hash";
inline constexpr char kConfigSource[] = "config_source";
inline constexpr char kSeed[] = "seed";
inline constexpr char kMeasure[] = "measure";
inline constexpr char kChaosThreshold[] = "chaos_threshold";
inline constexpr char kLayers[] = "layers";
inline constexpr char kPanels[] = "panels";
inline constexpr char kTiles[] = "tiles";
inline constexpr char kColumns[] = "columns";
// The run: RunSweep's, or MergeShards' from its shards.
inline constexpr char kThreads[] = "threads";
inline constexpr char kRanks[] = "ranks";
inline constexpr char kCells[] = "cells";
inline constexpr char kStartedUtc[] = "started_utc";
inline constexpr char kTimings[] = "timings";
inline constexpr char kShard[] = "shard";
inline constexpr char kMergedFrom[] = "merged_from";
inline constexpr char kShards[] = "shards";
// Each slice's energy drift over all its samples (AssembleResult).
inline constexpr char kSlices[] = "slices";
// The finished result (ResultWriter::Commit).
inline constexpr char kCommandLine[] = "command_line";
inline constexpr char kHost[] = "host";
inline constexpr char kFinishedUtc[] = "finished_utc";
inline constexpr char kResultSchema[] = "result_schema";
inline constexpr char kFiles[] = "files";
inline constexpr char kCompanions[] = "companions";

// The keys some reader of a finished result's manifest.json reads: each
// must be in every manifest a sweep writes (a test runs one and checks).
inline constexpr std::array<const char*, 10> kReadKeys = {
    kVersion,      kGitCommit, kConfigToml,  kConfigHash, kCells,
    kResultSchema, kFiles,     kCommandLine, kHost,       kStartedUtc,
};

}  // namespace atlas::manifest_key

#endif  // ATLAS_SWEEP_RESULTS_MANIFEST_KEYS_H_
