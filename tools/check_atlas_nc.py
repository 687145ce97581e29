#!/usr/bin/python3
"""Checks a result's atlas.nc the way a user reads it: with xarray.

  check_atlas_nc.py DIR           atlas.nc against atlas.csv, value by value
  check_atlas_nc.py --same A B    two results hold the same data

DIR mode opens DIR/atlas.nc with xr.open_dataset and DIR/atlas.csv with the
csv module and requires: the CSV has exactly the per-panel and per-cell
variables of the Dataset as columns (an opt-in layer, e.g. gali, in both or in
neither: its columns are there only when the config computed it, and an
absent one is not computed); every CSV column equals the Dataset's value at that
cell bit for bit (missing = NaN; regime by its flag_meanings word; status by
its flag_masks bits and counts); the coordinates x, y are the CSV's centres
and ds.sel(x=1.0) works where a centre is 1; every variable has long_name and
units or flag_meanings; the per-cell means, counts and spread are xarray's
reductions of the per-sample variables over the ok samples (to 1e-12
relative: numpy sums pairwise); the Wilson bounds of the fractions and the
standard errors of the means are their formulas (docs/indicators.md) on the
samples, to 1e-12 relative, and the bootstrap bounds are recomputed bit for
bit from the documented Philox stream (written here again from the
published constants). --same compares every variable and every
global attribute but the run's own (history, command_line, host, start_time,
end_time). Needs Debian's python3-xarray and python3-netcdf4 (run it with
/usr/bin/python3). Exit 0 and one line "... ok", or 1 with the first problem.
"""
import csv
import math
import re
import sys
import tomllib

import numpy as np
import xarray as xr

RUN_ATTRIBUTES = {"history", "command_line", "host", "start_time", "end_time"}


def reason_bit(reason):
    """The flag meaning of a CSV status reason: "blowup:1/4" -> "blowup",
    "balance:unmatched_starts=2" -> "balance_unmatched_starts"."""
    key = re.split("[=/]", reason)[0]
    key = re.sub(r":[0-9]+$", "", key)
    return key.replace(":", "_")
# The interval of each mean: a standard error, or (the indicator skewed) the
# bounds of a percentile bootstrap (docs/indicators.md, "Intervals").
STANDARD_ERRORS = {"rqa_det": "rqa_det", "rqa_lam": "rqa_lam", "rqa_rte": "rqa_rte",
                   "gali_alignment_time": "gali_alignment_time_mean"}
BOOTSTRAPS = {"mle": "mle_mean", "megno": "megno_mean", "fli": "fli_mean", "ofli": "ofli_mean"}
Z = 1.959963984540054  # the 0.975 normal quantile
RESAMPLES, LOWER_RANK, UPPER_RANK = 1999, 50, 1950
INDICATORS = {"mle": "mle_mean", "megno": "megno_mean", "fli": "fli_mean",
              "rqa_det": "rqa_det", "rqa_lam": "rqa_lam", "rqa_rte": "rqa_rte",
              "ofli": "ofli_mean"}  # ofli: an opt-in layer, checked where it is there


class Problem(Exception):
    pass


def philox4x32(counter, key):
    """Philox4x32-10 (Salmon et al., SC'11) of uint64 arrays holding 32-bit
    words: counter (c0, c1, c2, c3), key (k0, k1)."""
    mask = np.uint64(0xFFFFFFFF)
    c0, c1, c2, c3 = counter
    k0, k1 = key
    for _ in range(10):
        p0 = np.uint64(0xD2511F53) * c0
        p1 = np.uint64(0xCD9E8D57) * c2
        c0, c1, c2, c3 = ((p1 >> np.uint64(32)) ^ c1 ^ k0, p1 & mask,
                          (p0 >> np.uint64(32)) ^ c3 ^ k1, p0 & mask)
        k0, k1 = (k0 + np.uint64(0x9E3779B9)) & mask, (k1 + np.uint64(0xBB67AE85)) & mask
    return c0, c1, c2, c3


def bootstrap_indices(seed, panel, i, j, n):
    """The RESAMPLES x n indices of each cell's bootstrap stream: counter
    (i, j, 2^31 + panel, block), two 64-bit words per block, index
    floor(w n / 2^64). Arrays over cells; n may differ per cell (the first
    RESAMPLES n indices of each row are its own)."""
    u = np.uint64
    key = (np.full_like(i, seed & 0xFFFFFFFF), np.full_like(i, seed >> 32))
    words = []
    for block in range((RESAMPLES * int(n.max()) + 1) // 2):
        c0, c1, c2, c3 = philox4x32((i, j, u(0x80000000) + panel, np.full_like(i, block)), key)
        words += [(c0, c1), (c2, c3)]
    indices = np.empty((len(i), len(words)), dtype=np.uint64)
    for k, (high, low) in enumerate(words):
        # floor((high 2^32 + low) n / 2^64), exact in 64 bits for n < 2^32.
        indices[:, k] = (high * n + ((low * n) >> u(32))) >> u(32)
    return indices


def check_intervals(ds, ok):
    """The interval columns are their formulas on the ok samples."""
    config = tomllib.loads(ds.attrs["config_toml"])
    threshold = config["indicators"]["chaos_threshold"]
    n = ds.n_ok.values.astype(float)
    fractions = {"chaotic_fraction": (ds.sample_mle.where(ok) > threshold).sum("sample").values}
    if "gali_aligned_fraction" in ds and np.isfinite(ds.gali_aligned_fraction.values).any():
        fractions["gali_aligned_fraction"] = (
            (ds.sample_gali_aligned.where(ok) == 1).sum("sample").values)
    for name, k in fractions.items():
        present = np.isfinite(ds[name].values)
        # The count of the samples over n_ok: one correctly rounded division
        # of two integers here as in the engine, so the same bits.
        if not np.array_equal(ds[name].values[present], k[present] / n[present]):
            raise Problem(f"{name} is not the count of its ok samples over n_ok")
        centre = k + Z * Z / 2
        half = Z * np.sqrt(k * (n - k) / n + Z * Z / 4)
        for bound, want in (("lower", np.where(k == 0, 0.0, (centre - half) / (n + Z * Z))),
                            ("upper", np.where(k == n, 1.0, (centre + half) / (n + Z * Z)))):
            got = ds[f"{name}_{bound}"].values
            if not np.allclose(got[present], want[present], rtol=1e-12, atol=1e-15) or \
                    np.isfinite(got[~present]).any():
                raise Problem(f"{name}_{bound} is not the Wilson bound of {name}")
    for stem, mean in STANDARD_ERRORS.items():
        if f"sample_{stem}" not in ds or not np.isfinite(ds[mean].values).any():
            continue
        want = (ds[f"sample_{stem}"].where(ok).std("sample", ddof=1) / np.sqrt(ds.n_ok)).values
        if not np.allclose(ds[f"{mean}_se"].values, want, rtol=1e-12, atol=1e-15, equal_nan=True):
            raise Problem(f"{mean}_se is not the standard error of sample_{stem}")
    # The bootstrap, bit for bit: the cells with n_ok >= 2, 64 at a time
    # (a default atlas's 2400 cells of 1999 x 16 indices would take 600 MB).
    cells = np.nonzero(ds.n_ok.values >= 2)
    for start in range(0, len(cells[0]), 64):
        check_bootstraps(ds, config, *(c[start:start + 64] for c in cells))


def check_bootstraps(ds, config, panel, j, i):
    counts = ds.n_ok.values[panel, j, i].astype(np.uint64)
    indices = bootstrap_indices(int(config["ensemble"]["seed"]), panel.astype(np.uint64),
                                i.astype(np.uint64), j.astype(np.uint64), counts)
    status = ds.sample_status.values[panel, j, i]
    for stem, mean in BOOTSTRAPS.items():
        if f"sample_{stem}" not in ds:
            continue  # an opt-in layer not computed
        samples = ds[f"sample_{stem}"].values[panel, j, i]
        for c in range(len(panel)):
            values = samples[c][status[c] == 0]
            m = len(values)
            resampled = values[indices[c, :RESAMPLES * m].reshape(RESAMPLES, m).astype(np.intp)]
            sums = np.zeros(RESAMPLES)
            for k in range(m):  # summed in draw order, as the program does
                sums += resampled[:, k]
            means = np.sort(sums / m)
            for bound, rank in (("lower", LOWER_RANK), ("upper", UPPER_RANK)):
                got = float(ds[f"{mean}_{bound}"].values[panel[c], j[c], i[c]])
                if got != means[rank - 1]:
                    raise Problem(f"{mean}_{bound} at (panel {panel[c]}, i {i[c]}, j {j[c]}): "
                                  f"{got!r}, the bootstrap gives {means[rank - 1]!r}")


def same_number(a, b):
    return (math.isnan(a) and math.isnan(b)) or a == b


def csv_number(text):
    return float("nan") if text in ("nan", "-nan") else float(text)


def check_against_csv(directory):
    ds = xr.open_dataset(f"{directory}/atlas.nc")
    with open(f"{directory}/atlas.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    if "energy" not in ds.dims:
        return check_slice(ds, rows, directory, stacked=False)
    # An energy axis: each slice is an atlas of its own, its rows those of
    # its energy_index (in result order: panel, slice, j, i).
    energies = ds.sizes["energy"]
    if len(rows) != energies * ds.sizes["panel"] * ds.sizes["y"] * ds.sizes["x"]:
        raise Problem(f"{len(rows)} CSV rows, atlas.nc has {energies} slices of "
                      f"{ds.sizes['panel']} x {ds.sizes['y']} x {ds.sizes['x']} cells")
    for e in range(energies):
        part = [row for row in rows if int(row["energy_index"]) == e]
        sliced = ds.isel(energy=e)
        for p in range(ds.sizes["panel"]):
            for row in part[p * ds.sizes["x"] * ds.sizes["y"]:(p + 1) * ds.sizes["x"] * ds.sizes["y"]]:
                for name, value in (("energy", sliced.energy), ("energy_absolute",
                                                                 sliced.energy_absolute[p])):
                    if not same_number(csv_number(row[name]), float(value)):
                        raise Problem(f"slice {e}: {name} {row[name]} != atlas.nc {float(value)!r}")
        check_slice(sliced, part, f"{directory} slice {e}", stacked=True)
    return (f"{directory}/atlas.nc: {len(rows)} cells over {energies} energies x "
            f"{ds.sizes['sample']} samples equal atlas.csv; ok")


def check_slice(ds, rows, where_from, stacked):
    """One slice of a result (the whole result without an energy axis);
    `stacked`: its CSV columns include the slice's energy."""
    nx, ny, npanel = ds.sizes["x"], ds.sizes["y"], ds.sizes["panel"]
    if len(rows) != nx * ny * npanel:
        raise Problem(f"{len(rows)} CSV rows, atlas.nc has {npanel} x {ny} x {nx} cells")
    for name, var in ds.variables.items():
        if "long_name" not in var.attrs:
            raise Problem(f"variable {name} has no long_name")
        if "units" not in var.attrs and "flag_meanings" not in var.attrs:
            raise Problem(f"variable {name} has neither units nor flag_meanings")
    status_words = ds.status.attrs["flag_meanings"].split()
    status_masks = list(ds.status.attrs["flag_masks"])
    samples = ds.sizes["sample"]
    cell_vars = [n for n, v in ds.data_vars.items() if v.dims[:3] == ("panel", "y", "x")
                 and "sample" not in v.dims]
    # The CSV's columns are the Dataset's per-panel and per-cell variables,
    # components as name_1..name_3, and nothing else.
    in_nc = {"panel", "i", "j", "x", "y"} | ({"energy"} if stacked else set())
    for name, var in ds.data_vars.items():
        if "sample" in var.dims or name in in_nc:
            continue
        if "component" in var.dims:
            in_nc |= {f"{name}_{c + 1}" for c in range(ds.sizes["component"])}
        else:
            in_nc.add(name)
    in_csv = set(rows[0].keys()) if rows else set()
    if in_csv != in_nc:
        raise Problem(f"atlas.csv and atlas.nc hold other columns: only in the CSV "
                      f"{sorted(in_csv - in_nc)}, only in atlas.nc {sorted(in_nc - in_csv)}")
    arrays = {n: ds[n].values for n in cell_vars}
    x, y, mu = ds.x.values, ds.y.values, ds.mu.values
    for k, row in enumerate(rows):
        p, j, i = k // (nx * ny), k // nx % ny, k % nx
        where = f"atlas.csv row {k + 2} (panel {p}, i {i}, j {j})"
        if (int(row["panel"]), int(row["i"]), int(row["j"])) != (p, i, j):
            raise Problem(f"{where}: the CSV holds another cell")
        for name, value in (("x", x[i]), ("y", y[j]), ("mu_1", mu[p, 0]), ("mu_2", mu[p, 1]),
                            ("mu_3", mu[p, 2])):
            if not same_number(csv_number(row[name]), float(value)):
                raise Problem(f"{where}: {name} {row[name]} != atlas.nc {value!r}")
        for name in cell_vars:
            value = arrays[name][p, j, i]
            if "flag_values" in ds[name].attrs:  # a category (regime, onset_status): its word
                words = ds[name].attrs["flag_meanings"].split()
                codes = list(ds[name].attrs["flag_values"])
                word = "" if np.isnan(value) else words[codes.index(int(value))]
                if word != row[name]:
                    raise Problem(f"{where}: {name} {row[name]} != atlas.nc {word}")
                continue
            if name == "status":
                bits = {w for w, m in zip(status_words, status_masks) if int(value) & int(m)}
                reasons = [] if row["status"] == "ok" else row["status"].split(";")
                said = {reason_bit(r) for r in reasons}
                if bits != said or len(reasons) != len(bits):
                    raise Problem(f"{where}: status {row['status']} != atlas.nc bits {sorted(bits)}")
                continue
            columns = [name] if value.ndim == 0 else [f"{name}_{c + 1}" for c in range(value.size)]
            for c, column in enumerate(columns):
                v = float(value if value.ndim == 0 else value[c])
                if not same_number(csv_number(row[column]), v):
                    raise Problem(f"{where}: {column} {row[column]} != atlas.nc {v!r}")
    # The ensemble's per-cell columns are xarray's reductions of the samples.
    ok = ds.sample_status == 0
    count = ok.sum("sample")
    if not (count == ds.n_ok).all():
        raise Problem("n_ok is not the number of samples with sample_status = ok")
    for stem, mean in INDICATORS.items():
        if f"sample_{stem}" not in ds:
            continue  # an opt-in layer not computed
        values = ds[f"sample_{stem}"].where(ok)
        expected = {mean: values.mean("sample"), f"{stem}_std": values.std("sample"),
                    f"{stem}_q1": values.quantile(0.25, "sample"),
                    f"{stem}_median": values.quantile(0.5, "sample"),
                    f"{stem}_q3": values.quantile(0.75, "sample")}
        for name, reduction in expected.items():
            got = ds[name].values
            want = reduction.values
            if not np.allclose(got, want, rtol=1e-12, atol=1e-15, equal_nan=True):
                raise Problem(f"{name} is not xarray's reduction of sample_{stem} over the ok samples")
    check_intervals(ds, ok)
    if samples < 1:
        raise Problem("no sample dimension")
    for centre, axis in ((1.0, "x"), (0.5, "y")):
        if centre in ds[axis].values:
            ds.sel({axis: centre})  # must not raise
    return f"{where_from}/atlas.nc: {len(rows)} cells x {samples} samples equal atlas.csv; ok"


def check_same(a, b):
    da, db = xr.open_dataset(f"{a}/atlas.nc"), xr.open_dataset(f"{b}/atlas.nc")
    for ds in (da, db):
        for name in RUN_ATTRIBUTES:
            ds.attrs.pop(name, None)
    if not da.identical(db):
        for name in set(da.variables) | set(db.variables):
            if name not in da.variables or name not in db.variables or \
                    not da[name].identical(db[name]):
                raise Problem(f"{a}/atlas.nc and {b}/atlas.nc differ in {name}")
        raise Problem(f"{a}/atlas.nc and {b}/atlas.nc differ in their attributes")
    return f"{a}/atlas.nc and {b}/atlas.nc hold the same data; ok"


def main(argv):
    try:
        if len(argv) == 4 and argv[1] == "--same":
            print(check_same(argv[2], argv[3]))
        elif len(argv) == 2:
            print(check_against_csv(argv[1]))
        else:
            print(__doc__.strip().splitlines()[2:5][0], file=sys.stderr)
            return 2
    except (Problem, OSError, KeyError, ValueError) as e:
        print(f"check_atlas_nc: error: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
