#include "sweep/engine/sweep.h"

#include <ceres/version.h>
#include <omp.h>
#include <sys/statvfs.h>
#include <toml++/toml.h>

#include <algorithm>
#include <atomic>
#include <boost/version.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "core/integrable_cases.h"
#include "files/atomic_file.h"
#include "files/digest.h"
#include "files/owned_files.h"
#include "sweep/engine/mpi_world.h"
#include "sweep/engine/progress.h"
#include "sweep/engine/stop_signal.h"
#include "sweep/evaluation/cell.h"
#include "sweep/evaluation/intervals.h"
#include "sweep/evaluation/onset.h"
#include "sweep/results/cell_codec.h"
#include "sweep/results/manifest_keys.h"
#include "sweep/results/result.h"
#include "sweep/results/run_directory.h"
#include "sweep/results/shard_record.h"
#include "sweep/results/tiles.h"

#ifndef ATLAS_COMPILER_FLAGS
#define ATLAS_COMPILER_FLAGS "unknown"
#endif
#ifndef ATLAS_BUILD_TYPE
#define ATLAS_BUILD_TYPE "unknown"
#endif
#ifndef ATLAS_GIT_COMMIT
#define ATLAS_GIT_COMMIT "unknown"
#endif

namespace atlas {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;

double Since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// CPU time of the calling thread: what a cell costs, whatever else the
// machine runs (a wall clock counts the other processes' turns too).
double ThreadCpuSeconds() {
  timespec now;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

// --- Manifest pieces. ------------------------------------------------------

nlohmann::json ConfigJson(const SweepConfig& config) {
  // Through toml++'s JSON writer: one source of truth, the canonical TOML.
  std::stringstream json;
  json << toml::json_formatter{toml::parse(CanonicalToml(config))};
  return nlohmann::json::parse(json.str());
}

// The law of the ensemble's samples: {"name", and "area" on a leaf}.
nlohmann::json MeasureJson(const SweepConfig& config) {
  nlohmann::json measure = {{"name", std::string(EnsembleMeasureName(config.measure))}};
  if (config.area) measure["area"] = *config.area;
  return measure;
}

nlohmann::json BuildInfo(const std::string& version, const World& world) {
  nlohmann::json info;
  info[manifest_key::kVersion] = version;
  info[manifest_key::kGitCommit] = ATLAS_GIT_COMMIT;
  info["compiler"] = {{"id", ATLAS_COMPILER_ID},
                      {"version", __VERSION__},
                      {"flags", ATLAS_COMPILER_FLAGS},
                      {"build_type", ATLAS_BUILD_TYPE}};
  info["libraries"] = {
      {"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) +
                    "." + std::to_string(EIGEN_MINOR_VERSION)},
      {"boost", std::to_string(BOOST_VERSION / 100000) + "." +
                    std::to_string(BOOST_VERSION / 100 % 1000) + "." +
                    std::to_string(BOOST_VERSION % 100)},
      {"ceres", CERES_VERSION_STRING},
      {"tomlplusplus", std::to_string(TOML_LIB_MAJOR) + "." + std::to_string(TOML_LIB_MINOR) + "." +
                           std::to_string(TOML_LIB_PATCH)},
      {"nlohmann_json", std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." +
                            std::to_string(NLOHMANN_JSON_VERSION_MINOR) + "." +
                            std::to_string(NLOHMANN_JSON_VERSION_PATCH)},
      {"openmp", std::to_string(_OPENMP)},
      {"mpi", world.LibraryVersion()}};
  return info;
}

// Per panel its μ and the integrable loci of its bodies I1·(1, x, y) (core/
// integrable_cases.h): what the figures mark, so scripts can check them.
nlohmann::json PanelsJson(const SweepConfig& config) {
  nlohmann::json panels = nlohmann::json::array();
  for (std::size_t p = 0; p < config.mu.size(); ++p) {
    nlohmann::json loci = nlohmann::json::array();
    for (const IntegrableLocus& locus : IntegrableLoci(config.I1, config.mu[p])) {
      nlohmann::json entry = {{"name", locus.name}, {"label", locus.label}};
      switch (locus.kind) {
        case IntegrableLocus::Kind::kPoint:
          entry["kind"] = "point";
          entry["x"] = locus.x;
          entry["y"] = locus.y;
          break;
        case IntegrableLocus::Kind::kLine:
          entry["kind"] = "line";  // a·x + b·y = c
          entry["a"] = locus.a;
          entry["b"] = locus.b;
          entry["c"] = locus.c;
          break;
        case IntegrableLocus::Kind::kPlane:
          entry["kind"] = "plane";
          break;
      }
      if (locus.needs_zero_area) entry["needs_zero_area"] = true;
      loci.push_back(entry);
    }
    const Vec3& mu = config.mu[p];
    panels.push_back({{"panel", p}, {"mu", {mu[0], mu[1], mu[2]}}, {"integrable_loci", loci}});
  }
  return panels;
}

// Each switchable layer of the schema's table (the cell and the ensemble
// always are) and its state.
nlohmann::json LayersJson(const SweepConfig& config) {
  nlohmann::json layers = nlohmann::json::object();
  for (const LayerInfo& row : kLayerTable) {
    if (row.layer == Layer::kCell || row.layer == Layer::kEnsemble) continue;
    const std::string name(row.name);
    layers[name] = LayerState(config, name);
  }
  return layers;
}

// The manifest's description of the config and what follows from it, the
// part RunSweep and MergeShards both write; `hash` is ConfigHash(config) in
// hex, `source` where the config came from.
nlohmann::json ConfigManifest(const SweepConfig& config, const std::string& hash,
                              const std::string& source) {
  namespace key = manifest_key;
  nlohmann::json manifest = nlohmann::json::object();
  manifest[key::kConfig] = ConfigJson(config);
  manifest[key::kConfigToml] = CanonicalToml(config);
  manifest[key::kConfigHash] = hash;
  manifest[key::kConfigSource] = source;
  manifest[key::kSeed] = config.seed;
  manifest[key::kMeasure] = MeasureJson(config);
  manifest[key::kChaosThreshold] = config.chaos_threshold;
  manifest[key::kLayers] = LayersJson(config);
  manifest[key::kPanels] = PanelsJson(config);
  manifest[key::kTiles] = TileLayout(config).count();
  manifest[key::kColumns] = CsvHeader(ResultColumnsOf(config));
  return manifest;
}

// --- Assembly of the result from the tiles. -------------------------------

// Reads tile t into *tile; false with the problem's line if it is missing
// or corrupt.
using TileReader = std::function<bool(int t, TileData* tile, std::string* problem)>;

// The onset and peak of every body of `panel` over the energy axis
// (sweep/evaluation/onset.h), by (j, i), from each slice's chaotic fraction:
// the tiles are read one at a time, and only the fractions are kept.
bool PanelOnsets(const TileLayout& layout, int panel, const SweepConfig& config,
                 const TileReader& read, std::vector<Onset>* onsets, std::string* problem) {
  const std::size_t plane = static_cast<std::size_t>(config.nx) * config.ny;
  std::vector<SliceFraction> fractions(plane * config.energy.size());  // (j, i, energy)
  for (int e = 0; e < layout.energies(); ++e) {
    for (int t = layout.Index(panel, e, 0, 0); t < layout.Index(panel, e + 1, 0, 0); ++t) {
      TileData tile;
      if (!read(t, &tile, problem)) return false;
      for (const CellResult& cell : tile.cells) {
        const CellKey key = cell.key();
        const std::size_t at = static_cast<std::size_t>(key.j) * config.nx + key.i;
        fractions[at * config.energy.size() + e] =
            SliceFractionOf(cell, cell.Get(Col("energy_absolute")));
      }
    }
  }
  onsets->clear();
  for (std::size_t at = 0; at < plane; ++at) {
    onsets->push_back(
        ChaosOnset(std::span(fractions).subspan(at * config.energy.size(), config.energy.size()),
                   config.onset_fraction));
  }
  return true;
}

// Adds the samples of `cell` that ran to its slice's drift: a NaN drift of
// a sample that ran is an energy that stopped being finite.
void AddSampleDrifts(const CellResult& cell, double bound, SliceDrift* slice) {
  const int off_surface = CategoryCode(Col("sample_status"), "off_surface");
  for (int s = 0; s < cell.samples(); ++s) {
    if (cell.GetSample(Col("sample_status"), s) == off_surface) continue;
    ++slice->samples;
    const double drift = cell.GetSample(Col("sample_energy_drift"), s);
    if (std::isnan(drift) || drift > bound) ++slice->over_drift;
    if (!std::isnan(drift)) slice->drift_max = std::fmax(slice->drift_max, drift);
  }
}

nlohmann::json SlicesJson(const std::vector<SliceDrift>& slices) {
  nlohmann::json list = nlohmann::json::array();
  for (const SliceDrift& slice : slices) {
    list.push_back({{"panel", slice.panel},
                    {"energy_index", slice.energy},
                    {"energy_absolute", slice.energy_absolute},
                    {"energy_drift_max", slice.drift_max},
                    {"samples", slice.samples},
                    {"samples_over_drift", slice.over_drift}});
  }
  return list;
}

// Writes the result files from the tiles (found by `tile_path`) band by
// band, so only one row of tiles is in memory (and, with an energy axis, the
// onsets of one panel, read from its tiles first), then the manifest that
// `manifest(cell_seconds)` gives, last, with each slice's drift (also into
// `slices` if given). False with the first bad tile's reason if any is
// missing or corrupt; no result is written then.
bool AssembleResult(const SweepConfig& config, const std::string& out_dir,
                    const std::function<std::string(int)>& tile_path,
                    const std::function<nlohmann::json(double)>& manifest, std::string* problem,
                    std::vector<SliceDrift>* slices = nullptr) {
  const TileLayout layout(config);
  const std::uint64_t hash = ConfigHash(config);
  const ResultColumns columns = ResultColumnsOf(config);
  const TileReader read = [&](int t, TileData* tile, std::string* why) {
    std::string reason;
    if (ReadTile(tile_path(t), t, layout.Rect(t), hash, config.samples, tile, &reason, columns)) {
      return true;
    }
    *why = "tile " + std::to_string(t) + ": " + reason;
    return false;
  };
  ResultWriter writer(out_dir, config);
  double cell_seconds = 0;
  std::vector<Onset> onsets;
  std::vector<SliceDrift> drifts;
  for (int panel = 0; panel < layout.panels(); ++panel) {
    if (config.HasEnergyAxis() && !PanelOnsets(layout, panel, config, read, &onsets, problem)) {
      return false;  // the writer removes its temporaries
    }
    for (int e = 0; e < layout.energies(); ++e) {
      SliceDrift& drift = drifts.emplace_back();
      drift.panel = panel;
      drift.energy = e;
      drift.energy_absolute = SliceEnergy(config, {.panel = panel, .energy = e});
      for (int ty = 0; ty < layout.tiles_y(); ++ty) {
        std::vector<TileData> band(static_cast<std::size_t>(layout.tiles_x()));
        for (int tx = 0; tx < layout.tiles_x(); ++tx) {
          const int t = layout.Index(panel, e, tx, ty);
          if (!read(t, &band[tx], problem)) return false;
          cell_seconds += band[tx].seconds;
        }
        for (int row = 0; row < band[0].rect.nj; ++row) {
          for (TileData& tile : band) {
            for (int col = 0; col < tile.rect.ni; ++col) {
              CellResult& cell = tile.cells[static_cast<std::size_t>(row * tile.rect.ni + col)];
              if (config.HasEnergyAxis()) {
                const CellKey key = cell.key();
                PutOnset(onsets[static_cast<std::size_t>(key.j) * config.nx + key.i],
                         config.indicator_layer, &cell);
              }
              AddSampleDrifts(cell, config.blowup_energy_drift, &drift);
              writer.Append(cell);
            }
          }
        }
      }
    }
  }
  nlohmann::json record = manifest(cell_seconds);
  record[manifest_key::kSlices] = SlicesJson(drifts);
  writer.Commit(record);
  if (slices != nullptr) *slices = std::move(drifts);
  return true;
}

std::vector<int> ShardTiles(const TileLayout& layout, int shard, int shard_count) {
  std::vector<int> tiles;
  for (int t = shard - 1; t < layout.count(); t += shard_count) tiles.push_back(t);
  return tiles;
}

void Say(const World& world, const std::string& line) {
  if (world.IsRoot()) std::fprintf(stderr, "atlas: %s\n", line.c_str());
}

// Prepares DIR for a run that writes its result there (rank 0, DIR locked):
// refuses a DIR holding anything but this run's result unless forced, and
// removes what a killed run left half-written.
void PrepareRunDirectory(const SweepConfig& config, const RunOptions& options) {
  const std::string& dir = options.out_dir;
  const std::string foreign = ForeignContents(dir, config, options.shard, options.shard_count);
  if (!foreign.empty()) {
    if (!options.force) throw std::runtime_error(foreign);
    RemoveResultEntries(dir);
  }
  RemoveStaleTemporaries(dir);
}

// The --out of a merge, under run's rules: not one of the inputs, locked,
// refused if it holds foreign files or another config's result unless
// forced (which replaces that result and keeps the foreign files), stale
// temporaries removed. A merge that fails before Keep() removes what it
// created: if it made the directory, the directory and all in it.
class OutputDirectory {
 public:
  OutputDirectory(const std::string& dir, const std::vector<std::string>& inputs,
                  const SweepConfig& config, bool force)
      : dir_(dir) {
    std::error_code error;
    for (const std::string& input : inputs) {
      if (fs::equivalent(dir, input, error)) {
        throw std::runtime_error("merge: --out " + dir + " is the shard directory " + input +
                                 "; merge into another directory");
      }
    }
    // Refused before anything is created, then again under the lock.
    CheckContents(config, force);
    created_ = !fs::exists(fs::symlink_status(dir, error));
    lock_ = DirectoryLock::Acquire(dir);
    try {
      CheckContents(config, force);
      const std::string foreign = ForeignContents(dir, config);
      if (!foreign.empty()) RemoveResultEntries(dir);  // forced
      RemoveStaleTemporaries(dir);
    } catch (...) {
      Discard();
      throw;
    }
  }
  ~OutputDirectory() {
    if (!kept_) Discard();
  }
  void Keep() { kept_ = true; }

 private:
  // Refuses what ForeignContents finds, unless forced; --force never
  // overrides a --out that is not a directory of its own (a file, a link)
  // or whose tiles/ or panels/ is a symbolic link (the result would be
  // written through it). The causes are tested here, not read from the
  // message: a user's file may be named "symbolic link notes.txt".
  void CheckContents(const SweepConfig& config, bool force) const {
    const std::string foreign = ForeignContents(dir_, config);
    if (foreign.empty()) return;
    bool forceable = WhyNotOwnDirectory(dir_).empty();
    for (const char* folder : {kTilesFolderName, kPanelsFolderName}) {
      std::error_code error;
      forceable = forceable && !fs::is_symlink(fs::symlink_status(fs::path(dir_) / folder, error));
    }
    if (!force || !forceable) throw std::runtime_error(foreign);
  }
  void Discard() {
    if (!created_) return;
    // Everything in it is this merge's (it made the directory and holds
    // the lock): a part of a result (atlas.csv renamed into place before a
    // full disk stopped the manifest) goes too.
    RemoveResultEntries(dir_);
    RemoveStaleTemporaries(dir_);
    std::error_code ignored;
    fs::remove(fs::path(dir_) / kLockFileName, ignored);
    fs::remove(dir_, ignored);  // only if empty: nothing else is removed
    created_ = false;
  }
  std::string dir_;
  bool created_ = false, kept_ = false;
  DirectoryLock::Handle lock_;
};

// A finished result with this config needs no work; one that fails its
// verification is said so and computed again.
bool AlreadyComplete(const World& world, const std::string& dir, std::uint64_t hash) {
  VerifiedResult result;
  std::string problem;
  if (!VerifyResult(dir, &result, &problem)) {
    if (fs::exists(dir + "/" + kManifestFileName))
      Say(world, problem + "; computing the result again");
    return false;
  }
  return result.config_hash == hash;
}

// OpenMP's default, except that ranks sharing a node share its cores
// (Open MPI says how many ranks run on this node).
int DefaultThreads(const World& world) {
  if (world.size() > 1 && std::getenv("OMP_NUM_THREADS") == nullptr) {
    if (const char* local = std::getenv("OMPI_COMM_WORLD_LOCAL_SIZE")) {
      const int ranks_here = std::max(1, std::atoi(local));
      return std::max(1, omp_get_num_procs() / ranks_here);
    }
  }
  return omp_get_max_threads();
}

}  // namespace

int RunThreads(int requested) { return requested > 0 ? requested : DefaultThreads(World::Get()); }

bool RunOptions::IsValid(std::string* error) const {
  if (out_dir.empty()) {
    *error = "--out: must name a directory";
    return false;
  }
  if (threads < 0) {
    *error = "--threads: must be >= 0";
    return false;
  }
  if (shard_count < 1 || shard < 1 || shard > shard_count) {
    *error = "--shard: expected K/N with 1 <= K <= N, got " + std::to_string(shard) + "/" +
             std::to_string(shard_count);
    return false;
  }
  return true;
}

RunSummary RunSweep(const SweepConfig& config, const RunOptions& options) {
  const Clock::time_point start = Clock::now();
  const std::string started_utc = UtcNow();
  std::string error;
  if (!config.IsValid(&error)) throw std::runtime_error(error);
  if (!options.IsValid(&error)) throw std::runtime_error(error);

  World& world = World::Get();
  const TileLayout layout(config);
  const std::uint64_t hash = ConfigHash(config);
  const ResultColumns columns = ResultColumnsOf(config);
  const std::string& dir = options.out_dir;
  const std::vector<int> shard_tiles = ShardTiles(layout, options.shard, options.shard_count);
  const bool sharded = options.shard_count > 1;

  RunSummary summary;
  summary.tiles_total = static_cast<int>(shard_tiles.size());
  summary.ranks = world.size();
  summary.threads = RunThreads(options.threads);

  // Rank 0 prepares DIR and decides what is left to do.
  std::vector<int> todo;
  int complete_flag = 0;
  DirectoryLock::Handle lock;
  if (world.IsRoot()) {
    lock = DirectoryLock::Acquire(dir);
    PrepareRunDirectory(config, options);
    if (options.resume && !sharded && AlreadyComplete(world, dir, hash)) {
      complete_flag = 1;
    } else {
      // A run that will write the result leaves nothing of an earlier one
      // that could be taken for it (the figures included): not even on
      // --resume, where it would be another config's result until this run
      // completes, and for ever if it is interrupted.
      for (const char* name : {kCsvFileName, kManifestFileName, kShardFileName}) {
        fs::remove(dir + "/" + name);
      }
      RemoveRenderedFigures(dir);
      // config.toml first: it is what marks DIR as this config's run.
      WriteFileAtomically(dir + "/" + kConfigFileName, CanonicalToml(config));
      if (!options.resume) RemoveOwnFolder(dir, kTilesFolderName);
      MakeOwnDirectory(dir + "/" + kTilesFolderName);
      std::map<std::string, int> reasons;
      for (int t : shard_tiles) {
        TileData tile;
        std::string reason;
        if (options.resume && ReadTile(TilePath(dir, t), t, layout.Rect(t), hash, config.samples,
                                       &tile, &reason, columns)) {
          ++summary.tiles_reused;
          continue;
        }
        if (options.resume) {
          ++reasons[reason];
          if (reason != "missing" && options.progress) {
            Say(world, "recomputing tile " + std::to_string(t) + " (" + reason + ")");
          }
        }
        todo.push_back(t);
      }
      if (options.resume && options.progress) {
        Say(world, "resuming: " + std::to_string(summary.tiles_reused) + " of " +
                       std::to_string(shard_tiles.size()) + " tiles reused");
      }
    }
  }
  std::vector<int> flags{complete_flag, summary.tiles_reused};
  world.Broadcast(&flags);
  if (flags[0] != 0) {
    Say(world, dir + " is already complete");  // why nothing happens, even with --quiet
    summary.complete = true;
    summary.tiles_reused = summary.tiles_total;
    return summary;
  }
  world.Broadcast(&todo);
  summary.tiles_reused = flags[1];

  std::int64_t shard_cells = 0, done_before = 0;
  {
    std::set<int> pending(todo.begin(), todo.end());
    for (int t : shard_tiles) {
      shard_cells += layout.Rect(t).cells();
      if (!pending.count(t)) done_before += layout.Rect(t).cells();
    }
  }

  // The work: every thread of every rank claims the next tile. A signal
  // stops the claiming; the tiles in flight finish within the grace period.
  if (!StopHandlersInstalled()) InstallStopHandlers();
  ExitIfStopRequested();
  std::optional<StopModeScope> finishing;
  finishing.emplace(StopMode::kFinishInFlight, options.stop_grace_seconds);
  Progress progress(shard_cells, done_before, options.progress && world.IsRoot());
  SharedCounter counter(world);
  std::atomic<int> computed{0};
  std::string failure;
  const bool distributed = world.size() > 1;
  const int todo_count = static_cast<int>(todo.size());
  std::atomic<bool> failed{false};

  auto compute_tile = [&](CellEvaluator& evaluator, int t) {
    const Clock::time_point tile_start = Clock::now();
    TileData tile;
    tile.index = t;
    tile.config_hash = hash;
    tile.rect = layout.Rect(t);
    tile.samples = config.samples;
    tile.columns = columns;
    for (int j = tile.rect.j0; j < tile.rect.j0 + tile.rect.nj; ++j) {
      for (int i = tile.rect.i0; i < tile.rect.i0 + tile.rect.ni; ++i) {
        tile.cells.push_back(evaluator.Evaluate(
            {.panel = tile.rect.panel, .energy = tile.rect.energy, .i = i, .j = j}));
      }
    }
    tile.seconds = Since(tile_start);
    WriteFileAtomically(TilePath(dir, t), SerializeTile(tile));
    ++computed;
    const std::int64_t cells_done =
        done_before + counter.FetchAdd(1, tile.rect.cells()) + tile.rect.cells();
    progress.Update(cells_done);
  };

  auto record_failure = [&](const std::exception& e) {
#pragma omp critical(atlas_sweep_failure)
    {
      if (failure.empty()) failure = e.what();
    }
    failed = true;
  };

#pragma omp parallel num_threads(summary.threads)
  {
    // No exception may leave a worksharing loop (the other threads would
    // wait at its barrier for ever): failures are recorded and the
    // remaining iterations skipped.
    std::unique_ptr<CellEvaluator> evaluator;
    try {
      evaluator = std::make_unique<CellEvaluator>(config);
    } catch (const std::exception& e) {
      record_failure(e);
    }
    if (distributed) {
      while (evaluator && !failed) {
        try {
          if (StopRequested()) {
            // Hand out the rest at once, so that every rank stops claiming.
            counter.FetchAdd(0, todo_count);
            break;
          }
          const std::int64_t k = counter.FetchAdd(0, 1);
          if (k >= todo_count) break;
          compute_tile(*evaluator, todo[static_cast<std::size_t>(k)]);
        } catch (const std::exception& e) {
          record_failure(e);
        }
      }
    } else {
#pragma omp for schedule(dynamic, 1)
      for (int k = 0; k < todo_count; ++k) {
        if (!evaluator || StopRequested() || failed) continue;  // finish the tiles in flight only
        try {
          compute_tile(*evaluator, todo[static_cast<std::size_t>(k)]);
        } catch (const std::exception& e) {
          record_failure(e);
        }
      }
    }
  }
  if (failed) {
    if (distributed) {
      std::fprintf(stderr, "atlas: error: rank %d: %s\n", world.rank(), failure.c_str());
      world.Abort(1);
    }
    throw std::runtime_error(failure);
  }
  const bool interrupted = world.AnyOf(StopRequested());
  summary.tiles_computed = static_cast<int>(world.Sum(computed.load()));
  progress.Finish(done_before + counter.Read(1));
  world.Barrier();
  finishing.reset();  // from here on a signal stops at once: every write is atomic
  if (interrupted) {
    // The result is assembled by the run that resumes this one.
    summary.interrupted = true;
    summary.wall_seconds = Since(start);
    return summary;
  }

  // Rank 0 writes the result once every tile is there.
  int complete = 0;
  if (world.IsRoot()) {
    std::string problem;
    nlohmann::json manifest = BuildInfo(options.version, world);
    manifest.update(ConfigManifest(config, Hex64(hash), options.config_source));
    manifest[manifest_key::kThreads] = summary.threads;
    manifest[manifest_key::kRanks] = summary.ranks;
    manifest[manifest_key::kCells] = config.CellCount();
    manifest[manifest_key::kStartedUtc] = started_utc;
    if (sharded) {
      bool whole = true;
      double shard_seconds = 0;
      for (int t : shard_tiles) {
        TileData tile;
        if (!ReadTile(TilePath(dir, t), t, layout.Rect(t), hash, config.samples, &tile, &problem,
                      columns)) {
          problem = "tile " + std::to_string(t) + ": " + problem;
          whole = false;
          break;
        }
        shard_seconds += tile.seconds;
      }
      if (whole) {
        manifest[manifest_key::kShard] = {
            {"index", options.shard}, {"count", options.shard_count}, {"tiles", shard_tiles}};
        manifest[manifest_key::kTimings] = {{"wall_seconds", Since(start)},
                                            {"cell_seconds", shard_seconds},
                                            {"tiles_computed", summary.tiles_computed},
                                            {"tiles_reused", summary.tiles_reused}};
        WriteFileAtomically(dir + "/" + kShardFileName, manifest.dump(2) + "\n");
        complete = 1;
      }
    } else {
      const auto finish = [&](double seconds) {
        manifest[manifest_key::kTimings] = {{"wall_seconds", Since(start)},
                                            {"cell_seconds", seconds},
                                            {"tiles_computed", summary.tiles_computed},
                                            {"tiles_reused", summary.tiles_reused}};
        return manifest;
      };
      if (AssembleResult(
              config, dir, [&](int t) { return TilePath(dir, t); }, finish, &problem,
              &summary.slices)) {
        if (!options.keep_tiles) RemoveOwnFolder(dir, kTilesFolderName);
        complete = 1;
      }
    }
    if (!complete) throw std::runtime_error("the result is incomplete: " + problem);
  }
  std::vector<int> complete_flags{complete};
  world.Broadcast(&complete_flags);
  summary.complete = complete_flags[0] != 0;
  summary.wall_seconds = Since(start);
  return summary;
}

void MergeShards(const std::vector<std::string>& shard_dirs, const std::string& out_dir,
                 const std::string& version, bool force) {
  if (shard_dirs.empty()) throw std::runtime_error("merge: no shard directories given");
  // Every key checked before it is used (sweep/results/shard_record.h).
  std::vector<ShardRecord> shards(shard_dirs.size());
  for (std::size_t k = 0; k < shard_dirs.size(); ++k) {
    std::string problem;
    if (!ReadShardRecord(shard_dirs[k], &shards[k], &problem)) throw std::runtime_error(problem);
  }
  const std::string hash = shards[0].config_hash;
  const int count = shards[0].count;
  std::map<int, std::string> dir_of_shard;
  for (std::size_t k = 0; k < shards.size(); ++k) {
    const ShardRecord& shard = shards[k];
    if (shard.config_hash != hash) {
      throw std::runtime_error(shard_dirs[k] + ": comes from another configuration than " +
                               shard_dirs[0]);
    }
    if (shard.count != count) {
      throw std::runtime_error(shard_dirs[k] + ": belongs to a split into " +
                               std::to_string(shard.count) + " shards, not " +
                               std::to_string(count));
    }
    const int index = shard.index;
    if (!dir_of_shard.emplace(index, shard_dirs[k]).second) {
      throw std::runtime_error(shard_dirs[k] + ": shard " + std::to_string(index) +
                               " given twice (also " + dir_of_shard[index] + ")");
    }
  }
  for (int index = 1; index <= count; ++index) {
    if (!dir_of_shard.count(index)) {
      throw std::runtime_error("merge: shard " + std::to_string(index) + "/" +
                               std::to_string(count) + " is missing");
    }
  }
  SweepConfig config;
  std::string error;
  if (!LoadSweepConfig(shards[0].config_toml, shard_dirs[0] + "/" + kShardFileName, {}, &config,
                       &error)) {
    throw std::runtime_error(error);
  }
  if (Hex64(ConfigHash(config)) != hash) {
    throw std::runtime_error(shard_dirs[0] + "/shard.json: config does not match its hash");
  }
  const TileLayout layout(config);
  const auto tile_path = [&](int t) { return TilePath(dir_of_shard[t % count + 1], t); };
  // Every tile is checked before anything in out_dir changes: a merge that
  // fails leaves an earlier result there as it was.
  for (int t = 0; t < layout.count(); ++t) {
    TileData tile;
    std::string reason;
    if (!ReadTile(tile_path(t), t, layout.Rect(t), ConfigHash(config), config.samples, &tile,
                  &reason, ResultColumnsOf(config))) {
      throw std::runtime_error("merge: tile " + std::to_string(t) + " (" + tile_path(t) +
                               "): " + reason);
    }
  }
  // Only now, every input verified, is anything created; a failure from
  // here on removes the --out it created (OutputDirectory).
  OutputDirectory out(out_dir, shard_dirs, config, force);
  World& world = World::Get();
  nlohmann::json manifest = BuildInfo(version, world);
  manifest.update(ConfigManifest(config, hash, shards[0].config_source));
  manifest[manifest_key::kMergedFrom] = nlohmann::json::array();
  double wall = 0;
  for (int index = 1; index <= count; ++index) {
    const ShardRecord& shard = shards[static_cast<std::size_t>(
        std::find(shard_dirs.begin(), shard_dirs.end(), dir_of_shard[index]) - shard_dirs.begin())];
    manifest[manifest_key::kMergedFrom].push_back({{"dir", dir_of_shard[index]},
                                                   {"shard", index},
                                                   {"threads", shard.threads},
                                                   {"ranks", shard.ranks},
                                                   {"timings", shard.timings}});
    wall = std::max(wall, shard.timings["wall_seconds"].get<double>());
  }
  manifest[manifest_key::kShards] = count;
  std::string problem;
  const bool whole = AssembleResult(
      config, out_dir, tile_path,
      [&](double cell_seconds) {
        manifest[manifest_key::kTimings] = {{"cell_seconds", cell_seconds},
                                            {"longest_shard_wall_seconds", wall}};
        return manifest;
      },
      &problem);
  if (!whole) throw std::runtime_error("merge: " + problem);
  out.Keep();
}

PlanEstimate EstimatePlan(const SweepConfig& config, double seconds_per_cell) {
  PlanEstimate plan;
  plan.cells = config.CellCount();
  plan.tiles = TileLayout(config).count();
  plan.panels = static_cast<int>(config.mu.size());
  plan.energies = config.EnergyCount();
  plan.seconds_per_cell = plan.fastest_cell_seconds = plan.slowest_cell_seconds = seconds_per_cell;
  plan.cpu_seconds = seconds_per_cell * static_cast<double>(plan.cells);
  return plan;
}

double PlanEstimate::WallSeconds(int threads, int cores, int ranks) const {
  ranks = std::max(1, ranks);
  // The ranks' threads share the host's cores, as `mpirun -np N` there.
  const int workers = std::max(1, threads) * ranks;
  // No more than the host's cores shared out, which a probe on fewer
  // threads than the run's (fewer cells than threads) could not see.
  const double free_share = std::min(1.0, static_cast<double>(std::max(1, cores)) / workers);
  const double share = core_share > 0 ? std::min(core_share, free_share) : free_share;
  return cpu_seconds / (workers * share) + (ranks > 1 ? rank_startup_seconds : 0.0);
}

double PlanEstimate::RanksSaveSeconds(int threads, int cores, int ranks) const {
  return WallSeconds(threads, cores, 1) - WallSeconds(threads, cores, ranks);
}

PlanEstimate EstimatePlan(const SweepConfig& config, int timed_cells, int threads) {
  const int panels = static_cast<int>(config.mu.size());
  threads = std::max(1, std::min(threads, timed_cells));
  // Cells spread evenly over the plane, cycling through the slices (panels
  // and energies): the cost varies with (x, y) (non-physical cells cost
  // nothing, small inertia ratios turn the rotations' angles large, the
  // balance solve varies). The points
  // are Roberts' R2 sequence, (½ + k·a₁, ½ + k·a₂) mod 1 with a₁ = 1/g,
  // a₂ = 1/g², g the plastic number: any prefix covers the square evenly,
  // where a diagonal sampled mostly the corners and overestimated the
  // publication sweep by 1.6–1.9× against two of its shards run.
  constexpr double kPlastic = 1.32471795724474602596;
  constexpr double a1 = 1.0 / kPlastic, a2 = 1.0 / (kPlastic * kPlastic);
  std::vector<double> cell_seconds(static_cast<std::size_t>(std::max(0, timed_cells)));
  std::vector<double> shares(static_cast<std::size_t>(threads), 0.0);
  // On as many threads as the run will have, so that the share of a core
  // each gets is the one the run would get from the host as it is now.
#pragma omp parallel num_threads(threads)
  {
    CellEvaluator evaluator(config);
    const double cpu_start = ThreadCpuSeconds();
    const Clock::time_point wall_start = Clock::now();
    bool busy = false;
#pragma omp for schedule(dynamic, 1) nowait
    for (int k = 0; k < timed_cells; ++k) {
      const double u = std::fmod(0.5 + k * a1, 1.0), v = std::fmod(0.5 + k * a2, 1.0);
      const int i = std::min(config.nx - 1, static_cast<int>(u * config.nx));
      const int j = std::min(config.ny - 1, static_cast<int>(v * config.ny));
      const double start = ThreadCpuSeconds();
      const int slice = k % (panels * config.EnergyCount());
      evaluator.Evaluate({.panel = slice / config.EnergyCount(),
                          .energy = slice % config.EnergyCount(),
                          .i = i,
                          .j = j});
      cell_seconds[static_cast<std::size_t>(k)] = ThreadCpuSeconds() - start;
      busy = true;
    }
    // Its busy time only: nowait, so no barrier waits for the other threads.
    const double wall = Since(wall_start);
    if (busy && wall > 0) {
      shares[static_cast<std::size_t>(omp_get_thread_num())] =
          std::min(1.0, (ThreadCpuSeconds() - cpu_start) / wall);
    }
  }
  double sum = 0;
  for (double t : cell_seconds) sum += t;
  const double mean = timed_cells > 0 ? sum / timed_cells : 0.0;
  PlanEstimate plan = EstimatePlan(config, mean);
  plan.timed_cells = timed_cells;
  if (timed_cells > 0) {
    double squares = 0;
    for (double t : cell_seconds) squares += (t - mean) * (t - mean);
    plan.seconds_per_cell_error = StandardErrorOfMean(squares, timed_cells);
    plan.fastest_cell_seconds = *std::min_element(cell_seconds.begin(), cell_seconds.end());
    plan.slowest_cell_seconds = *std::max_element(cell_seconds.begin(), cell_seconds.end());
    int busy_threads = 0;
    double share_sum = 0;
    for (double share : shares) {
      if (share > 0) ++busy_threads, share_sum += share;
    }
    plan.probe_threads = threads;
    plan.core_share = busy_threads > 0 ? share_sum / busy_threads : 0.0;
  }
  return plan;
}

double StoragePlan::PeakBytes(int threads) const {
  return std::max(std::max(1, threads) * tile_bytes, assembly_bytes);
}

StoragePlan PlanStorage(const SweepConfig& config, const RunOptions& run) {
  StoragePlan plan;
  const TileLayout layout(config);
  const bool sharded = run.shard_count > 1;
  const ResultColumns columns = ResultColumnsOf(config);
  plan.cell_bytes = static_cast<double>(EncodedCellSize(config.samples, columns));
  // Tile 0 is the largest (only the last column and row are clipped), its
  // band of tiles across the panel the tallest.
  const TileRect first = layout.Rect(0);
  plan.tile_ni = first.ni;
  plan.tile_nj = first.nj;
  plan.tile_bytes = static_cast<double>(first.cells()) * plan.cell_bytes;
  plan.band_nj = first.nj;
  if (!sharded) {
    double band_cells = 0;
    for (int tx = 0; tx < layout.tiles_x(); ++tx) band_cells += layout.Rect(tx).cells();
    if (config.HasEnergyAxis()) {  // PanelOnsets's fractions, then its onsets (at most both)
      const double plane = static_cast<double>(config.nx) * config.ny;
      plan.onset_bytes = plane * (config.EnergyCount() * sizeof(SliceFraction) + sizeof(Onset));
    }
    plan.assembly_bytes = band_cells * plan.cell_bytes + plan.onset_bytes;
  }
  // The shard's tiles; on --resume not those already there whole (a tile of
  // the right size that fails its checksum is replaced by one of the same
  // size). A resumed run whose result is complete writes nothing at all,
  // yet is planned as if its tiles were to be written again.
  for (int t : ShardTiles(layout, run.shard, run.shard_count)) {
    const double bytes = TileFileBytes(layout.Rect(t).cells(), config.samples, columns);
    if (run.resume) {
      std::error_code ec;
      const auto size = fs::file_size(TilePath(run.out_dir, t), ec);
      if (!ec && static_cast<double>(size) == bytes) continue;
    }
    plan.tiles_disk_bytes += bytes;
  }
  if (sharded) return plan;  // a shard writes shard.json, not the result
  // atlas.csv: every per-cell value as %.17g and a comma (at most 25
  // characters); atlas.nc: every value of every cell, before deflation.
  const double csv_row = 25.0 * CsvColumnCount(columns);
  const double cells = static_cast<double>(config.CellCount());
  plan.result_disk_bytes = cells * (csv_row + 2 * plan.cell_bytes);
  return plan;
}

double AvailableMemoryBytes() {
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  double kib = 0;
  std::string unit;
  while (meminfo >> key >> kib >> unit) {
    if (key == "MemAvailable:") return kib * 1024;
  }
  return 0;
}

double FreeDiskBytes(const std::string& dir) {
  // DIR may not exist yet: the file system of its nearest existing parent.
  fs::path at = fs::absolute(dir);
  std::error_code ec;
  while (!fs::exists(at, ec) && at.has_parent_path() && at != at.parent_path()) {
    at = at.parent_path();
  }
  struct statvfs info {};
  if (::statvfs(at.c_str(), &info) != 0) return 0;
  return static_cast<double>(info.f_bavail) * static_cast<double>(info.f_frsize);
}

namespace {

// "2.1 GiB" style, for sizes in messages.
std::string Bytes(double bytes) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int unit = 0;
  while (bytes >= 1024 && unit < 6) {
    bytes /= 1024;
    ++unit;
  }
  char text[48];
  std::snprintf(text, sizeof text, "%.3g %s", bytes, units[unit]);
  return text;
}

}  // namespace

std::string StorageProblem(const SweepConfig& config, const RunOptions& options) {
  const StoragePlan plan = PlanStorage(config, options);
  const int threads = std::max(1, RunThreads(options.threads));
  double budget = config.max_memory_bytes;
  std::string whence = "sweep.max_memory = " + config.max_memory;
  if (budget == 0) {
    const double available = AvailableMemoryBytes();
    budget = available / threads;
    whence = "sweep.max_memory = auto: the available " + Bytes(available) + " / " +
             std::to_string(threads) + " thread(s)";
  }
  const std::string lower = "; lower sweep.tile or ensemble.samples";
  if (budget > 0 && plan.tile_bytes > budget) {
    return "sweep.max_memory: a thread would hold " + Bytes(plan.tile_bytes) + " (a tile of " +
           std::to_string(plan.tile_ni) + " x " + std::to_string(plan.tile_nj) + " cells of " +
           Bytes(plan.cell_bytes) + " at " + std::to_string(config.samples) +
           " samples), more than " + Bytes(budget) + " (" + whence + ")" + lower;
  }
  // The band is held once the threads are done: within their budgets together.
  if (budget > 0 && plan.assembly_bytes > threads * budget) {
    return "sweep.max_memory: the assembly of the result would hold " + Bytes(plan.assembly_bytes) +
           " (a band of " + std::to_string(config.nx) + " x " + std::to_string(plan.band_nj) +
           " cells across a panel), more than " + std::to_string(threads) + " x " + Bytes(budget) +
           " (" + whence + ")" + lower;
  }
  const std::string& dir = options.out_dir;
  const double needed = plan.tiles_disk_bytes + plan.result_disk_bytes;
  const double free = FreeDiskBytes(dir);
  if (free > 0 && needed > free) {
    return dir + ": the run writes up to " + Bytes(needed) + " (tiles " +
           Bytes(plan.tiles_disk_bytes) + ", atlas.csv and atlas.nc " +
           Bytes(plan.result_disk_bytes) + "), more than the " + Bytes(free) +
           " free on its file system";
  }
  return "";
}

SlurmArrayPlan SuggestSlurmArray(const PlanEstimate& plan, int cpus_per_task,
                                 double time_limit_seconds) {
  SlurmArrayPlan array;
  array.cpus_per_task = cpus_per_task;
  // A task's wall time: its tiles (shard K takes the tiles t ≡ K − 1 mod N)
  // in rounds of `cpus_per_task` threads; kSafety covers the estimate's
  // spread over the grid, kStartup loading and the last tiles' writes, and
  // kSlurmSignalLead the time before the limit at which the script's
  // --signal stops atlas.
  constexpr double kSafety = 1.5, kStartup = 60.0;
  const long tiles = std::max(plan.tiles, 1);
  const double per_tile = plan.cpu_seconds / static_cast<double>(tiles);
  auto wall = [&](long shards) {
    const long tiles_per_shard = (tiles + shards - 1) / shards;
    return per_tile * static_cast<double>((tiles_per_shard + cpus_per_task - 1) / cpus_per_task);
  };
  long shards = 1;
  auto needed = [&](long shards) { return kSafety * wall(shards) + kStartup + kSlurmSignalLead; };
  while (shards < tiles && needed(shards) > time_limit_seconds) ++shards;
  array.shards = static_cast<int>(shards);
  array.wall_seconds_per_shard = wall(shards);
  array.fits = needed(shards) <= time_limit_seconds;
  // The limit to ask for: the margin over the estimate, in whole minutes.
  array.time_limit_seconds = std::min(time_limit_seconds, 60.0 * std::ceil(needed(shards) / 60.0));
  return array;
}

}  // namespace atlas
