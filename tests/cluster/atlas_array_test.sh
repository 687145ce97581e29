#!/usr/bin/env bash
# Runs data/atlas-array.slurm as Slurm would, without Slurm: the SLURM_*
# variables of an array task set, `srun` and `scontrol` stubbed on PATH (srun
# runs its command, scontrol records what it was asked). Checks
#   1. the #SBATCH lines a cluster needs (a log path that exists before the
#      job starts, B:TERM, --requeue, --open-mode=append);
#   2. a 3-task array, merged, gives the bytes of one plain run;
#   3. a rerun of one shard (--array=2: SLURM_ARRAY_TASK_COUNT=1) is still
#      shard 2/3, and the merge gives the same bytes;
#   4. SIGTERM to the batch shell (what --signal=B:TERM sends) reaches atlas,
#      which exits 75, and the script requeues its own job; the requeued run
#      (SLURM_RESTART_COUNT=1) resumes and the merge gives the same bytes;
#   5. an array larger than SHARDS, or a task outside it, is refused.
#
#   tests/cluster/atlas_array_test.sh build/bin/atlas .
set -euo pipefail
ATLAS=$(realpath "$1")
SOURCE=$(realpath "$2")
SCRIPT=$SOURCE/data/atlas-array.slurm
WORK=$(mktemp -d "${TMPDIR:-/tmp}/atlas-array-test.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
checks=0
fail() { echo "FAIL: $*" >&2; exit 1; }
pass() { checks=$((checks + 1)); }

# 1. The directives.
grep -q '^#SBATCH --signal=B:TERM@' "$SCRIPT" || fail "--signal must be B:TERM (the batch shell forwards it)"
grep -q '^#SBATCH --requeue' "$SCRIPT" || fail "--requeue missing"
grep -q '^#SBATCH --open-mode=append' "$SCRIPT" || fail "--open-mode=append missing"
output=$(sed -n 's/^#SBATCH --output=//p' "$SCRIPT")
[[ -n "$output" && "$output" != */* ]] ||
  fail "--output=$output: Slurm opens it before the job runs; its directory must exist (use the submit dir)"
grep -q '^exec ' "$SCRIPT" && fail "atlas must not be exec'd: the shell requeues after it"
pass

# The stubs. srun runs its command (Slurm's own srun would launch it as a job
# step); scontrol records its arguments.
mkdir -p "$WORK/bin" "$WORK/submit/data"
cat >"$WORK/bin/srun" <<'EOF'
#!/bin/bash
exec "$@"
EOF
cat >"$WORK/bin/scontrol" <<EOF
#!/bin/bash
echo "\$*" >>"$WORK/scontrol.log"
EOF
chmod +x "$WORK/bin/srun" "$WORK/bin/scontrol"

# A small sweep in the submit directory: 1 panel of 4 x 12 cells in tiles of
# 2 = 12 tiles, 4 per shard; orbits long enough (T = 1500: 0.3 s per tile on
# the 2-core development machine, 0.1 s at T = 600 once the batched kernel
# came) that a signal sent when a shard's first tile appears lands while the
# other three, about a second, are still to be computed: the poll below
# takes 0.1 s, and a loaded machine delays the signal further.
cat >"$WORK/submit/data/small.toml" <<'EOF'
[grid]
nx = 4
ny = 12
[body]
mu = [[1.0, 0.0, 0.0]]
[ensemble]
samples = 2
[integration]
time = 1500.0
[layers]
balance = false
[sweep]
tile = 2
EOF

# Runs array task K of an array MIN..MAX as Slurm would start it, from
# another directory (Slurm starts in the submit directory; the script must cd
# there itself when started elsewhere).
task() {
  local k=$1 min=$2 max=$3 restart=${4:-0}
  (cd / && env PATH="$WORK/bin:$PATH" SLURM_SUBMIT_DIR="$WORK/submit" SLURM_JOB_ID=$((1000 + k)) \
    SLURM_ARRAY_JOB_ID=1000 SLURM_ARRAY_TASK_ID="$k" SLURM_ARRAY_TASK_MIN="$min" \
    SLURM_ARRAY_TASK_MAX="$max" SLURM_ARRAY_TASK_COUNT=$((max - min + 1)) \
    SLURM_CPUS_PER_TASK=1 SLURM_RESTART_COUNT="$restart" \
    CONFIG=data/small.toml SHARDS=3 OUT=out/shards ATLAS="$ATLAS" \
    bash "$SCRIPT")
}

merge_and_compare() {
  rm -rf "$WORK/submit/out/merged"
  "$ATLAS" merge "$WORK"/submit/out/shards/{1,2,3} --out "$WORK/submit/out/merged" --no-render \
    2>>"$WORK/merge.log" || fail "merge failed: $(tail -1 "$WORK/merge.log")"
  cmp "$WORK/submit/out/merged/atlas.csv" "$WORK/reference/atlas.csv" || fail "$1: merged bytes differ"
}

"$ATLAS" run "$WORK/submit/data/small.toml" --out "$WORK/reference" --quiet --no-render --threads 1

# 2. The whole array.
for k in 1 2 3; do
  task "$k" 1 3 2>>"$WORK/tasks.log" || fail "task $k of 1-3 failed: $(tail -2 "$WORK/tasks.log")"
done
[[ -f "$WORK/submit/out/shards/2/shard.json" ]] || fail "no shard 2"
grep -q '"count": 3' "$WORK/submit/out/shards/2/shard.json" || fail "shard 2 is not of 3"
[[ ! -e "$WORK/scontrol.log" ]] || fail "a finished task requeued: $(cat "$WORK/scontrol.log")"
merge_and_compare "the array"
pass

# 3. A rerun of shard 2 alone: the array is 2-2, its count 1; still 2/3.
rm -rf "$WORK/submit/out/shards/2"
task 2 2 2 2>>"$WORK/tasks.log" || fail "the rerun of task 2 failed: $(tail -2 "$WORK/tasks.log")"
grep -q '"index": 2' "$WORK/submit/out/shards/2/shard.json" || fail "the rerun is not shard 2"
grep -q '"count": 3' "$WORK/submit/out/shards/2/shard.json" || fail "the rerun is not of 3 shards"
merge_and_compare "the single-shard rerun"
pass

# 4. SIGTERM to the batch shell mid-run: atlas exits 75, the job requeues
#    itself, and the requeued run resumes to the same bytes.
rm -rf "$WORK/submit/out/shards/3"
task 3 1 3 0 2>"$WORK/stopped.log" &
shell=$!
for _ in $(seq 600); do  # until the first tile is on disk (at most 60 s)
  compgen -G "$WORK/submit/out/shards/3/tiles/tile-*" >/dev/null && break
  sleep 0.1
done
# B: signals the batch shell only: the bash running the script (the
# subshell, or its child if the subshell forked instead of exec'ing).
batch=$shell
for stat in /proc/[0-9]*/stat; do
  read -r pid comm _ ppid _ <"$stat" 2>/dev/null || continue
  [[ "$ppid" == "$shell" && "$comm" == "(bash)" ]] && batch=$pid
done
kill -TERM "$batch"
status=0
wait "$shell" || status=$?
((status == 75)) || fail "the stopped task exited $status, not 75: $(cat "$WORK/stopped.log")"
grep -qx "requeue 1003" "$WORK/scontrol.log" || fail "no 'scontrol requeue 1003': $(cat "$WORK/scontrol.log" 2>/dev/null)"
[[ ! -e "$WORK/submit/out/shards/3/shard.json" ]] || fail "the stopped shard finished anyway"
task 3 1 3 1 2>>"$WORK/tasks.log" || fail "the requeued task failed: $(tail -2 "$WORK/tasks.log")"
[[ $(wc -l <"$WORK/scontrol.log") -eq 1 ]] || fail "the finished requeued run requeued again"
merge_and_compare "the requeued shard"
pass

# 5. Array and SHARDS that disagree.
status=0
task 4 1 4 2>/dev/null || status=$?
((status == 2)) || fail "an array of 4 with SHARDS=3 ran (exit $status)"
status=0
task 2 1 5 2>/dev/null || status=$?
((status == 2)) || fail "an array up to 5 with SHARDS=3 ran (exit $status)"
pass

echo "atlas-array.slurm: $checks checks passed"
