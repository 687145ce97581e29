#include "sweep/engine/progress.h"

#include <unistd.h>

#include <cstdio>
#include <string>

namespace atlas {
namespace {

// Terminals are redrawn at most this often, so printing never costs.
constexpr double kTerminalRefreshSeconds = 0.25;

std::string Duration(double seconds) {
  if (!(seconds >= 0) || seconds > 1e8) return "?";
  const long s = static_cast<long>(seconds + 0.5);
  char text[32];
  if (s >= 3600) {
    std::snprintf(text, sizeof text, "%ldh%02ldm", s / 3600, (s / 60) % 60);
  } else if (s >= 60) {
    std::snprintf(text, sizeof text, "%ldm%02lds", s / 60, s % 60);
  } else {
    std::snprintf(text, sizeof text, "%lds", s);
  }
  return text;
}

}  // namespace

Progress::Progress(std::int64_t total_cells, std::int64_t already_done, bool enabled,
                   double log_interval_seconds)
    : total_(total_cells),
      already_done_(already_done),
      enabled_(enabled),
      terminal_(::isatty(STDERR_FILENO) != 0),
      interval_(log_interval_seconds),
      start_(Clock::now()),
      last_print_(start_) {}

void Progress::Update(std::int64_t cells_done) {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  const double since = std::chrono::duration<double>(Clock::now() - last_print_).count();
  if (since < (terminal_ ? kTerminalRefreshSeconds : interval_)) return;
  Print(cells_done, false);
}

void Progress::Finish(std::int64_t cells_done) {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  Print(cells_done, true);
}

void Progress::Print(std::int64_t cells_done, bool final_line) {
  last_print_ = Clock::now();
  const double elapsed = std::chrono::duration<double>(last_print_ - start_).count();
  const std::int64_t fresh = cells_done - already_done_;
  const double rate = elapsed > 0 ? fresh / elapsed : 0.0;
  const double left = rate > 0 ? (total_ - cells_done) / rate : -1.0;
  const double percent = total_ > 0 ? 100.0 * cells_done / total_ : 100.0;
  std::fprintf(stderr, "%satlas: %lld/%lld cells (%.1f%%), %.1f cells/s, %s %s%s",
               terminal_ ? "\r" : "", static_cast<long long>(cells_done),
               static_cast<long long>(total_), percent, rate, final_line ? "elapsed" : "left",
               final_line ? Duration(elapsed).c_str() : Duration(left).c_str(),
               terminal_ && !final_line ? "\033[K" : "\n");
  std::fflush(stderr);
}

}  // namespace atlas
