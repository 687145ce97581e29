// A result directory's life cycle: who may write into it, whose result it
// holds, and what a killed run left behind.
//
// A run writes into DIR only what a result is made of (ResultEntries():
// config.toml, tiles/, atlas.csv, manifest.json, …). Before it writes, it
//   1. locks DIR (an advisory flock on DIR/.atlas.lock, held until the
//      process is done with DIR), so that a second writer stops at once with
//      one line instead of interleaving its tiles and results with ours;
//   2. checks that DIR is empty or holds this very config's result (by the
//      config.toml every run writes first): another config's result, or files
//      that are no part of a result, make it refuse unless `force`;
//   3. removes the temporaries of atomic writes that a killed run never
//      renamed into place (safe: the lock says nobody is writing them).
//
//   atlas::DirectoryLock::Handle lock = atlas::DirectoryLock::Acquire("out/atlas");
//   std::string why = atlas::ForeignContents("out/atlas", config);
//   if (!why.empty() && !force) throw std::runtime_error(why);
//   atlas::RemoveStaleTemporaries("out/atlas");
//
// A resumed run without a config takes DIR's own (LoadDirectoryConfig).
#ifndef ATLAS_SWEEP_RESULTS_RUN_DIRECTORY_H_
#define ATLAS_SWEEP_RESULTS_RUN_DIRECTORY_H_

#include <memory>
#include <string>
#include <vector>

#include "figure_spec/figure_formats.h"
#include "sweep/config/config.h"

namespace atlas {

// An exclusive advisory lock on a result directory, for this process. Locks
// are shared within the process: acquiring a directory this process already
// holds returns the same lock, so that a command can hold DIR across the
// sweep and the drawing of its figures while the sweep library locks it too.
class DirectoryLock {
 public:
  using Handle = std::shared_ptr<DirectoryLock>;

  // Creates DIR (and its parents) if needed and locks it. Throws
  // std::runtime_error naming DIR (and the holder's pid) when another
  // process holds it. Where the file system cannot lock at all (some
  // cluster file systems without flock), warns once on stderr and returns
  // an unlocked handle rather than refuse to run.
  static Handle Acquire(const std::string& dir);

  ~DirectoryLock();
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

  const std::string& dir() const { return dir_; }

 private:
  DirectoryLock(std::string dir, std::string key, int fd, int pid)
      : dir_(std::move(dir)), key_(std::move(key)), fd_(fd), pid_(pid) {}
  std::string dir_, key_;
  int fd_;
  int pid_;  // of the process that locked
};

// The names inside a result directory, each spelled here once.
inline constexpr const char* kLockFileName = ".atlas.lock";
inline constexpr const char* kConfigFileName = "config.toml";  // the run's config, written first
inline constexpr const char* kTilesFolderName = "tiles";       // finished tiles, until assembly
inline constexpr const char* kCsvFileName = "atlas.csv";
inline constexpr const char* kNetcdfFileName = "atlas.nc";
inline constexpr const char* kManifestFileName =
    "manifest.json";  // written last: the result is whole
inline constexpr const char* kShardFileName =
    "shard.json";  // a shard's record, in its manifest's place
inline constexpr const char* kPanelsFolderName = "panels";  // the panels' figures

// The names a result directory may hold (files and folders), lock included.
const std::vector<std::string>& ResultEntries();

// The atlas figure in `format`, "atlas.png", as the render layer writes it
// beside the data (panels/ holds the panels): in every format of
// figure_spec/figure_formats.h, one of the directory's own names, removed
// with the rest of a stale result.
std::string AtlasFigureName(FigureFormat format);

// The record of the figure files the last render wrote (figures/figure_list.h):
// each render replaces it, and the manifest names it among its companions
// (files beside the result that it does not vouch for).
inline constexpr const char* kFigureListFile = "figures.json";

// Why DIR is not (or not only) a result of this run, in one sentence naming
// DIR and what is in the way; empty when DIR is absent, empty, or holds only
// result entries of `config`. A shard (K of N, N > 1) also refuses another
// shard's result and a finished whole result, which it would replace. A run
// refuses such a DIR unless forced.
std::string ForeignContents(const std::string& dir, const SweepConfig& config, int shard = 1,
                            int shard_count = 1);

// Removes the temporaries of atomic writes (the names IsTemporaryName of
// files/owned_files.h recognises, and no other) in DIR, DIR/tiles and
// DIR/panels, none of them through a symbolic link. Call only with DIR
// locked. Returns how many it removed.
int RemoveStaleTemporaries(const std::string& dir);

// Whether `name` inside DIR/`folder` is a file a run writes there: in
// "tiles" tile-NNNNNN.bin, in "panels" LAYER_PANEL.EXT (EXT the extension of
// a figure format, figure_spec/figure_formats.h), in either a temporary
// (IsTemporaryName). Anything else there is foreign.
bool IsOwnFolderEntry(const std::string& folder, const std::string& name);

// Removes the own entries of DIR/`folder` (IsOwnFolderEntry), then the
// folder if nothing is left in it; foreign files stay, and a folder that is
// a symbolic link is not touched.
void RemoveOwnFolder(const std::string& dir, const std::string& folder);

// Removes what a render wrote into DIR (the atlas figure, figures.json and
// the own entries of DIR/panels), as a run does before it writes a result:
// no figure of an earlier result can be taken for this one's.
void RemoveRenderedFigures(const std::string& dir);

// Removes every result entry of DIR (not the lock, not anything foreign,
// not what a user put into tiles/ or panels/): what --force clears before a
// run of another config.
void RemoveResultEntries(const std::string& dir);

// DIR's own config (DIR/config.toml, which every run writes before its first
// tile) with `overrides` applied: what `atlas run --out DIR --resume` with no
// CONFIG continues. False with a one-line error when DIR holds none.
bool LoadDirectoryConfig(const std::string& dir, const std::vector<std::string>& overrides,
                         SweepConfig* config, std::string* source, std::string* error);

}  // namespace atlas

#endif  // ATLAS_SWEEP_RESULTS_RUN_DIRECTORY_H_
