#!/usr/bin/python3
"""Checks `atlas section --output FILE.nc` the way a user reads it: with xarray.

  check_section_output.py ATLAS DIR

Runs one section of a generic body (4 orbits on the leaf <I omega, gamma> =
0.2, T = 120) with ATLAS into DIR, writing section.nc, section.csv and the
JSON, and requires:
- xr.open_dataset reads section.nc; its dimensions are crossing, orbit and
  component; every variable has units and long_name; the body, mu, energy,
  area, plane normal and offset, integrator, dt and T are global attributes
  with the values of the run;
- the crossing variables hold the CSV's columns bit for bit (%.17g reads
  back exactly): sample, crossing (crossing_number), t, omega, gamma, and the
  orbit's mle, fli, megno, read through the crossing's sample;
- crossing_count is the CF ragged array's count (sample_dimension crossing)
  and matches the rows of each orbit in order;
- per orbit, the initial state, final state, mle, fli and megno are the
  JSON's, and are what `atlas orbit` gives alone from that initial state
  (same integrator, dt, T), bit for bit; its area is 0.2 to round-off;
- nothing but the three outputs is left in DIR (the write was atomic).
Needs Debian's python3-xarray and python3-netcdf4 (/usr/bin/python3).
Exit 0 and one line "... ok", or 1 with the first problem.
"""
import csv
import json
import os
import subprocess
import sys

import numpy as np
import xarray as xr

BODY = ["--inertia", "1,1.6,2.3", "--mu", "0.3,0.2,0.9"]
RUN = ["--energy", "0.5", "--samples", "4", "--time", "120", "--dt", "0.01",
       "--integrator", "lie_poisson4", "--indicators", "mle,fli,megno"]
AREA = 0.2


class Problem(Exception):
    pass


def expect(condition, message):
    if not condition:
        raise Problem(message)


def digits(values):
    return ",".join(repr(float(v)) for v in values)


def check(atlas, directory):
    os.makedirs(directory, exist_ok=True)
    for name in os.listdir(directory):
        os.remove(os.path.join(directory, name))
    nc_path = os.path.join(directory, "section.nc")
    csv_path = os.path.join(directory, "section.csv")
    out = subprocess.run([atlas, "section", *BODY, *RUN, "--area", str(AREA), "--output", nc_path,
                          "--csv", csv_path, "--json"], check=True, capture_output=True, text=True)
    report = json.loads(out.stdout)
    expect(sorted(os.listdir(directory)) == ["section.csv", "section.nc"],
           f"left in {directory}: {sorted(os.listdir(directory))}")

    ds = xr.open_dataset(nc_path)
    expect(set(ds.sizes) == {"crossing", "orbit", "component"}, f"dimensions {dict(ds.sizes)}")
    for name, var in ds.variables.items():
        for key in ("units", "long_name"):
            expect(key in var.attrs, f"{name} has no {key}")
    a = ds.attrs
    expect(list(a["inertia"]) == [1, 1.6, 2.3] and list(a["mu"]) == [0.3, 0.2, 0.9],
           f"body {a['inertia']}, {a['mu']}")
    expect(a["energy"] == 0.5 and a["area"] == AREA, f"energy {a['energy']}, area {a['area']}")
    expect(list(a["plane_normal"]) == [0, 0, 0, 0, 0, 1] and a["plane_offset"] == 0,
           f"plane {a['plane_normal']} {a['plane_offset']}")
    expect(a["plane_direction"] == "increasing", a["plane_direction"])
    expect(a["integrator"] == "lie_poisson4" and a["dt"] == 0.01 and a["time"] == 120,
           f"integrator {a['integrator']} dt {a['dt']} T {a['time']}")
    expect(a["regime"] == "generic", a["regime"])

    with open(csv_path, newline="") as f:
        rows = list(csv.reader(f))
    header, values = rows[0], np.array([[float(v) for v in r] for r in rows[1:]])
    col = {name: values[:, k] for k, name in enumerate(header)}
    n = ds.sizes["crossing"]
    expect(n == len(values) == report["crossings"] and n > 20,
           f"{n} crossings in the file, {len(values)} CSV rows, {report['crossings']} reported")
    expect(np.array_equal(ds.sample.values, col["sample"]), "sample differs from the CSV")
    expect(np.array_equal(ds.crossing_number.values, col["crossing"]), "crossing differs")
    expect(np.array_equal(ds.t.values, col["t"]), "t differs from the CSV")
    for k in range(3):
        expect(np.array_equal(ds.omega.values[:, k], col[f"omega_{k + 1}"]), f"omega_{k + 1}")
        expect(np.array_equal(ds.gamma.values[:, k], col[f"gamma_{k + 1}"]), f"gamma_{k + 1}")
    for name in ("mle", "fli", "megno"):
        per_crossing = ds[name].sel(orbit=ds.sample).values
        expect(np.array_equal(per_crossing, col[name]), f"{name} per crossing differs from CSV")
    # Γ3 = 0 at every crossing, to round-off (Hénon's step lands on the plane).
    expect(np.max(np.abs(ds.gamma.values[:, 2])) < 1e-15, "a crossing off the plane Γ3 = 0")

    counts = ds.crossing_count
    expect(counts.attrs.get("sample_dimension") == "crossing", "crossing_count is no CF count")
    expect(int(counts.sum()) == n, "crossing_count does not sum to the crossings")
    start = 0
    for k, c in enumerate(counts.values):
        expect(np.all(ds.sample.values[start:start + c] == ds.orbit.values[k]),
               f"the crossings of orbit {k} are not rows {start}..{start + c - 1}")
        expect(np.array_equal(ds.crossing_number.values[start:start + c], np.arange(c)),
               f"orbit {k}'s crossing numbers")
        start += c

    for k, orbit in enumerate(report["orbits"]):
        x0 = orbit["initial_state"]
        expect(list(ds.omega_0.values[k]) == x0["omega"], f"orbit {k} omega_0")
        expect(list(ds.gamma_0.values[k]) == x0["gamma"], f"orbit {k} gamma_0")
        expect(list(ds.omega_final.values[k]) == orbit["final_state"]["omega"], f"{k} omega(T)")
        for name in ("mle", "fli", "megno"):
            expect(float(ds[name].values[k]) == orbit[name], f"orbit {k} {name}")
        expect(abs(float(ds.area.values[k]) - AREA) < 1e-15, f"orbit {k} area {ds.area.values[k]}")
        expect(abs(float(ds.energy.values[k]) - 0.5) < 1e-15, f"orbit {k} energy")
        alone = json.loads(subprocess.run(
            [atlas, "orbit", *BODY, "--omega", digits(x0["omega"]), "--gamma", digits(x0["gamma"]),
             "--time", "120", "--dt", "0.01", "--integrator", "lie_poisson4",
             "--indicators", "mle,fli,megno", "--json"],
            check=True, capture_output=True, text=True).stdout)
        for name in ("mle", "fli", "megno"):
            expect(alone[name] == float(ds[name].values[k]),
                   f"orbit {k}: atlas orbit's {name} {alone[name]!r}, the file's "
                   f"{float(ds[name].values[k])!r}")
        expect(alone["final_state"]["gamma"] == list(ds.gamma_final.values[k]), f"{k} gamma(T)")
    ds.close()
    return n


def main():
    if len(sys.argv) != 3:
        print(__doc__.strip().splitlines()[2].strip(), file=sys.stderr)
        return 2
    try:
        n = check(sys.argv[1], sys.argv[2])
    except Problem as p:
        print(f"check_section_output: {p}", file=sys.stderr)
        return 1
    print(f"check_section_output: {n} crossings of 4 orbits match the CSV and atlas orbit: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
