#include "sweep/engine/mpi_world.h"

#include <cstdlib>
#include <mutex>

#ifdef ATLAS_WITH_MPI
#include <mpi.h>
#endif

namespace atlas {
namespace {

// Open MPI's mpirun, PMIx and PMI-based launchers (Slurm's srun) announce
// themselves in the environment; a plain `atlas run` does not pay for MPI.
bool StartedByLauncher() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) {
    if (std::getenv(name) != nullptr) return true;
  }
  return false;
}

}  // namespace

World& World::Get() {
  static World world;
  return world;
}

World::World() {
#ifdef ATLAS_WITH_MPI
  if (!StartedByLauncher()) return;
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) {
    // Serialized: OpenMP threads call MPI, one at a time (SharedCounter).
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided);
    initialised_here_ = true;
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
#endif
}

World::~World() {
#ifdef ATLAS_WITH_MPI
  int finalised = 0;
  MPI_Finalized(&finalised);
  if (initialised_here_ && !finalised) MPI_Finalize();
#endif
}

std::string World::LibraryVersion() const {
#ifdef ATLAS_WITH_MPI
  char version[MPI_MAX_LIBRARY_VERSION_STRING];
  int length = 0;
  MPI_Get_library_version(version, &length);
  std::string text(version, static_cast<std::size_t>(length));
  const std::size_t comma = text.find(',');
  return comma == std::string::npos ? text : text.substr(0, comma);
#else
  return "not built";
#endif
}

void World::Barrier() const {
#ifdef ATLAS_WITH_MPI
  if (size_ > 1) MPI_Barrier(MPI_COMM_WORLD);
#endif
}

bool World::AnyOf(bool value) const {
#ifdef ATLAS_WITH_MPI
  if (size_ > 1) {
    int local = value ? 1 : 0, global = 0;
    MPI_Allreduce(&local, &global, 1, MPI_INT, MPI_LOR, MPI_COMM_WORLD);
    return global != 0;
  }
#endif
  return value;
}

double World::Sum(double value) const {
#ifdef ATLAS_WITH_MPI
  if (size_ > 1) {
    double global = 0;
    MPI_Allreduce(&value, &global, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    return global;
  }
#endif
  return value;
}

void World::Broadcast(std::vector<int>* values) const {
#ifdef ATLAS_WITH_MPI
  if (size_ > 1) {
    int count = static_cast<int>(values->size());
    MPI_Bcast(&count, 1, MPI_INT, 0, MPI_COMM_WORLD);
    values->resize(static_cast<std::size_t>(count));
    if (count > 0) MPI_Bcast(values->data(), count, MPI_INT, 0, MPI_COMM_WORLD);
  }
#else
  (void)values;
#endif
}

void World::Abort(int status) const {
#ifdef ATLAS_WITH_MPI
  if (size_ > 1) MPI_Abort(MPI_COMM_WORLD, status);
#endif
  std::exit(status);
}

struct SharedCounter::Impl {
  std::mutex mutex;
  std::int64_t local[2] = {0, 0};
  bool distributed = false;
#ifdef ATLAS_WITH_MPI
  MPI_Win window = MPI_WIN_NULL;
  std::int64_t* base = nullptr;
#endif
};

SharedCounter::SharedCounter(const World& world) : impl_(std::make_unique<Impl>()) {
#ifdef ATLAS_WITH_MPI
  if (world.size() > 1) {
    impl_->distributed = true;
    const MPI_Aint bytes = world.IsRoot() ? 2 * sizeof(std::int64_t) : 0;
    MPI_Win_allocate(bytes, sizeof(std::int64_t), MPI_INFO_NULL, MPI_COMM_WORLD, &impl_->base,
                     &impl_->window);
    if (world.IsRoot()) {
      MPI_Win_lock(MPI_LOCK_EXCLUSIVE, 0, 0, impl_->window);
      impl_->base[0] = impl_->base[1] = 0;
      MPI_Win_unlock(0, impl_->window);
    }
    MPI_Barrier(MPI_COMM_WORLD);
  }
#else
  (void)world;
#endif
}

SharedCounter::~SharedCounter() {
#ifdef ATLAS_WITH_MPI
  if (impl_->distributed) {
    MPI_Barrier(MPI_COMM_WORLD);
    MPI_Win_free(&impl_->window);
  }
#endif
}

std::int64_t SharedCounter::FetchAdd(int slot, std::int64_t increment) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
#ifdef ATLAS_WITH_MPI
  if (impl_->distributed) {
    std::int64_t previous = 0;
    MPI_Win_lock(MPI_LOCK_SHARED, 0, 0, impl_->window);
    MPI_Fetch_and_op(&increment, &previous, MPI_INT64_T, 0, slot, MPI_SUM, impl_->window);
    MPI_Win_unlock(0, impl_->window);
    return previous;
  }
#endif
  const std::int64_t previous = impl_->local[slot];
  impl_->local[slot] += increment;
  return previous;
}

}  // namespace atlas
