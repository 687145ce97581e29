#include "sweep/tiles.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace atlas {
namespace {

constexpr std::string_view kMagic = "atlas-tile 1";

std::string SystemError(const std::string& what, const std::string& path) {
  return what + " " + path + ": " + std::strerror(errno);
}

// Splits at '\n'; the text must end with one.
std::vector<std::string_view> Lines(std::string_view text) {
  std::vector<std::string_view> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) {
      lines.push_back(text.substr(start));  // unterminated: a torn write
      break;
    }
    lines.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return lines;
}

}  // namespace

TileLayout::TileLayout(const SweepConfig& config)
    : nx_(config.nx),
      ny_(config.ny),
      tile_(config.tile),
      panels_(static_cast<int>(config.mu.size())),
      tiles_x_((config.nx + config.tile - 1) / config.tile),
      tiles_y_((config.ny + config.tile - 1) / config.tile) {}

TileRect TileLayout::Rect(int tile) const {
  TileRect rect;
  const int per_panel = tiles_x_ * tiles_y_;
  rect.panel = tile / per_panel;
  const int within = tile % per_panel;
  const int ty = within / tiles_x_, tx = within % tiles_x_;
  rect.i0 = tx * tile_;
  rect.ni = std::min(tile_, nx_ - rect.i0);
  rect.j0 = ty * tile_;
  rect.nj = std::min(tile_, ny_ - rect.j0);
  return rect;
}

std::uint64_t Fnv1a64(std::string_view bytes) {
  // FNV-1a, 64 bit: offset basis and prime of Fowler, Noll and Vo.
  std::uint64_t hash = 0xcbf29ce484222325ull;
  for (unsigned char byte : bytes) {
    hash ^= byte;
    hash *= 0x100000001b3ull;
  }
  return hash;
}

std::string Hex64(std::uint64_t value) {
  char text[17];
  std::snprintf(text, sizeof text, "%016" PRIx64, value);
  return text;
}

std::string TilePath(const std::string& dir, int tile) {
  char name[32];
  std::snprintf(name, sizeof name, "tile-%06d.csv", tile);
  return dir + "/tiles/" + name;
}

std::string SerializeTile(const TileData& tile) {
  const TileRect& r = tile.rect;
  char seconds[40];
  std::snprintf(seconds, sizeof seconds, "%.6f", tile.seconds);
  std::string body = std::string(kMagic) + "\n";
  body += "config " + Hex64(tile.config_hash) + "\n";
  body += "tile " + std::to_string(tile.index) + " panel " + std::to_string(r.panel) + " i " +
          std::to_string(r.i0) + " " + std::to_string(r.ni) + " j " + std::to_string(r.j0) + " " +
          std::to_string(r.nj) + "\n";
  body += std::string("seconds ") + seconds + "\n";
  for (const std::string& row : tile.rows) body += row + "\n";
  return body + "checksum " + Hex64(Fnv1a64(body)) + "\n";
}

bool ReadTile(const std::string& path, int expected_index, const TileRect& expected_rect,
              std::uint64_t config_hash, TileData* tile, std::string* reason) {
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    *reason = "missing";
    return false;
  }
  std::stringstream buffer;
  buffer << file.rdbuf();
  const std::string text = buffer.str();
  const std::vector<std::string_view> lines = Lines(text);
  const std::size_t expected_lines = 5 + static_cast<std::size_t>(expected_rect.cells());
  if (lines.size() != expected_lines || text.empty() || text.back() != '\n') {
    *reason = "truncated (" + std::to_string(lines.size()) + " lines, expected " +
              std::to_string(expected_lines) + ")";
    return false;
  }
  const std::string_view checksum_line = lines.back();
  const std::size_t body_size = text.size() - checksum_line.size() - 1;
  if (checksum_line != "checksum " + Hex64(Fnv1a64(std::string_view(text).substr(0, body_size)))) {
    *reason = "checksum mismatch";
    return false;
  }
  if (lines[0] != kMagic) {
    *reason = "not a tile file";
    return false;
  }
  if (lines[1] != "config " + Hex64(config_hash)) {
    *reason = "written by another configuration";
    return false;
  }
  const TileRect& r = expected_rect;
  const std::string header = "tile " + std::to_string(expected_index) + " panel " +
                             std::to_string(r.panel) + " i " + std::to_string(r.i0) + " " +
                             std::to_string(r.ni) + " j " + std::to_string(r.j0) + " " +
                             std::to_string(r.nj);
  if (lines[2] != header) {
    *reason = "holds another tile";
    return false;
  }
  TileData result;
  result.index = expected_index;
  result.config_hash = config_hash;
  result.rect = expected_rect;
  result.seconds = std::strtod(std::string(lines[3].substr(lines[3].find(' ') + 1)).c_str(), nullptr);
  for (std::size_t k = 4; k + 1 < lines.size(); ++k) result.rows.emplace_back(lines[k]);
  *tile = std::move(result);
  return true;
}

AtomicFile::AtomicFile(const std::string& path) : path_(path) {
  // Unique among the threads and processes that may write beside it.
  static std::atomic<unsigned long> serial{0};
  temporary_ = path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(serial++);
  fd_ = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error(SystemError("cannot create", temporary_));
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(temporary_.c_str());
  }
}

void AtomicFile::Write(std::string_view bytes) {
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + written, bytes.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(SystemError("cannot write", temporary_));
    }
    written += static_cast<std::size_t>(n);
  }
}

void AtomicFile::Commit() {
  const int fd = fd_;
  fd_ = -1;
  // Both always run: a failed fsync must not leak the descriptor.
  const bool synced = ::fsync(fd) == 0;
  const std::string sync_error = synced ? "" : SystemError("cannot sync", temporary_);
  const bool closed = ::close(fd) == 0;
  if (!synced || !closed) {
    const std::string message = synced ? SystemError("cannot close", temporary_) : sync_error;
    ::unlink(temporary_.c_str());
    throw std::runtime_error(message);
  }
  if (::rename(temporary_.c_str(), path_.c_str()) != 0) {
    const std::string message = SystemError("cannot rename onto", path_);
    ::unlink(temporary_.c_str());
    throw std::runtime_error(message);
  }
  // The rename itself is durable only once the directory is synced.
  const std::size_t slash = path_.rfind('/');
  const std::string dir = slash == std::string::npos ? "." : path_.substr(0, slash);
  const int dir_fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd >= 0) {
    ::fsync(dir_fd);
    ::close(dir_fd);
  }
}

void WriteFileAtomically(const std::string& path, std::string_view contents) {
  AtomicFile file(path);
  file.Write(contents);
  file.Commit();
}

}  // namespace atlas
