#!/usr/bin/env bash
# What an MPI rank costs before and after its cells: `atlas run` on 2 ranks
# x 1 thread against 1 rank x 2 threads, on a few grid sizes, CPU (user +
# sys of the launcher and everything it started) and wall, the median of
# REPEATS runs each. Two runs without cells split the fixed part off:
# `atlas run --resume` of a finished result (MPI_Init, the world, the
# config, MPI_Finalize; no tile) and `atlas --version` (the launcher
# alone: mpirun starts 2 processes that never call MPI_Init).
#   bench/mpi_startup.sh [build/bin/atlas]   (REPEATS=3, GRIDS="4x4 10x10 30x40")
set -euo pipefail
ATLAS=${1:-build/bin/atlas}
REPEATS=${REPEATS:-3}
read -r -a GRIDS <<<"${GRIDS:-4x4 10x10 30x40}"
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
MPIRUN=(mpirun --oversubscribe -np 2)

# One line "wall cpu" in seconds for the command (its output discarded).
measure() {
  /usr/bin/time -f '%e %U %S' -o "$OUT/time" "$@" >/dev/null 2>&1
  awk '{ printf "%.3f %.3f\n", $1, $2 + $3 }' "$OUT/time"
}

# The medians of REPEATS measurements: "wall cpu".
median_of() {
  local k
  for ((k = 0; k < REPEATS; ++k)); do measure "$@"; done >"$OUT/runs"
  local wall cpu
  wall=$(cut -d' ' -f1 "$OUT/runs" | sort -g | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }')
  cpu=$(cut -d' ' -f2 "$OUT/runs" | sort -g | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }')
  echo "$wall $cpu"
}

row() {  # label, threads' "wall cpu", ranks' "wall cpu"
  read -r tw tc <<<"$2"
  read -r rw rc <<<"$3"
  printf '| %s | %.2f | %.2f | %.2f | %.2f | %+.2f | %+.2f |\n' "$1" "$tw" "$tc" "$rw" "$rc" \
    "$(echo "$rw - $tw" | bc -l)" "$(echo "$rc - $tc" | bc -l)"
}

echo "date $(date -u +%Y-%m-%dT%H:%MZ); $(nproc) cores, $(lscpu | sed -n 's/^Model name: *//p');" \
  "load before $(cut -d' ' -f1-3 /proc/loadavg); $("${MPIRUN[@]}" --version 2>&1 | head -1 || true)"
echo "| run | 2 threads wall s | CPU s | 2 ranks x 1 thread wall s | CPU s | ranks - threads wall | CPU |"
echo "|---|---:|---:|---:|---:|---:|---:|"
row "launcher only (\`atlas --version\`)" "$(median_of "$ATLAS" --version)" \
  "$(median_of "${MPIRUN[@]}" "$ATLAS" --version)"
for grid in "${GRIDS[@]}"; do
  nx=${grid%x*} ny=${grid#*x}
  sets=(--set grid.nx="$nx" --set grid.ny="$ny")
  threads=$(median_of "$ATLAS" run --out "$OUT/t$grid" --force --threads 2 --quiet --no-render \
    "${sets[@]}")
  ranks=$(median_of "${MPIRUN[@]}" "$ATLAS" run --out "$OUT/r$grid" --force --threads 1 --quiet \
    --no-render "${sets[@]}")
  cmp "$OUT/t$grid/atlas.csv" "$OUT/r$grid/atlas.csv"
  if [[ $grid == "${GRIDS[0]}" ]]; then  # no cells: a finished result resumed
    row "start-up only (\`run --resume\` of a finished result)" \
      "$(median_of "$ATLAS" run --resume --out "$OUT/t$grid" --threads 2 --quiet --no-render)" \
      "$(median_of "${MPIRUN[@]}" "$ATLAS" run --resume --out "$OUT/r$grid" --threads 1 --quiet \
        --no-render)"
  fi
  row "$nx x $ny x 2 panels" "$threads" "$ranks"
done
echo "load after $(cut -d' ' -f1-3 /proc/loadavg)"
