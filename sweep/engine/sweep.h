// The atlas sweep: every cell of every panel, computed tile by tile over
// OpenMP threads and MPI ranks, checkpointed, resumable, and bitwise
// reproducible (README.md, "Sweeps").
//
// A result directory DIR holds, while the run is under way, DIR/tiles/ (one
// checksummed file per finished tile, see sweep/results/tiles.h) and
// DIR/config.toml (the resolved config). When every tile is present, rank 0
// writes the result (sweep/results/result.h: atlas.csv and atlas.nc, then
// manifest.json last, in one commit). Cells depend only on the config and
// their CellKey, tiles hold their typed values bit for bit, and the result is
// assembled in a fixed order from the tiles, so its bytes do not depend on
// threads, ranks, shards, tile order or interruptions.
//
//   int main() {
//     const atlas::SweepConfig config;  // the defaults
//     atlas::RunOptions options;
//     options.out_dir = "out/atlas";
//     atlas::RunSummary summary = atlas::RunSweep(config, options);
//     return summary.interrupted ? atlas::kExitResumable : 0;
//   }
//
// A shard (--shard K/N) computes the tiles t with t mod N = K − 1 and writes
// DIR/shard.json instead of the CSV; MergeShards joins N shards.
#ifndef ATLAS_SWEEP_ENGINE_SWEEP_H_
#define ATLAS_SWEEP_ENGINE_SWEEP_H_

#include <cstdint>
#include <string>
#include <vector>

#include "sweep/config/config.h"
#include "sweep/engine/stop_signal.h"  // kExitResumable: the status of an interrupted run

namespace atlas {

struct RunOptions {
  std::string out_dir = "out/atlas";
  int threads = 0;                 // OpenMP threads per rank; 0 = OpenMP's default
  bool resume = false;             // reuse verified tiles of DIR; else start afresh
  bool force = false;              // write into a DIR holding another result or foreign files
  double stop_grace_seconds = 20;  // after a signal, the wait for the tiles in flight
  bool keep_tiles = false;         // keep DIR/tiles after the result is written
  int shard = 1;                   // this job's share K of N (1 ≤ K ≤ N)
  int shard_count = 1;
  bool progress = true;                              // rank 0 reports on stderr
  std::string config_source = "(embedded default)";  // for the manifest
  std::string version = "unknown";                   // of the binary

  bool IsValid(std::string* error) const;
};

// The energy drift of one slice (a panel, and an energy of the axis) over
// every sample of its cells that ran, those that blew up included: the
// per-cell energy_drift_max is over the ok samples only.
struct SliceDrift {
  int panel = 0;
  int energy = 0;               // the slice's index in ensemble.energy
  double energy_absolute = 0;   // its h on the panel
  double drift_max = 0;         // the largest finite sample_energy_drift
  std::int64_t samples = 0;     // samples that ran (not off_surface)
  std::int64_t over_drift = 0;  // of them, drift > blowup_energy_drift or energy not finite
};

struct RunSummary {
  bool complete = false;     // atlas.csv (or this shard) is whole
  bool interrupted = false;  // a signal stopped it; --resume continues
  int tiles_total = 0;       // of this shard
  int tiles_reused = 0;      // verified from an earlier run
  int tiles_computed = 0;    // by this run, over all ranks
  int threads = 1;
  int ranks = 1;
  double wall_seconds = 0;
  std::vector<SliceDrift> slices;  // of a complete, assembled result (not of a shard)
};

// Runs (or resumes) the sweep. Collective over MPI ranks. Locks DIR for the
// process (sweep/results/run_directory.h) and refuses a DIR that holds anything but
// this config's result unless options.force. Throws std::runtime_error on
// I/O failures. SIGINT/SIGTERM stop it (sweep/engine/stop_signal.h): the tiles in
// flight finish and it returns with `interrupted`; the result is assembled
// by the run that resumes it.
RunSummary RunSweep(const SweepConfig& config, const RunOptions& options);

// Joins the shard directories into `out_dir` (atlas.csv, manifest.json,
// config.toml). Throws std::runtime_error, naming the problem, if the set is
// incomplete, mixes configurations or holds a corrupt tile; all of it is
// checked before anything is created. `out_dir` follows run's rules: it is
// locked, it must not be one of the shards, and foreign files or another
// config's result there are refused unless `force` (which replaces the
// result and keeps the foreign files). A merge that fails leaves no
// temporary, and no `out_dir` if it created it.
void MergeShards(const std::vector<std::string>& shard_dirs, const std::string& out_dir,
                 const std::string& version, bool force = false);

// The wall time an `mpirun -np 2` run of atlas spends beyond a run on 2
// threads, cells aside: mpirun starting its processes, MPI_Init (its
// transports probed, the shared-memory segments set up) and MPI_Finalize,
// the idle rank polling while the other finishes and rank 0 writes the
// result. Measured on a lightly loaded 2-core host with Open MPI 4.1
// (bench/mpi_startup.sh; BENCHMARKS.md, "MPI start-up"): 0.5-0.6 s whatever
// the grid, 0.7-0.9 s at load 5. A cluster's launcher and network differ:
// the order of its figure, not the figure.
constexpr double kRankStartupSeconds = 0.6;

struct PlanEstimate {
  std::int64_t cells = 0;
  int tiles = 0;
  int panels = 0;
  int energies = 1;             // slices of the energy axis
  int timed_cells = 0;          // cells evaluated to time the estimate
  double seconds_per_cell = 0;  // their mean CPU time (the thread's CPU clock, not the wall)
  // The timed cells' spread: the cheapest and the dearest, and the standard
  // error of their mean (NaN below 2 cells; 0 for a given time).
  double fastest_cell_seconds = 0, slowest_cell_seconds = 0;
  double seconds_per_cell_error = 0;
  double cpu_seconds = 0;  // cells · seconds_per_cell
  // The share of a core each of the probe's threads had: its CPU time over
  // the wall time it was busy, averaged over the threads (1 on an idle host
  // with a core per thread; below on a loaded or oversubscribed one). 0 when
  // nothing was timed.
  int probe_threads = 0;
  double core_share = 0;
  // What a run on more than one MPI rank spends outside its cells, in wall
  // seconds (kRankStartupSeconds unless set).
  double rank_startup_seconds = kRankStartupSeconds;

  // The run's wall time on `ranks` ranks of `threads` threads each on a host
  // of `cores` cores, each thread with the probe's share of a core, at most
  // its share of the cores, plus rank_startup_seconds when ranks > 1.
  double WallSeconds(int threads, int cores, int ranks = 1) const;
  // The wall time `ranks` ranks save over one rank of as many threads,
  // their start-up included: below 0 when the job is too short to gain
  // from them (or the cores are already taken by the threads).
  double RanksSaveSeconds(int threads, int cores, int ranks) const;
};

// Times `timed_cells` cells spread over the grid and panels on `threads`
// threads at once (each with a CellEvaluator of its own, as the run has)
// and extrapolates (none: only the counts, seconds_per_cell 0).
PlanEstimate EstimatePlan(const SweepConfig& config, int timed_cells = 6, int threads = 1);
// The same with the CPU time of a cell given (measured elsewhere): no cell is
// computed, timed_cells is 0.
PlanEstimate EstimatePlan(const SweepConfig& config, double seconds_per_cell);

// How long before its time limit data/atlas-array.slurm's
// `--signal=B:TERM@120` stops atlas: a task's limit must leave it.
constexpr double kSlurmSignalLead = 120.0;

// The OpenMP threads per rank of a run asking for `requested` (0: the
// default, OpenMP's, except that ranks sharing a node share its cores):
// what RunSweep uses, and what its storage is planned for.
int RunThreads(int requested);

// What a run holds in memory and writes to disk, planned from the config and
// the tile layout alone (no cell is computed). Its two phases are apart: each
// thread holds one tile's cells while it computes it (tiles at the grid's
// edges are clipped to it); once every tile is done, rank 0 alone holds one
// band of tiles across a panel while it writes the result. DIR receives the
// run's tiles (its shard's; on --resume those not there yet), then, unless
// the run is a shard, atlas.csv and atlas.nc.
struct StoragePlan {
  double cell_bytes = 0;  // one cell encoded (sweep/config/result_schema.h) at the config's samples
  int tile_ni = 0, tile_nj = 0;  // the largest tile: min(tile, nx) x min(tile, ny) cells
  double tile_bytes = 0;         // what a thread holds: the largest tile's cells
  int band_nj = 0;               // the tallest band: nx x band_nj cells
  // With an energy axis, one panel's chaotic fractions over every slice and
  // the onsets computed from them, held while the panel is written.
  double onset_bytes = 0;
  // The band and the onsets, held by rank 0 to write the result (0 for a shard).
  double assembly_bytes = 0;
  double tiles_disk_bytes = 0;   // the tile files the run writes into DIR/tiles
  double result_disk_bytes = 0;  // atlas.csv and atlas.nc (undeflated: at most this; 0 for a shard)

  // The most the run holds at once on `threads` threads: the tiles in
  // flight, or later the band.
  double PeakBytes(int threads) const;
};
// `run` gives the shard, --resume and DIR (the defaults: a whole run afresh).
StoragePlan PlanStorage(const SweepConfig& config, const RunOptions& run = RunOptions());

// The available memory of the machine (/proc/meminfo MemAvailable) and the
// free space of the file system `dir` is (or would be) on, in bytes; 0 where
// unknown.
double AvailableMemoryBytes();
double FreeDiskBytes(const std::string& dir);

// Empty when the run `options` of `config` fits (on RunThreads(options.threads)
// threads): each thread's tile within sweep.max_memory (or, for "auto", the
// available memory over the threads), the assembly's band within the threads'
// budgets together, its bytes within the free space of DIR's file system.
// Else the one-line reason naming the limit.
std::string StorageProblem(const SweepConfig& config, const RunOptions& options);

// A Slurm job array for the plan (data/atlas-array.slurm): tasks of
// `cpus_per_task` threads, each within `time_limit_seconds`.
struct SlurmArrayPlan {
  int cpus_per_task = 0;
  int shards = 0;                     // --array=1-shards, one --shard K/shards each
  double wall_seconds_per_shard = 0;  // the estimate, before the safety margin
  // --time to ask for, in whole minutes, ≤ the limit: 1.5 × the estimate
  // + 60 s of start and writes + the kSlurmSignalLead.
  double time_limit_seconds = 0;
  bool fits = false;  // false: even one tile per shard may exceed the limit
};
SlurmArrayPlan SuggestSlurmArray(const PlanEstimate& plan, int cpus_per_task,
                                 double time_limit_seconds);

}  // namespace atlas

#endif  // ATLAS_SWEEP_ENGINE_SWEEP_H_
