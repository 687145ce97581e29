#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "sweep/config/cell_setup.h"
#include "sweep/config/result_schema.h"
#include "sweep/engine/sweep.h"
#include "sweep/results/cell_codec.h"
#include "sweep/results/tiles.h"

namespace atlas {
namespace {

PlanEstimate Plan(int tiles, double cpu_seconds) {
  PlanEstimate plan;
  plan.tiles = tiles;
  plan.cpu_seconds = cpu_seconds;
  return plan;
}

TEST(SuggestSlurmArray, FewestShardsWhoseTilesFitTheLimitWithTheMargin) {
  // 10 tiles of 100 CPU-s each, 2 CPUs per task, 10 minutes per task; the
  // margin is 1.5 × the wall + 60 s + the script's 120 s signal lead.
  // 1 shard: 10 tiles in 5 rounds of 2 = 500 s, 1.5·500 + 180 = 930 > 600;
  // 2 shards: 5 tiles in 3 rounds = 300 s, 1.5·300 + 180 = 630 > 600;
  // 3 shards: 4 tiles in 2 rounds = 200 s, 1.5·200 + 180 = 480 ≤ 600, asked
  // for as 8 whole minutes (480 s).
  const SlurmArrayPlan array = SuggestSlurmArray(Plan(10, 1000), 2, 600);
  EXPECT_EQ(array.shards, 3);
  EXPECT_EQ(array.cpus_per_task, 2);
  EXPECT_DOUBLE_EQ(array.wall_seconds_per_shard, 200);
  EXPECT_DOUBLE_EQ(array.time_limit_seconds, 480);
  EXPECT_TRUE(array.fits);
}

TEST(SuggestSlurmArray, SaysWhenEvenOneTilePerShardDoesNotFit) {
  // 2 tiles of 1000 CPU-s: one tile alone takes 1000 s > the 600 s limit.
  const SlurmArrayPlan array = SuggestSlurmArray(Plan(2, 2000), 4, 600);
  EXPECT_EQ(array.shards, 2);  // one tile per shard, the most there can be
  EXPECT_DOUBLE_EQ(array.wall_seconds_per_shard, 1000);
  EXPECT_DOUBLE_EQ(array.time_limit_seconds, 600);  // never more than the limit
  EXPECT_FALSE(array.fits);
}

// The tile files of the run, counted one by one from the layout's rects.
double TileFilesBytes(const SweepConfig& config, const std::vector<int>& tiles) {
  const TileLayout layout(config);
  double bytes = 0;
  for (int t : tiles)
    bytes += TileFileBytes(layout.Rect(t).cells(), config.samples, ResultColumns());
  return bytes;
}

std::vector<int> AllTiles(const SweepConfig& config) {
  std::vector<int> tiles(static_cast<std::size_t>(TileLayout(config).count()));
  for (std::size_t t = 0; t < tiles.size(); ++t) tiles[t] = static_cast<int>(t);
  return tiles;
}

TEST(PlanEstimate, WallTimeDividesTheCpuTimeByTheCoresTheThreadsGet) {
  PlanEstimate plan = EstimatePlan(SweepConfig{}, 0.05);  // 2400 cells x 0.05 s
  EXPECT_EQ(plan.cpu_seconds, 120);
  EXPECT_EQ(plan.fastest_cell_seconds, 0.05);  // a given time has no spread
  EXPECT_EQ(plan.slowest_cell_seconds, 0.05);
  EXPECT_EQ(plan.seconds_per_cell_error, 0);
  // Nothing probed: a core each, up to the host's.
  EXPECT_EQ(plan.WallSeconds(2, 8), 60);  // 120 s over 2 cores
  EXPECT_EQ(plan.WallSeconds(4, 2), 60);  // 4 threads on 2 cores: half a core each
  // Probed at a third of a core each (a 2-core host running 6 threads).
  plan.core_share = 1.0 / 3;
  EXPECT_DOUBLE_EQ(plan.WallSeconds(2, 2), 180);  // 120 / (2 / 3)
  // Probed at 0.9 on 1 thread, run on 4 of 2 cores: half a core each at most.
  plan.core_share = 0.9;
  EXPECT_EQ(plan.WallSeconds(4, 2), 60);
}

TEST(PlanEstimate, RanksShareTheHostsCoresAndAddTheirStartUp) {
  PlanEstimate plan = EstimatePlan(SweepConfig{}, 0.05);      // 120 s CPU, as above
  EXPECT_EQ(plan.rank_startup_seconds, kRankStartupSeconds);  // the measured default
  plan.rank_startup_seconds = 1;
  EXPECT_EQ(plan.WallSeconds(1, 2, 1), 120);      // one rank: no start-up
  EXPECT_EQ(plan.WallSeconds(1, 2, 2), 61);       // 2 ranks x 1 thread, a core each: 60 + 1
  EXPECT_EQ(plan.RanksSaveSeconds(1, 2, 2), 59);  // 120 - 61
  // 2 ranks x 2 threads on 2 cores: half a core each, 120 / 2 + 1 = 61,
  // where 1 rank of 2 threads took the cores already (60 s): 1 s lost.
  EXPECT_EQ(plan.WallSeconds(2, 2, 2), 61);
  EXPECT_EQ(plan.RanksSaveSeconds(2, 2, 2), -1);
  // Probed at half a core each: 2 ranks x 1 thread, 120 / (2 x 0.5) + 1.
  plan.core_share = 0.5;
  EXPECT_EQ(plan.WallSeconds(1, 2, 2), 121);
}

TEST(PlanEstimate, AJobShorterThanTheRanksStartUpDoesNotGainFromThem) {
  // Binary fractions, so that every sum below is exact.
  PlanEstimate plan = Plan(2, 1.25);  // 1.25 s CPU on free cores
  plan.rank_startup_seconds = 0.75;
  // 2 ranks x 1 thread on 2 cores save 1.25 - 0.625 = 0.625 s, less than
  // the 0.75 s start-up: 0.625 + 0.75 = 1.375 s against 1.25 s on one rank.
  EXPECT_EQ(plan.WallSeconds(1, 2, 2), 1.375);
  EXPECT_EQ(plan.RanksSaveSeconds(1, 2, 2), -0.125);
  // 4 ranks on 4 cores save 1.25 - 0.3125 = 0.9375 s > 0.75 s: 0.1875 s gained.
  EXPECT_EQ(plan.RanksSaveSeconds(1, 4, 4), 0.1875);
  // Break-even on 2 ranks: the job's CPU at twice the start-up, 1.5 s
  // (0.75 + 0.75 against 1.5): no gain.
  plan.cpu_seconds = 1.5;
  EXPECT_EQ(plan.RanksSaveSeconds(1, 2, 2), 0);
  plan.cpu_seconds = 2;  // 2 - (1 + 0.75): 0.25 s gained
  EXPECT_EQ(plan.RanksSaveSeconds(1, 2, 2), 0.25);
}

TEST(PlanEstimate, TimesEachProbedCellOnTheRunsThreads) {
  SweepConfig config;
  config.nx = config.ny = 4;
  config.samples = 2;
  config.time = 10;
  const PlanEstimate plan = EstimatePlan(config, 5, 2);
  EXPECT_EQ(plan.timed_cells, 5);
  EXPECT_EQ(plan.probe_threads, 2);
  EXPECT_LE(plan.fastest_cell_seconds, plan.seconds_per_cell);
  EXPECT_LE(plan.seconds_per_cell, plan.slowest_cell_seconds);
  EXPECT_TRUE(std::isfinite(plan.seconds_per_cell_error));  // 5 cells: n - 1 = 4 > 0
  EXPECT_GT(plan.core_share, 0);  // a thread's CPU time over its wall time
  EXPECT_LE(plan.core_share, 1);
  EXPECT_EQ(plan.cpu_seconds, 32 * plan.seconds_per_cell);  // 2 panels x 16 cells
}

TEST(PlanStorage, TileCellsTimesTheEncodedCellAndTheAssemblysBand) {
  SweepConfig config;  // 2 panels x 30 x 40 cells, tiles of 4 x 4, 16 samples
  const StoragePlan plan = PlanStorage(config);
  const double cell = static_cast<double>(EncodedCellSize(16, ResultColumns()));
  EXPECT_EQ(plan.cell_bytes, cell);
  EXPECT_EQ(plan.tile_bytes, 16 * cell);          // 4 x 4 cells
  EXPECT_EQ(plan.assembly_bytes, 30 * 4 * cell);  // a band: nx = 30 across, 4 rows
  // The tiles in flight on 8 threads (8 x 16 cells) outweigh the band (120).
  EXPECT_EQ(plan.PeakBytes(8), 8 * 16 * cell);
  EXPECT_EQ(plan.PeakBytes(1), 30 * 4 * cell);
  // 160 tiles (2 x 8 x 10), the column at i = 28 two cells wide.
  EXPECT_EQ(plan.tiles_disk_bytes, TileFilesBytes(config, AllTiles(config)));
  EXPECT_GT(plan.result_disk_bytes, 2400 * 2 * cell);  // atlas.nc, and atlas.csv beside
}

TEST(PlanStorage, WithAnEnergyAxisTheAssemblyHoldsAPanelsOnsets) {
  SweepConfig config;  // 30 x 40 cells per panel
  config.energy = {0.5, 1.0, 1.5};
  const StoragePlan plan = PlanStorage(config);
  const double cell = static_cast<double>(EncodedCellSize(config.samples, ResultColumnsOf(config)));
  // 1200 bodies x (3 slices' fractions of 4 doubles and a blow-up flag, 40
  // bytes each with padding, and one onset of 4 doubles, a string_view and 2
  // ints, 56 bytes on a 64-bit machine).
  EXPECT_EQ(plan.onset_bytes, 1200 * (3 * 40 + 56));
  EXPECT_EQ(plan.assembly_bytes, 30 * 4 * cell + plan.onset_bytes);
}

TEST(PlanStorage, TilesAreClippedToTheGrid) {
  SweepConfig config;
  config.nx = config.ny = 2;
  config.tile = 4096;  // one tile per panel, of the grid's 2 x 2 cells (not 4096²)
  const StoragePlan plan = PlanStorage(config);
  const double cell = static_cast<double>(EncodedCellSize(config.samples, ResultColumns()));
  EXPECT_EQ(plan.tile_ni, 2);
  EXPECT_EQ(plan.tile_nj, 2);
  EXPECT_EQ(plan.tile_bytes, 4 * cell);
  EXPECT_EQ(plan.assembly_bytes, 4 * cell);  // the band is the one tile
  EXPECT_EQ(plan.tiles_disk_bytes,
            2 * TileFileBytes(4, config.samples, ResultColumns()));  // 2 panels
}

TEST(PlanStorage, AShardWritesItsTilesAndNoResult) {
  SweepConfig config;  // 160 tiles
  RunOptions shard;
  shard.shard = 2;
  shard.shard_count = 3;  // tiles 1, 4, 7, …, 157: 53 of them
  const StoragePlan plan = PlanStorage(config, shard);
  std::vector<int> tiles;
  for (int t = 1; t < 160; t += 3) tiles.push_back(t);
  ASSERT_EQ(tiles.size(), 53u);
  EXPECT_EQ(plan.tiles_disk_bytes, TileFilesBytes(config, tiles));
  EXPECT_EQ(plan.result_disk_bytes, 0);
  EXPECT_EQ(plan.assembly_bytes, 0);  // no band: merge assembles the result
}

TEST(PlanStorage, AResumedRunCountsOnlyTheTilesNotThereYet) {
  SweepConfig config;
  config.mu = {config.mu[0]};  // 80 tiles of one panel
  RunOptions resume;
  resume.resume = true;
  resume.out_dir = ::testing::TempDir() + "/plan_storage_resume";
  std::filesystem::remove_all(resume.out_dir);
  std::filesystem::create_directories(resume.out_dir + "/tiles");
  // Tile 0 whole (its size: TileFileBytes of 16 cells), tile 1 truncated to 1 byte.
  std::ofstream(TilePath(resume.out_dir, 0), std::ios::binary) << std::string(
      static_cast<std::size_t>(TileFileBytes(16, config.samples, ResultColumns())), 'x');
  std::ofstream(TilePath(resume.out_dir, 1), std::ios::binary) << "x";
  std::vector<int> missing = AllTiles(config);
  missing.erase(missing.begin());  // all but tile 0
  EXPECT_EQ(PlanStorage(config, resume).tiles_disk_bytes, TileFilesBytes(config, missing));
  resume.resume = false;  // afresh: every tile again
  EXPECT_EQ(PlanStorage(config, resume).tiles_disk_bytes, TileFilesBytes(config, AllTiles(config)));
  std::filesystem::remove_all(resume.out_dir);
}

TEST(StorageProblem, RefusesMemoryPastTheBudgetNamingTheKey) {
  SweepConfig config;
  config.nx = config.ny = 64;
  config.tile = 64;  // 64 x 64 = 4096 cells of 16 samples (kilobytes each): megabytes
  config.max_memory = "1MiB";
  config.max_memory_bytes = 1 << 20;
  RunOptions options;
  options.threads = 1;
  options.out_dir = ::testing::TempDir();
  ASSERT_GT(PlanStorage(config).tile_bytes, 1 << 20);
  const std::string problem = StorageProblem(config, options);
  EXPECT_EQ(problem.rfind("sweep.max_memory: a thread would hold ", 0), 0u) << problem;
  EXPECT_NE(problem.find("(a tile of 64 x 64 cells"), std::string::npos) << problem;
  EXPECT_NE(problem.find("more than 1 MiB (sweep.max_memory = 1MiB)"), std::string::npos)
      << problem;
  config.tile = 4;  // the default: 16 cells a tile, a band of 64 x 4, kilobytes each
  EXPECT_EQ(StorageProblem(config, options), "");
}

TEST(StorageProblem, RefusesABandPastTheThreadsBudgetsTogether) {
  SweepConfig config;
  config.max_memory = "1MiB";
  config.max_memory_bytes = 1 << 20;
  config.ny = 1;
  config.tile = 1;  // tiles of 1 cell; the band: nx cells of one row
  const double cell = static_cast<double>(EncodedCellSize(config.samples, ResultColumns()));
  // A band of 1.5 MiB: past one thread's 1 MiB, within two threads' 2 MiB.
  config.nx = static_cast<int>(1.5 * (1 << 20) / cell);
  RunOptions options;
  options.out_dir = ::testing::TempDir();
  options.threads = 1;
  const std::string problem = StorageProblem(config, options);
  EXPECT_EQ(problem.rfind("sweep.max_memory: the assembly of the result would hold ", 0), 0u)
      << problem;
  EXPECT_NE(problem.find("more than 1 x 1 MiB (sweep.max_memory = 1MiB)"), std::string::npos)
      << problem;
  options.threads = 2;
  EXPECT_EQ(StorageProblem(config, options), "");
}

}  // namespace
}  // namespace atlas
