// A sweep with an energy axis driven through the binary: its tiles carry
// the slice, so an interrupted, resumed, sharded and merged run gives the
// bytes of one uninterrupted run; its atlas.nc has the energy dimension and
// its atlas.csv a row per panel, slice and cell.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/atlas/sweep_harness.h"

namespace {

namespace fs = std::filesystem;
using atlas::testing::RunLogged;
using atlas::testing::Scratch;
using atlas::testing::Slurp;
using atlas::testing::Spawn;
using atlas::testing::TileFiles;
using atlas::testing::Wait;
using atlas::testing::WaitForTiles;

// 2 panels × 3 energies × 4 × 4 cells in tiles of 2: 24 tiles, T = 60 so
// that a kill lands mid-run.
const std::vector<std::string> kStacked = {"--quiet", "--no-render",
                                           "--set",   "grid.nx=4",
                                           "--set",   "grid.ny=4",
                                           "--set",   "sweep.tile=2",
                                           "--set",   "ensemble.samples=2",
                                           "--set",   "integration.time=60",
                                           "--set",   "ensemble.energy=[-0.5, 0.5, 1.5]"};

std::vector<std::string> StackedArgs(const fs::path& out, const std::vector<std::string>& more) {
  std::vector<std::string> args = {"run", "--out", out.string()};
  args.insert(args.end(), kStacked.begin(), kStacked.end());
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

const fs::path& Reference() {
  static const fs::path out = [] {
    const fs::path dir = Scratch() / "energy-reference";
    EXPECT_EQ(RunLogged(StackedArgs(dir, {"--threads", "1"}), "energy-reference"), 0);
    return dir;
  }();
  return out;
}

void ExpectSameResult(const fs::path& out) {
  EXPECT_EQ(Slurp(out / "atlas.csv"), Slurp(Reference() / "atlas.csv"));
  atlas::testing::ExpectSameNetcdfData(Reference(), out);
}

// Runs the Python `script` (Debian's, with xarray) with `args`; true when
// its assertions hold, its output kept in Scratch()/NAME.log.
bool PythonChecks(const std::string& name, const std::string& script,
                  const std::vector<std::string>& args) {
  const fs::path path = Scratch() / (name + ".py"), log = Scratch() / (name + ".log");
  std::ofstream(path) << script;
  std::string command = "/usr/bin/python3 " + path.string();
  for (const std::string& arg : args) command += " " + arg;
  const bool ok = std::system((command + " >" + log.string() + " 2>&1").c_str()) == 0;
  if (!ok) ADD_FAILURE() << command << "\n" << Slurp(log);
  return ok;
}

TEST(EnergyRun, OneRowPerPanelSliceAndCellWithTheSlicesEnergy) {
  const std::string csv = Slurp(Reference() / "atlas.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 2 * 3 * 16);  // header, 96 rows
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_NE(header.find(",status,energy_index,energy,energy_absolute,"), std::string::npos)
      << header;
  // Rows 17–32 are panel 0's second slice, h = 0.5: the 17th data row starts
  // "0,1,0,0,0,0," and holds ",1,0.5,0.5," after its status.
  std::size_t at = 0;
  for (int row = 0; row <= 16; ++row) at = csv.find('\n', at) + 1;
  const std::string row17 = csv.substr(at, csv.find('\n', at) - at);
  EXPECT_EQ(row17.rfind("0,1,0,0,0,0,", 0), 0u) << row17;
  EXPECT_NE(row17.find(",1,0.5,0.5,"), std::string::npos) << row17;
}

TEST(EnergyRun, NetcdfHasTheEnergyDimensionAndTheOnsetOverIt) {
  // xarray: the cell variables on (panel, energy, y, x), the energy a
  // coordinate of the slices' values, the onset on (panel, y, x).
  const std::string script =
      "import sys, xarray as xr\n"
      "ds = xr.open_dataset(sys.argv[1])\n"
      "assert ds.chaotic_fraction.dims == ('panel', 'energy', 'y', 'x'), ds.chaotic_fraction.dims\n"
      "assert ds.sample_mle.dims == ('panel', 'energy', 'y', 'x', 'sample')\n"
      "assert list(ds.energy.values) == [-0.5, 0.5, 1.5], ds.energy.values\n"
      "assert ds.onset_energy.dims == ('panel', 'y', 'x')\n"
      "assert ds.energy_absolute.dims == ('panel', 'energy')\n"
      // The slice labelled h = 0.5 holds atlas.csv's rows of energy_index 1:
      // every cell of both panels, value for value.
      "import csv\n"
      "rows = [r for r in csv.DictReader(open(sys.argv[2])) if r['energy_index'] == '1']\n"
      "assert len(rows) == 2 * 4 * 4, len(rows)\n"
      "at_half = ds.chaotic_fraction.sel(energy=0.5)\n"
      "for r in rows:\n"
      "    got = float(at_half.isel(panel=int(r['panel']), x=int(r['i']), y=int(r['j'])))\n"
      "    want = float(r['chaotic_fraction'] or 'nan')  # an empty field is missing\n"
      "    assert got == want or (got != got and want != want), (r, got)\n";
  PythonChecks("energy_check", script,
               {(Reference() / "atlas.nc").string(), (Reference() / "atlas.csv").string()});
}

// Every body integrable on every leaf (Lagrange, Kovalevskaya, the sphere,
// the free Euler top) has no chaotic sample at any slice, so no onset: its
// samples say so, the regime is not consulted. Two sweeps of 4 × 4 cells
// that hold such bodies (x, y in {0.5, 1, 1.5, 2}: the sphere (1, 1), μ = e₁'s
// Lagrange diagonal and Kovalevskaya (1, 0.5), (0.5, 1), μ = e₃'s Lagrange
// line x = 1 and Kovalevskaya (2, 2)) at the energy example's six slices,
// and the free top μ = 0 (every cell euler) at h = 0.1, 1 and 10; 16
// samples of T = 200 as the default atlas.
TEST(EnergyRun, IntegrableBodiesAreRegularAtEverySlice) {
  const std::vector<std::string> grid = {
      "--quiet", "--no-render", "--set", "grid.x=[0.5, 2.0]", "--set", "grid.y=[0.5, 2.0]",
      "--set",   "grid.nx=4",   "--set", "grid.ny=4"};
  const fs::path tops = Scratch() / "energy-integrable", free = Scratch() / "energy-free-top";
  std::vector<std::string> args = {
      "run", (fs::path(ATLAS_SOURCE_DIR) / "data/energy.toml").string(), "--out", tops.string()};
  args.insert(args.end(), grid.begin(), grid.end());
  ASSERT_EQ(RunLogged(args, "energy-integrable"), 0);
  args = {"run",
          "--out",
          free.string(),
          "--set",
          "body.mu=[[0.0, 0.0, 0.0]]",
          "--set",
          "ensemble.energy=[0.1, 1.0, 10.0]"};
  args.insert(args.end(), grid.begin(), grid.end());
  ASSERT_EQ(RunLogged(args, "energy-free-top"), 0);
  const std::string script =
      "import sys, numpy as np, xarray as xr\n"
      "for path in sys.argv[1:]:\n"
      "    ds = xr.open_dataset(path + '/atlas.nc')\n"
      "    words = ds.regime.attrs['flag_meanings'].split()\n"
      "    codes = [words.index(w) for w in ('lagrange', 'kovalevskaya', 'spherical', 'euler')]\n"
      "    regime = ds.regime.isel(energy=0).values\n"
      "    mask = np.isin(regime, codes)\n"
      "    assert mask.sum() > 0, path\n"
      "    f = ds.chaotic_fraction.values\n"
      "    for e in range(ds.sizes['energy']):\n"
      "        assert (f[:, e][mask] == 0).all(), (path, e, f[:, e][mask])\n"
      "    never = ds.onset_status.attrs['flag_meanings'].split().index('never')\n"
      "    assert (ds.onset_status.values[mask] == never).all(), path\n"
      "    print(path, int(mask.sum()), 'integrable bodies, none chaotic')\n";
  PythonChecks("integrable_check", script, {tops.string(), free.string()});
}

// One energy keeps the files of a result without an axis: the variables on
// (panel, y, x), no energy columns in atlas.csv, and the energy a scalar
// coordinate, so two-line plots of older results keep working.
TEST(EnergyRun, OneEnergyIsAScalarCoordinate) {
  const fs::path out = Scratch() / "energy-one";
  ASSERT_EQ(RunLogged({"run", "--out", out.string(), "--quiet", "--no-render", "--set", "grid.nx=2",
                       "--set", "grid.ny=2", "--set", "ensemble.samples=2", "--set",
                       "integration.time=20", "--set", "ensemble.energy=0.75"},
                      "energy-one"),
            0);
  const std::string header = Slurp(out / "atlas.csv").substr(0, 400);
  EXPECT_EQ(header.find("energy_index"), std::string::npos) << header;
  const std::string script =
      "import sys, xarray as xr\n"
      "ds = xr.open_dataset(sys.argv[1])\n"
      "assert ds.mle_mean.dims == ('panel', 'y', 'x'), ds.mle_mean.dims\n"
      "assert 'energy' not in ds.dims and 'energy' in ds.mle_mean.coords\n"
      "assert float(ds.mle_mean.energy) == 0.75 and float(ds.energy) == 0.75\n";
  PythonChecks("energy_one_check", script, {(out / "atlas.nc").string()});
}

TEST(EnergyRun, KilledThenResumedGivesTheSameBytes) {
  const fs::path out = Scratch() / "energy-killed";
  const pid_t pid = Spawn(StackedArgs(out, {"--threads", "1"}), Scratch() / "energy-killed.log");
  WaitForTiles(out, 3);
  ::kill(pid, SIGKILL);
  EXPECT_EQ(Wait(pid), 128 + SIGKILL);
  EXPECT_LT(TileFiles(out), 24) << "the run finished before the kill; make the tiles slower";
  ASSERT_EQ(RunLogged(StackedArgs(out, {"--threads", "2", "--resume"}), "energy-resume"), 0);
  ExpectSameResult(out);
}

TEST(EnergyRun, ShardedThenMergedGivesTheSameBytes) {
  std::vector<std::string> merge = {"merge"};
  for (int shard = 1; shard <= 3; ++shard) {
    const fs::path dir = Scratch() / ("energy-shard-" + std::to_string(shard));
    ASSERT_EQ(RunLogged(StackedArgs(dir, {"--shard", std::to_string(shard) + "/3"}),
                        "energy-shard-" + std::to_string(shard)),
              0);
    merge.push_back(dir.string());
  }
  const fs::path merged = Scratch() / "energy-merged";
  merge.insert(merge.end(), {"--out", merged.string(), "--no-render"});
  ASSERT_EQ(RunLogged(merge, "energy-merge"), 0);
  ExpectSameResult(merged);
}

}  // namespace
