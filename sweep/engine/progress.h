// Progress of a sweep on stderr. On a terminal: one line, rewritten in
// place, with cells done, rate and time left. Otherwise (a batch log): one
// line every `interval` seconds. Only rank 0 reports; Update is cheap to
// call often and is thread-safe.
//
//   const std::int64_t total_cells = 1024, resumed = 256;  // 256 done by an earlier run
//   const bool is_rank_0 = true;                           // only rank 0 reports
//   atlas::Progress progress(total_cells, resumed, /*enabled=*/is_rank_0);
//   progress.Update(/*cells_done=*/512);
//   progress.Finish(/*cells_done=*/total_cells);
#ifndef ATLAS_SWEEP_ENGINE_PROGRESS_H_
#define ATLAS_SWEEP_ENGINE_PROGRESS_H_

#include <chrono>
#include <cstdint>
#include <mutex>

namespace atlas {

class Progress {
 public:
  Progress(std::int64_t total_cells, std::int64_t already_done, bool enabled,
           double log_interval_seconds = 5.0);

  void Update(std::int64_t cells_done);
  void Finish(std::int64_t cells_done);

 private:
  void Print(std::int64_t cells_done, bool final_line);

  using Clock = std::chrono::steady_clock;
  std::int64_t total_, already_done_;
  bool enabled_, terminal_;
  double interval_;
  Clock::time_point start_, last_print_;
  std::mutex mutex_;
};

}  // namespace atlas

#endif  // ATLAS_SWEEP_ENGINE_PROGRESS_H_
