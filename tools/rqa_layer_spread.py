#!/usr/bin/python3
"""How much a result's RQA layers vary over the physical cells of its grid.

  rqa_layer_spread.py DIR [DIR ...]

For each result DIR (its atlas.csv) and each of rqa_det, rqa_lam, rqa_rte,
over the cells with physical = 1 and a finite value: the range, the 5th,
50th and 95th percentiles, the share of the colour scale (the data's range,
as the figure draws it) that the middle 90 % of the cells span — near 0 is
one flat colour — Spearman's rank correlation with mle_mean, and the medians
over the cells whose samples are all regular (chaotic_fraction = 0) and all
chaotic (= 1). Prints one Markdown table per DIR (docs/rqa-study.md).
Needs Debian's python3-numpy (run it with /usr/bin/python3).
"""
import csv
import sys

import numpy as np

LAYERS = ("rqa_det", "rqa_lam", "rqa_rte")


def ranks(values):
    order = np.argsort(values, kind="mergesort")
    result = np.empty(len(values))
    result[order] = np.arange(len(values))
    return result


def main(directories):
    for directory in directories:
        with open(f"{directory}/atlas.csv", newline="") as f:
            rows = list(csv.DictReader(f))
        column = {name: np.array([float(r[name]) for r in rows])
                  for name in ("physical", "mle_mean", "chaotic_fraction") + LAYERS}
        physical = column["physical"] == 1
        print(f"{directory}: {int(physical.sum())} physical cells of {len(rows)}\n")
        print("| layer | min | p5 | median | p95 | max | middle 90 % of the scale | "
              "Spearman with mle_mean | median, regular cells | median, chaotic cells |")
        print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
        for name in LAYERS:
            ok = physical & np.isfinite(column[name]) & np.isfinite(column["mle_mean"])
            v = column[name][ok]
            p5, p50, p95 = np.percentile(v, [5, 50, 95])
            share = (p95 - p5) / (v.max() - v.min()) if v.max() > v.min() else 0.0
            rho = np.corrcoef(ranks(v), ranks(column["mle_mean"][ok]))[0, 1]
            fraction = column["chaotic_fraction"][ok]
            regular, chaotic = v[fraction == 0], v[fraction == 1]
            print(f"| {name} | {v.min():.3f} | {p5:.3f} | {p50:.3f} | {p95:.3f} | {v.max():.3f} | "
                  f"{100 * share:.0f} % | {rho:+.2f} | {np.median(regular):.3f} ({len(regular)}) | "
                  f"{np.median(chaotic):.3f} ({len(chaotic)}) |")
        print()


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit("usage: rqa_layer_spread.py DIR [DIR ...]")
    main(sys.argv[1:])
