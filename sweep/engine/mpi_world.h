// The MPI world of a sweep, or a world of one when the binary is built
// without MPI or not started by a launcher (mpirun, srun).
//
// Tiles go out dynamically: a shared counter on rank 0, read and incremented
// atomically by one-sided MPI (MPI_Fetch_and_op, passive target), hands the
// next unclaimed tile to whichever thread of whichever rank asks first, so
// cheap and expensive cells balance out without a master rank.
//
//   atlas::World& world = atlas::World::Get();
//   atlas::SharedCounter next(world);             // collective
//   const long tiles = 64;
//   for (long t; (t = next.FetchAdd(0, 1)) < tiles;) std::printf("tile %ld\n", t);  // any thread
#ifndef ATLAS_SWEEP_ENGINE_MPI_WORLD_H_
#define ATLAS_SWEEP_ENGINE_MPI_WORLD_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace atlas {

class World {
 public:
  // Initialises MPI on first use when a launcher started the process.
  static World& Get();

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool IsRoot() const { return rank_ == 0; }
  std::string LibraryVersion() const;

  void Barrier() const;
  // Logical OR over the ranks.
  bool AnyOf(bool value) const;
  // Sum over the ranks.
  double Sum(double value) const;
  // Rank 0's vector, on every rank.
  void Broadcast(std::vector<int>* values) const;
  // Ends every rank (after an error on one of them).
  [[noreturn]] void Abort(int status) const;

  ~World();

 private:
  World();
  int rank_ = 0;
  int size_ = 1;
  bool initialised_here_ = false;
};

// A pair of 64-bit counters living on rank 0: [0] hands out work, [1]
// counts finished cells for the progress line. Thread-safe.
class SharedCounter {
 public:
  explicit SharedCounter(const World& world);  // collective
  ~SharedCounter();                            // collective

  std::int64_t FetchAdd(int slot, std::int64_t increment);
  std::int64_t Read(int slot) { return FetchAdd(slot, 0); }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace atlas

#endif  // ATLAS_SWEEP_ENGINE_MPI_WORLD_H_
