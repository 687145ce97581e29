#!/usr/bin/python3
"""Checks `atlas profile` against `atlas run`, and its --output FILE.nc as a user reads it.

  check_profile_output.py ATLAS DIR

Runs a tiny sweep with an energy axis (2 panels, the second with |mu| = 2;
three relative slices 0.1, 1.5 and 6; 3 x 2 cells, 4 samples, T = 20) with
ATLAS into DIR/run, then `atlas profile` of its cell (panel 1, i 2, j 1)
with the same config: its body I1 (1, x, y) from the row's x and y (I1 = 1),
its mu, its key (--cell 2,1 --panel 1) and no --energy (the config's axis).
Requires:
- the profile's JSON holds, at every slice, the run's atlas.csv row of that
  cell and slice bit for bit (%.17g and JSON both read back exactly; a
  missing value is nan in the CSV, null in the JSON): chaotic_fraction and
  its bounds, mle_mean and its interval, n_staude, n_staude_stable, n_ok,
  n_blowup, n_off_surface, energy_drift_max; its energy is the row's
  energy_absolute and energy_value its energy; and its onset is the row's
  onset_energy, onset_energy_lower, onset_status, peak_chaos_energy and
  peak_chaotic_fraction; the onset is "found", between the first two
  slices, so that h_c is the interpolation's and not a slice's energy;
- xr.open_dataset reads DIR/profile.nc; every per-energy variable is on
  the dimension energy alone, has units and long_name and the JSON's values
  bit for bit; the onset variables are scalars with the JSON's onset;
  inertia, mu, seed, panel and cell are global attributes of the run's;
- the CSV (--csv) has the JSON's values too, and nothing but the two files
  is left beside them (the writes were atomic).
Needs Debian's python3-xarray and python3-netcdf4 (/usr/bin/python3).
Exit 0 and one line "... ok", or 1 with the first problem.
"""
import csv
import json
import math
import os
import shutil
import subprocess
import sys

import numpy as np
import xarray as xr

CONFIG = """[grid]
nx = 3
ny = 2
x = [0.5, 1.5]
y = [0.5, 1.0]
[body]
mu = [[1.0, 0.0, 0.0], [0.0, 0.0, 2.0]]
[ensemble]
samples = 4
energy_relative = true
energy = [0.1, 1.5, 6.0]
[integration]
time = 20.0
[sweep]
tile = 2
"""
PANEL, I, J = 1, 2, 1
COLUMNS = ["chaotic_fraction", "chaotic_fraction_lower", "chaotic_fraction_upper", "mle_mean",
           "mle_mean_lower", "mle_mean_upper", "n_staude", "n_staude_stable", "n_ok", "n_blowup",
           "n_off_surface", "energy_drift_max"]
ONSET = {"energy": "onset_energy", "energy_lower": "onset_energy_lower",
         "peak_energy": "peak_chaos_energy", "peak_fraction": "peak_chaotic_fraction"}


class Problem(Exception):
    pass


def expect(condition, message):
    if not condition:
        raise Problem(message)


def same(a, b):
    """Equal bits, a JSON null being NaN."""
    a = math.nan if a is None else float(a)
    b = math.nan if b is None else float(b)
    return (math.isnan(a) and math.isnan(b)) or a == b


def check(atlas, directory):
    shutil.rmtree(directory, ignore_errors=True)
    os.makedirs(directory)
    config = os.path.join(directory, "energy.toml")
    with open(config, "w") as f:
        f.write(CONFIG)
    run_dir = os.path.join(directory, "run")
    subprocess.run([atlas, "run", config, "--out", run_dir, "--quiet", "--no-render"], check=True,
                   capture_output=True, text=True)
    with open(os.path.join(run_dir, "atlas.csv")) as f:
        rows = [r for r in csv.DictReader(f)
                if (int(r["panel"]), int(r["i"]), int(r["j"])) == (PANEL, I, J)]
    rows.sort(key=lambda r: int(r["energy_index"]))
    expect(len(rows) == 3, f"{len(rows)} rows of the cell in atlas.csv, not 3")
    row = rows[0]
    inertia = ",".join(repr(v) for v in (1.0, float(row["x"]), float(row["y"])))
    mu = ",".join(repr(float(row[f"mu_{k}"])) for k in (1, 2, 3))

    out = os.path.join(directory, "out")
    os.makedirs(out)
    nc_path, csv_path = os.path.join(out, "profile.nc"), os.path.join(out, "profile.csv")
    text = subprocess.run([atlas, "profile", "--config", config, "--inertia", inertia, "--mu", mu,
                           "--cell", f"{I},{J}", "--panel", str(PANEL), "--json", "--output",
                           nc_path, "--csv", csv_path],
                          check=True, capture_output=True, text=True).stdout
    profile = json.loads(text)

    # The run's rows, slice by slice.
    for k, r in enumerate(rows):
        expect(same(profile["energy"][k], r["energy_absolute"]),
               f"slice {k}: h {profile['energy'][k]} against the run's {r['energy_absolute']}")
        expect(same(profile["energy_value"][k], r["energy"]), f"slice {k}: energy_value")
        for name in COLUMNS:
            expect(same(profile[name][k], r[name]),
                   f"slice {k}: {name} {profile[name][k]} against the run's {r[name]}")
    onset = profile["onset"]
    for key, column in ONSET.items():
        expect(same(onset[key], rows[0][column]),
               f"onset {key} {onset[key]} against the run's {column} {rows[0][column]}")
    expect(onset["status"] == rows[0]["onset_status"],
           f"onset status {onset['status']} against the run's {rows[0]['onset_status']}")
    expect(onset["status"] == "found", f"onset {onset['status']}, not found between slices")
    # A check that could not fail on NaNs alone: the run's cell has ok samples.
    expect(all(int(r["n_ok"]) > 0 for r in rows), "the cell has a slice without ok samples")

    # The netCDF file, as xarray reads it.
    ds = xr.open_dataset(nc_path)
    expect(dict(ds.sizes) == {"energy": 3}, f"dimensions {dict(ds.sizes)}")
    expect(list(ds.energy.values) == profile["energy"], "the energy coordinate")
    for name in ["energy_value", *COLUMNS]:
        v = ds[name]
        expect(v.dims == ("energy",), f"{name}: dimensions {v.dims}")
        expect("units" in v.attrs and "long_name" in v.attrs, f"{name}: no units or long_name")
        values = v.values.astype(np.float64)
        for k in range(3):
            expect(same(values[k], profile[name][k]), f"{name}[{k}]: {values[k]} in the file, "
                   f"{profile[name][k]} in the JSON")
    for key, column in ONSET.items():
        expect(ds[column].dims == (), f"{column}: dimensions {ds[column].dims}")
        expect(same(float(ds[column].values), onset[key]), f"{column} in the file")
    meanings = ds.onset_status.attrs["flag_meanings"].split()
    codes = list(ds.onset_status.attrs["flag_values"])
    status = meanings[codes.index(int(ds.onset_status.values))]
    expect(status == onset["status"], f"onset_status {status} in the file")
    expect(list(ds.attrs["inertia"]) == [float(v) for v in inertia.split(",")], "inertia")
    expect(list(ds.attrs["mu"]) == [float(v) for v in mu.split(",")], "mu")
    expect(int(ds.attrs["panel"]) == PANEL and list(ds.attrs["cell"]) == [I, J], "the key")
    expect(int(ds.attrs["seed"]) == 1, f"seed {ds.attrs['seed']}")
    ds.close()

    # The CSV, and nothing else beside the outputs.
    with open(csv_path) as f:
        table = list(csv.DictReader(f))
    expect(len(table) == 3, f"{len(table)} CSV rows")
    for k, r in enumerate(table):
        for name in ["energy", *COLUMNS]:
            expect(same(r[name], profile[name][k]), f"CSV {name}[{k}]")
    left = sorted(os.listdir(out))
    expect(left == ["profile.csv", "profile.nc"], f"files left: {left}")
    return onset["status"]


def main():
    if len(sys.argv) != 3:
        print(__doc__.strip().splitlines()[2].strip(), file=sys.stderr)
        return 2
    try:
        status = check(sys.argv[1], sys.argv[2])
    except Problem as p:
        print(f"check_profile_output: {p}", file=sys.stderr)
        return 1
    print(f"check_profile_output: 3 slices and the onset ({status}) are the run's, and the "
          "netCDF and CSV the JSON's: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
