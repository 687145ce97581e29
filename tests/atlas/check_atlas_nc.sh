#!/usr/bin/env bash
# A small sweep (2 panels x 3 x 3 cells, 3 samples, every layer, x = 1 and y = 0.5 on
# centres) on 1 and on 2 threads: xarray must read each atlas.nc with the
# values of its atlas.csv, the two must hold the same data, and the ensemble
# statistics must be xarray's own reductions of the per-sample values.
set -euo pipefail
out=$1
rm -rf "$out"
sets=(--set 'grid.x=[0.25,1.75]' --set grid.nx=3 --set 'grid.y=[0.25,0.75]' --set grid.ny=3
      --set ensemble.samples=3 --set integration.time=30 --set sweep.tile=2 --quiet --no-render)
"$ATLAS" run --out "$out/one" --threads 1 "${sets[@]}"
"$ATLAS" run --out "$out/two" --threads 2 "${sets[@]}"
here=$(dirname "$0")
"$PYTHON" "$here/../../tools/check_atlas_nc.py" "$out/one"
"$PYTHON" "$here/../../tools/check_atlas_nc.py" --same "$out/one" "$out/two"
rm -rf "$out"
