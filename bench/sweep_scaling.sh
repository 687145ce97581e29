#!/usr/bin/env bash
# Scaling of the sweep through the binary: wall time of the default atlas on
# 1 and 2 threads and on 2 MPI ranks × 1 thread, and peak memory (max RSS)
# as the grid grows (tiles are streamed: memory must stay flat).
#   bench/sweep_scaling.sh [build/bin/atlas]
set -euo pipefail
ATLAS=${1:-build/bin/atlas}
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

wall() {  # prints elapsed seconds of the command
  local start end
  start=$(date +%s.%N)
  "$@" >/dev/null 2>&1
  end=$(date +%s.%N)
  echo "$end - $start" | bc -l
}

echo "machine: $(nproc) cores, $(lscpu | sed -n 's/^Model name: *//p'), load $(cut -d' ' -f1-3 /proc/loadavg)"
SETS=(${SWEEP_SETS:-})
t1=$(wall "$ATLAS" run --out "$OUT/t1" --threads 1 --quiet --no-render "${SETS[@]}")
t2=$(wall "$ATLAS" run --out "$OUT/t2" --threads 2 --quiet --no-render "${SETS[@]}")
r2=$(wall mpirun --oversubscribe -np 2 "$ATLAS" run --out "$OUT/r2" --threads 1 --quiet --no-render "${SETS[@]}")
cmp "$OUT/t1/atlas.csv" "$OUT/t2/atlas.csv"
cmp "$OUT/t1/atlas.csv" "$OUT/r2/atlas.csv"
printf 'default atlas: 1 thread %.1f s, 2 threads %.1f s (%.2fx), 2 ranks %.1f s (%.2fx)\n' \
  "$t1" "$t2" "$(echo "$t1 / $t2" | bc -l)" "$r2" "$(echo "$t1 / $r2" | bc -l)"

for n in 8 16 32 64; do
  rss=$(/usr/bin/time -f '%M' "$ATLAS" run --out "$OUT/m$n" --quiet --no-render \
        --set grid.nx=$n --set grid.ny=$n --set ensemble.samples=1 --set integration.time=10 \
        --set layers.balance=false 2>&1 >/dev/null | tail -1)
  echo "grid ${n}x${n} (2 panels): max RSS ${rss} kB"
done
