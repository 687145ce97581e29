#include "sweep/results/run_directory.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <regex>
#include <stdexcept>

#include "files/digest.h"
#include "files/owned_files.h"
#include "sweep/results/manifest_keys.h"
#include "sweep/results/result.h"
#include "sweep/results/shard_record.h"
#include "sweep/results/tiles.h"

namespace atlas {
namespace fs = std::filesystem;
namespace {

// The locks this process holds, by canonical directory: Acquire of a
// directory already held returns the same lock.
std::mutex& LocksMutex() {
  static std::mutex mutex;
  return mutex;
}
std::map<std::string, std::weak_ptr<DirectoryLock>>& HeldLocks() {
  static std::map<std::string, std::weak_ptr<DirectoryLock>> held;
  return held;
}

// The start of the lock file open as `fd`: the holder's pid.
std::string LockHolder(int fd) {
  std::string text(32, '\0');  // a pid and a newline, with room to spare
  const ssize_t n = ::pread(fd, text.data(), text.size(), 0);
  text.resize(static_cast<std::size_t>(std::max<ssize_t>(0, n)));
  return text;
}

bool IsEmptyDirectory(const fs::path& path) {
  std::error_code error;
  return fs::is_directory(path, error) && fs::is_empty(path, error);
}

// "'a', 'b' and 3 more".
std::string ListNames(const std::vector<std::string>& names) {
  constexpr std::size_t kShown = 3;
  std::vector<std::string> parts;
  for (std::size_t k = 0; k < names.size() && k < kShown; ++k)
    parts.push_back("'" + names[k] + "'");
  if (names.size() > kShown) parts.push_back(std::to_string(names.size() - kShown) + " more");
  std::string text;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    text += (k == 0 ? "" : k + 1 == parts.size() ? " and " : ", ") + parts[k];
  }
  return text;
}

// The config hash a finished file (manifest.json, shard.json) names, each
// read to the one bound of both.
static_assert(kMaxManifestBytes == kMaxShardRecordBytes);
std::string RecordedHash(const fs::path& path) {
  std::string text, error;
  if (!ReadRegularFile(path.string(), kMaxManifestBytes, &text, &error)) return "";
  try {
    const nlohmann::json json = nlohmann::json::parse(text);
    if (json.is_object() && json.contains(manifest_key::kConfigHash) &&
        json[manifest_key::kConfigHash].is_string()) {
      return json[manifest_key::kConfigHash].get<std::string>();
    }
  } catch (const std::exception&) {
  }
  return "";
}

}  // namespace

DirectoryLock::Handle DirectoryLock::Acquire(const std::string& dir) {
  std::error_code error;
  MakeOwnDirectory(dir);
  const std::string key = fs::weakly_canonical(dir, error).string();

  std::lock_guard<std::mutex> guard(LocksMutex());
  // A forked child inherits the map but must lock for itself.
  if (Handle held = HeldLocks()[key].lock(); held && held->pid_ == ::getpid()) return held;

  const std::string path = dir + "/" + kLockFileName;
  // Not through a link, not a FIFO or device planted in its place.
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw std::runtime_error(path + ": cannot open the lock file (" + std::strerror(errno) + ")");
  }
  struct stat info {};
  if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode)) {
    ::close(fd);
    throw std::runtime_error(path + ": is not a regular file; refusing to lock through it");
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int cause = errno;
    if (cause == EWOULDBLOCK) {
      std::string holder = LockHolder(fd);
      holder.erase(std::remove(holder.begin(), holder.end(), '\n'), holder.end());
      ::close(fd);
      throw std::runtime_error(dir + " is in use by another atlas process" +
                               (holder.empty() ? std::string() : " (pid " + holder + ")") +
                               "; wait for it to finish or write into another directory");
    }
    // ENOLCK, EINVAL, ENOSYS, EOPNOTSUPP: a file system without flock.
    std::fprintf(stderr,
                 "atlas: warning: %s: cannot lock the directory (%s); make sure no other run "
                 "writes into it\n",
                 dir.c_str(), std::strerror(cause));
  } else {
    // Who holds it, for the message of the next one that tries.
    const std::string pid = std::to_string(::getpid()) + "\n";
    if (::ftruncate(fd, 0) == 0 && ::pwrite(fd, pid.data(), pid.size(), 0) < 0) {
      // Only the message of a refused writer would lack the pid.
    }
  }
  Handle lock(new DirectoryLock(dir, key, fd, ::getpid()));
  HeldLocks()[key] = lock;
  return lock;
}

DirectoryLock::~DirectoryLock() {
  std::lock_guard<std::mutex> guard(LocksMutex());
  // The file stays: unlinking a lock file lets a late opener lock a
  // different inode than the next creator.
  ::close(fd_);
  auto found = HeldLocks().find(key_);
  if (found != HeldLocks().end() && found->second.expired()) HeldLocks().erase(found);
}

std::string AtlasFigureName(FigureFormat format) {
  std::string name = "atlas.";
  name += FigureFormatName(format);
  return name;
}

const std::vector<std::string>& ResultEntries() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n = {kLockFileName,     kConfigFileName,   kTilesFolderName,
                                  kCsvFileName,      kManifestFileName, kShardFileName,
                                  kPanelsFolderName, kNetcdfFileName};
    for (const FigureFormatEntry& entry : kFigureFormats) n.push_back(AtlasFigureName(entry.id));
    n.push_back(kFigureListFile);
    return n;
  }();
  return names;
}

std::string ForeignContents(const std::string& dir, const SweepConfig& config, int shard,
                            int shard_count) {
  std::error_code error;
  if (std::string why = WhyNotOwnDirectory(dir); !why.empty()) return why;
  if (!fs::exists(dir, error)) return "";
  std::vector<std::string> foreign, ours;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, error)) {
    const std::string name = entry.path().filename().string();
    if (name == kLockFileName || IsTemporaryName(name)) continue;
    const auto& known = ResultEntries();
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      foreign.push_back(name);
      continue;
    }
    if (name == kTilesFolderName || name == kPanelsFolderName) {
      // What a user put there is foreign too (it must survive a run).
      if (entry.is_symlink(error)) {
        foreign.push_back(name + " (a symbolic link)");
        continue;
      }
      std::error_code inner_error;
      for (const fs::directory_entry& inner : fs::directory_iterator(entry.path(), inner_error)) {
        const std::string inner_name = inner.path().filename().string();
        if (!IsOwnFolderEntry(name, inner_name)) foreign.push_back(name + "/" + inner_name);
      }
    }
    if (!IsEmptyDirectory(entry.path())) ours.push_back(name);
  }
  if (error) return dir + ": cannot list the directory (" + error.message() + ")";
  std::sort(foreign.begin(), foreign.end());
  if (!foreign.empty()) {
    return dir + " holds " + ListNames(foreign) +
           ", which no atlas run writes; refusing to write into it (choose another --out, or "
           "--force)";
  }
  if (ours.empty()) return "";

  const std::string hash = Hex64(ConfigHash(config));
  const fs::path path(dir);
  std::string theirs;
  if (fs::exists(path / kConfigFileName, error)) {
    SweepConfig recorded;
    std::string source, why;
    if (!LoadSweepConfigFile((path / kConfigFileName).string(), {}, &recorded, &source, &why)) {
      return dir + " holds a config.toml this version cannot read (" + why +
             "); refusing to replace it without --force";
    }
    theirs = Hex64(ConfigHash(recorded));
  } else {
    for (const char* name : {kManifestFileName, kShardFileName}) {
      if (theirs.empty()) theirs = RecordedHash(path / name);
    }
  }
  if (theirs.empty()) {
    return dir + " holds " + ListNames(ours) +
           " of a result whose config is unknown; refusing to replace it without --force";
  }
  if (theirs != hash) {
    return dir + " holds the result of another config (" + theirs + ", this run's is " + hash +
           "); continue it with `atlas run --out " + dir +
           " --resume` and no CONFIG, or replace it with --force";
  }
  // This config's result; a shard must not replace another part of it.
  if (shard_count > 1) {
    if (fs::exists(path / kManifestFileName, error)) {
      return dir +
             " holds the finished result of this config; a shard would replace it "
             "(choose another --out for shard " +
             std::to_string(shard) + "/" + std::to_string(shard_count) + ")";
    }
    std::string text, why;
    if (ReadRegularFile((path / kShardFileName).string(), kMaxShardRecordBytes, &text, &why)) {
      try {
        const nlohmann::json json = nlohmann::json::parse(text);
        const nlohmann::json& part = json.at("shard");
        const int index = part.at("index").get<int>(), count = part.at("count").get<int>();
        if (index != shard || count != shard_count) {
          return dir + " holds shard " + std::to_string(index) + "/" + std::to_string(count) +
                 " of this config, not " + std::to_string(shard) + "/" +
                 std::to_string(shard_count) + "; choose another --out, or --force";
        }
      } catch (const std::exception&) {
        return dir + "/shard.json is not a shard record; refusing to replace it without --force";
      }
    }
  }
  return "";
}

bool IsOwnFolderEntry(const std::string& folder, const std::string& name) {
  if (IsTemporaryName(name)) return true;
  // TilePath's tile-NNNNNN.bin; the panels' LAYER_PANEL.EXT (render/figures/atlas_figure.cc).
  static const std::regex tile(R"(tile-[0-9]{6,}\.bin)");
  static const std::regex panel = [] {
    std::string pattern = R"([a-z0-9_]+_[0-9]+\.()";
    for (const FigureFormatEntry& entry : kFigureFormats) {
      if (entry.id != kFigureFormats.front().id) pattern += '|';
      pattern += entry.name;
    }
    pattern += ')';
    return std::regex(pattern);
  }();
  if (folder == kTilesFolderName) return std::regex_match(name, tile);
  if (folder == kPanelsFolderName) return std::regex_match(name, panel);
  return false;
}

void RemoveOwnFolder(const std::string& dir, const std::string& folder) {
  const fs::path path = fs::path(dir) / folder;
  std::error_code error;
  if (!WhyNotOwnDirectory(path).empty() || !fs::is_directory(path, error)) return;
  std::vector<fs::path> own;
  for (const fs::directory_entry& entry : fs::directory_iterator(path, error)) {
    if (IsOwnFolderEntry(folder, entry.path().filename().string()) && !entry.is_directory(error)) {
      own.push_back(entry.path());
    }
  }
  for (const fs::path& file : own) fs::remove(file, error);
  fs::remove(path, error);  // only if nothing foreign is left in it
}

int RemoveStaleTemporaries(const std::string& dir) {
  int removed = 0;
  for (const fs::path& folder :
       {fs::path(dir), fs::path(dir) / kTilesFolderName, fs::path(dir) / kPanelsFolderName}) {
    std::error_code error;
    // Not through a link: its temporaries would be another directory's.
    if (!WhyNotOwnDirectory(folder).empty() || !fs::is_directory(folder, error)) continue;
    std::vector<fs::path> stale;
    for (const fs::directory_entry& entry : fs::directory_iterator(folder, error)) {
      if (IsTemporaryName(entry.path().filename().string()) && entry.is_regular_file(error)) {
        stale.push_back(entry.path());
      }
    }
    for (const fs::path& path : stale) removed += fs::remove(path, error) ? 1 : 0;
  }
  return removed;
}

void RemoveRenderedFigures(const std::string& dir) {
  for (const FigureFormatEntry& entry : kFigureFormats) {
    fs::remove(dir + "/" + AtlasFigureName(entry.id));
  }
  fs::remove(dir + "/" + kFigureListFile);
  RemoveOwnFolder(dir, kPanelsFolderName);
}

void RemoveResultEntries(const std::string& dir) {
  for (const std::string& name : ResultEntries()) {
    if (name == kLockFileName) continue;
    if (name == kTilesFolderName || name == kPanelsFolderName) {
      RemoveOwnFolder(dir, name);
    } else {
      std::error_code ignored;  // a directory a user made there stays
      fs::remove(fs::path(dir) / name, ignored);
    }
  }
}

bool LoadDirectoryConfig(const std::string& dir, const std::vector<std::string>& overrides,
                         SweepConfig* config, std::string* source, std::string* error) {
  const std::string path = dir + "/config.toml";
  std::error_code ignored;
  if (!fs::exists(path, ignored)) {
    *error = dir + " holds no run to resume (no config.toml); give the CONFIG to start one";
    return false;
  }
  return LoadSweepConfigFile(path, overrides, config, source, error);
}

}  // namespace atlas
