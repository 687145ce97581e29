#include "sweep/results/result.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>

#include "files/atomic_file.h"
#include "files/digest.h"
#include "files/owned_files.h"
#include "sweep/config/cell_setup.h"
#include "sweep/results/cell_codec.h"
#include "sweep/results/manifest_keys.h"
#include "sweep/results/netcdf_result.h"
#include "sweep/results/run_directory.h"

namespace atlas {
namespace fs = std::filesystem;
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Buffered writes: the CSV goes out in pieces of about this size.
constexpr std::size_t kWriteChunk = 1 << 20;

}  // namespace

bool DigestFile(const std::string& path, std::uint64_t max_bytes, std::uint64_t* bytes,
                std::uint64_t* digest, std::string* error) {
  InputFile file;
  if (!file.Open(path, error)) return false;
  std::vector<char> buffer(kWriteChunk);
  *bytes = file.size();
  *digest = Fnv1a64({});
  if (file.size() > max_bytes) return true;  // the caller names the sizes
  std::uint64_t read = 0;
  for (;;) {
    const std::size_t want =
        static_cast<std::size_t>(std::min<std::uint64_t>(buffer.size(), max_bytes + 1 - read));
    std::size_t got = 0;
    if (!file.ReadSome(buffer.data(), want, &got, error)) return false;
    if (got == 0) break;
    *digest = Fnv1a64(std::string_view(buffer.data(), got), *digest);
    read += got;
    if (read > max_bytes) break;
  }
  *bytes = read;
  return true;
}

namespace {

// This process's arguments joined by spaces (from /proc/self/cmdline).
std::string CommandLine() {
  std::ifstream file("/proc/self/cmdline", std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(file)), {});
  while (!text.empty() && text.back() == '\0') text.pop_back();
  std::replace(text.begin(), text.end(), '\0', ' ');
  return text.empty() ? "atlas" : text;
}

std::string HostName() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "unknown";
  return name;
}

// Renames `from` onto `to` after syncing it, then syncs the directory.
void CommitRename(const std::string& from, const std::string& to, const std::string& dir) {
  const int fd = ::open(from.c_str(), O_RDONLY | O_CLOEXEC);
  const bool synced = fd >= 0 && ::fsync(fd) == 0;
  if (fd >= 0) ::close(fd);
  if (!synced || ::rename(from.c_str(), to.c_str()) != 0) {
    const std::string message = "cannot commit " + to + ": " + std::strerror(errno);
    ::unlink(from.c_str());
    throw std::runtime_error(message);
  }
  SyncDirectory(dir);
}

}  // namespace

ResultTable::ResultTable(const SweepConfig& config)
    : config_(config),
      columns_(ResultColumnsOf(config)),
      slots_(static_cast<std::size_t>(kCellSlots),
             std::vector<double>(static_cast<std::size_t>(config.CellCount()), kNaN)) {}

std::int64_t ResultTable::CellIndex(const CellKey& cell) const {
  try {
    return CellOrder(config_, cell);
  } catch (const std::out_of_range& e) {
    throw std::out_of_range(std::string("ResultTable: ") + e.what());
  }
}

double ResultTable::Get(ColumnId column, const CellKey& cell, int component) const {
  const ColumnDescriptor& c = column.descriptor();
  if (IsPerSample(c) || component < 0 || component >= c.components) {
    throw std::logic_error("ResultTable: '" + std::string(c.name) + "' component " +
                           std::to_string(component) + " is not a per-cell value");
  }
  return slots_[static_cast<std::size_t>(SlotOf(column) + component)]
               [static_cast<std::size_t>(CellIndex(cell))];
}

void ResultTable::Set(ColumnId column, const CellKey& cell, int component, double value) {
  const ColumnDescriptor& c = column.descriptor();
  if (IsPerSample(c) || component < 0 || component >= c.components) {
    throw std::logic_error("ResultTable: '" + std::string(c.name) + "' is not a per-cell value");
  }
  slots_[static_cast<std::size_t>(SlotOf(column) + component)]
        [static_cast<std::size_t>(CellIndex(cell))] = value;
}

void ResultTable::Put(const CellResult& cell) {
  const std::int64_t index = CellIndex(cell.key());
  const std::span<const double> values = cell.cell_slots();
  for (std::size_t slot = 0; slot < values.size(); ++slot) {
    slots_[slot][static_cast<std::size_t>(index)] = values[slot];
  }
}

std::string UtcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

// --- Writing. ---------------------------------------------------------------

// A temporary's name, and the file removed with it unless cleared: a member
// that is gone even when a later member's constructor fails (nc_create on a
// full disk leaves a file behind), where the owner's destructor never runs.
// Removed once: Remove clears the name.
struct TemporaryName {
  std::string path;
  ~TemporaryName() { Remove(); }
  void Remove() {
    if (!path.empty()) ::unlink(path.c_str());
    path.clear();
  }
};

struct ResultWriter::Files {
  Files(const std::string& dir, const SweepConfig& config)
      : csv(dir + "/" + kCsvFileName),
        nc_temporary{TemporaryPathFor(dir + "/" + kNetcdfFileName).string()},
        nc(std::in_place, nc_temporary.path, config) {}
  ~Files() {
    // Unlinked before it is closed: HDF5 may crash closing a file whose
    // writes failed (a full disk), and must not leave it behind then.
    nc_temporary.Remove();
    nc.reset();
  }
  AtomicFile csv;
  TemporaryName nc_temporary;
  std::optional<NetcdfResultWriter> nc;
  std::string pending;
  std::uint64_t csv_bytes = 0;
  std::uint64_t csv_digest = Fnv1a64({});

  void Write(std::string_view text) {
    csv.Write(text);
    csv_bytes += text.size();
    csv_digest = Fnv1a64(text, csv_digest);
  }
  void Flush() {
    Write(pending);
    pending.clear();
  }
};

ResultWriter::ResultWriter(const std::string& dir, const SweepConfig& config)
    : dir_(dir), config_(config) {
  fs::create_directories(dir);
  // First the manifest: from here on DIR holds no result until Commit.
  if (fs::remove(dir + "/" + kManifestFileName)) SyncDirectory(dir);
  RemoveRenderedFigures(dir);
  files_ = std::make_unique<Files>(dir, config);
  files_->pending = CsvHeader(ResultColumnsOf(config)) + "\n";
}

ResultWriter::~ResultWriter() = default;

void ResultWriter::Append(const CellResult& cell) {
  if (next_ >= config_.CellCount() || !(cell.key() == CellAt(config_, next_))) {
    throw std::logic_error("ResultWriter: cell " + std::to_string(next_) + " out of order");
  }
  ++next_;
  files_->nc->Append(cell);
  files_->pending += FormatCsvRow(cell);
  files_->pending += '\n';
  if (files_->pending.size() >= kWriteChunk) files_->Flush();
}

void ResultWriter::Commit(nlohmann::json manifest) {
  if (next_ != config_.CellCount()) {
    throw std::logic_error("ResultWriter: " + std::to_string(next_) + " of " +
                           std::to_string(config_.CellCount()) + " cells written");
  }
  files_->Flush();
  const std::string config_toml = CanonicalToml(config_);
  const std::string config_hash = Hex64(ConfigHash(config_));
  manifest[manifest_key::kCommandLine] = CommandLine();
  manifest[manifest_key::kHost] = HostName();
  manifest[manifest_key::kFinishedUtc] = UtcNow();
  auto text = [&](const char* key) {
    const auto found = manifest.find(key);
    return found != manifest.end() && found->is_string() ? found->get<std::string>()
                                                         : std::string("unknown");
  };
  files_->nc->Close({
      {"Conventions", "CF-1.8"},
      {"title", "Curvature atlas of the heavy rigid body on SU(2) over (I2/I1, I3/I1)"},
      {"source", "atlas " + text(manifest_key::kVersion)},
      {"references",
       "E. A. Mityushov, Curvature-Driven Dynamics on S^3: A Geometric Atlas; column "
       "definitions: docs/output-columns.md of the program"},
      {"history", text(manifest_key::kFinishedUtc) + ": " + text(manifest_key::kCommandLine)},
      {"program_version", text(manifest_key::kVersion)},
      {"git_commit", text(manifest_key::kGitCommit)},
      {"command_line", text(manifest_key::kCommandLine)},
      {"host", text(manifest_key::kHost)},
      {"start_time", text(manifest_key::kStartedUtc)},
      {"end_time", text(manifest_key::kFinishedUtc)},
      {"config_toml", config_toml},
      {"config_digest", config_hash},
      {"result_schema", Hex64(SchemaDigest(ResultColumnsOf(config_)))},
  });
  files_->nc.reset();
  std::uint64_t nc_bytes = 0, nc_digest = 0;
  std::string unread;
  if (!DigestFile(files_->nc_temporary.path, std::numeric_limits<std::uint64_t>::max() - 1,
                  &nc_bytes, &nc_digest, &unread)) {
    throw std::runtime_error(files_->nc_temporary.path + ": cannot be read back (" + unread + ")");
  }
  files_->csv.Commit();
  CommitRename(files_->nc_temporary.path, dir_ + "/" + kNetcdfFileName, dir_);
  files_->nc_temporary.path.clear();
  WriteFileAtomically(dir_ + "/config.toml", config_toml);
  manifest[manifest_key::kResultSchema] = Hex64(SchemaDigest(ResultColumnsOf(config_)));
  manifest[manifest_key::kConfigToml] = config_toml;
  manifest[manifest_key::kConfigHash] = config_hash;
  manifest[manifest_key::kCells] = config_.CellCount();
  manifest[manifest_key::kFiles] = {
      {kCsvFileName,
       {{"bytes", files_->csv_bytes},
        {"fnv1a64", Hex64(files_->csv_digest)},
        {"rows", config_.CellCount() + 1}}},
      {kNetcdfFileName, {{"bytes", nc_bytes}, {"fnv1a64", Hex64(nc_digest)}}},
      {kConfigFileName, {{"bytes", config_toml.size()}, {"fnv1a64", Hex64(Fnv1a64(config_toml))}}}};
  // Named, not vouched for: each render replaces it, and the manifest is
  // never rewritten.
  manifest[manifest_key::kCompanions] = nlohmann::json::array({kFigureListFile});
  // Last: the manifest makes the result.
  WriteFileAtomically(dir_ + "/" + kManifestFileName, manifest.dump(2) + "\n");
  files_.reset();
}

// --- Verifying and reading. -------------------------------------------------

bool VerifyResult(const std::string& dir, VerifiedResult* result, std::string* problem) {
  const std::string manifest_path = dir + "/" + kManifestFileName;
  InputFile manifest_file;
  std::string manifest_text;
  if (!manifest_file.Open(manifest_path, problem)) {
    if (manifest_file.missing()) *problem = manifest_path + ": missing (not a finished result)";
    return false;
  }
  if (!manifest_file.ReadAll(kMaxManifestBytes, &manifest_text, problem)) return false;
  VerifiedResult verified;
  try {
    verified.manifest = nlohmann::json::parse(manifest_text);
  } catch (const std::exception& e) {
    *problem = manifest_path + ": not valid JSON";
    return false;
  }
  const nlohmann::json& m = verified.manifest;
  auto text = [&](const char* key) {
    const auto found = m.find(key);
    return found != m.end() && found->is_string() ? found->get<std::string>() : std::string();
  };
  if (!m.is_object() || text(manifest_key::kResultSchema).empty() ||
      !m.contains(manifest_key::kFiles)) {
    *problem = manifest_path + ": not the manifest of a finished result";
    return false;
  }
  const std::string another_schema =
      manifest_path + ": written with another result schema (by atlas " +
      text(manifest_key::kVersion) + "); compute it again with this version";
  // The schema is that of the config's columns (its opt-in layers); a
  // config this version cannot read is most likely another version's.
  std::string error;
  if (!LoadSweepConfig(text(manifest_key::kConfigToml), manifest_path + " config_toml", {},
                       &verified.config, &error)) {
    *problem = text(manifest_key::kResultSchema) != Hex64(SchemaDigest()) ? another_schema : error;
    return false;
  }
  if (text(manifest_key::kResultSchema) != Hex64(SchemaDigest(ResultColumnsOf(verified.config)))) {
    *problem = another_schema;
    return false;
  }
  verified.config_hash = ConfigHash(verified.config);
  if (text(manifest_key::kConfigHash) != Hex64(verified.config_hash)) {
    *problem = manifest_path + ": its config does not match its config_hash";
    return false;
  }
  const auto cells = m.find(manifest_key::kCells);
  if (cells == m.end() || !cells->is_number_integer() ||
      cells->get<std::int64_t>() != verified.config.CellCount()) {
    *problem = manifest_path + ": its cell count does not match its config";
    return false;
  }
  const nlohmann::json& files = m[manifest_key::kFiles];
  for (const char* name : {kCsvFileName, kNetcdfFileName}) {
    if (!files.is_object() || !files.contains(name)) {
      *problem = manifest_path + ": names no " + name;
      return false;
    }
  }
  for (const auto& [name, entry] : files.items()) {
    const std::string path = dir + "/" + name;
    const auto bytes = entry.find("bytes");
    const auto digest = entry.find("fnv1a64");
    if (name.find('/') != std::string::npos || bytes == entry.end() ||
        !bytes->is_number_unsigned() || digest == entry.end() || !digest->is_string()) {
      *problem = manifest_path + ": malformed entry for '" + name + "'";
      return false;
    }
    const std::uint64_t size = bytes->get<std::uint64_t>();
    std::uint64_t read_bytes = 0, read_digest = 0;
    std::string unread;
    if (!DigestFile(path, size, &read_bytes, &read_digest, &unread)) {
      std::error_code ec;
      *problem = fs::exists(fs::symlink_status(path, ec))
                     ? unread
                     : path + ": missing (its manifest names it)";
      return false;
    }
    if (read_bytes != size) {
      *problem = path + ": " + std::to_string(read_bytes) + " bytes, its manifest says " +
                 std::to_string(size) + " (truncated or replaced)";
      return false;
    }
    if (Hex64(read_digest) != digest->get<std::string>()) {
      *problem = path + ": its digest differs from its manifest's (altered since it was written)";
      return false;
    }
  }
  *result = std::move(verified);
  return true;
}

ResultTable LoadResult(const std::string& dir) {
  VerifiedResult verified;
  std::string problem;
  if (!VerifyResult(dir, &verified, &problem)) throw ResultError(problem);
  const SweepConfig& config = verified.config;
  const std::string path = dir + "/" + kCsvFileName;
  // A row holds at least one character and a separator per slot: a config
  // asking for more cells than the file could hold is refused before any
  // allocation.
  const std::uint64_t size =
      verified.manifest[manifest_key::kFiles][kCsvFileName]["bytes"].get<std::uint64_t>();
  if (static_cast<double>(size) <
      2.0 * CsvColumnCount(ResultColumnsOf(config)) * static_cast<double>(config.CellCount())) {
    throw ResultError(path + ": " + std::to_string(size) + " bytes cannot hold the " +
                      std::to_string(config.CellCount()) + " cells of its config");
  }
  ResultTable table(config);
  try {
    ReadNetcdfResult(dir + "/" + kNetcdfFileName, verified.config_hash, &table);
  } catch (const std::runtime_error& e) {
    throw ResultError(e.what());
  }
  return table;
}

CellResult LoadResultCell(const std::string& dir, const CellKey& key, VerifiedResult* verified) {
  VerifiedResult result;
  std::string problem;
  if (!VerifyResult(dir, &result, &problem)) throw ResultError(problem);
  try {
    CellResult cell =
        ReadNetcdfCell(dir + "/" + kNetcdfFileName, result.config_hash, result.config, key);
    if (verified != nullptr) *verified = std::move(result);
    return cell;
  } catch (const std::runtime_error& e) {
    throw ResultError(e.what());
  }
}

}  // namespace atlas
