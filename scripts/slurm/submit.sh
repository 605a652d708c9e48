#!/usr/bin/env bash
# Runs a campaign on a Slurm cluster as a job array of shards, then merges and reports.
#   scripts/slurm/submit.sh SCENARIO.yaml --shards N --out DIR [--testbed EXE] [--wait] [-- SBATCH_ARGS...]
# Task i of the array runs `testbed run SCENARIO --shard i/N --db DIR/shard_i.sqlite`; a job that
# depends on the whole array (afterok) runs `testbed merge DIR/shard_*.sqlite --db DIR/results.sqlite`
# and `testbed report --db DIR/results.sqlite --out DIR/report`. A failed or preempted task is
# resubmitted by running this script again: each shard resumes its own database.
# Prints the two job ids; with --wait, waits for the merge job and exits with its status.
# DIR must be on a file system every node sees. Needs sbatch (and SLURM_CONF where clients need it).
set -euo pipefail

usage() { sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }

scenario="" shards="" out="" exe="" wait=0
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --shards) shards="${2:-}"; shift 2 ;;
    --out) out="${2:-}"; shift 2 ;;
    --testbed) exe="${2:-}"; shift 2 ;;
    --wait) wait=1; shift ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) usage ;;
    -*) echo "submit.sh: unknown option $1" >&2; usage ;;
    *) [ -z "$scenario" ] || { echo "submit.sh: one scenario per submission" >&2; exit 2; }; scenario="$1"; shift ;;
  esac
done
[ -n "$scenario" ] && [ -n "$shards" ] && [ -n "$out" ] || usage
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || { echo "submit.sh: --shards: expected a positive integer, got '$shards'" >&2; exit 2; }
[ -f "$scenario" ] || { echo "submit.sh: $scenario: no such scenario file" >&2; exit 2; }
if [ -z "$exe" ]; then exe="$(cd "$(dirname "$0")/../.." && pwd)/build/bin/testbed"; fi
[ -x "$exe" ] || { echo "submit.sh: $exe: testbed executable not found (build first, or --testbed)" >&2; exit 2; }
command -v sbatch > /dev/null || { echo "submit.sh: sbatch not found" >&2; exit 2; }

scenario="$(cd "$(dirname "$scenario")" && pwd)/$(basename "$scenario")"
mkdir -p "$out"
out="$(cd "$out" && pwd)"
mkdir -p "$out/logs"
# Validate before queueing anything: a bad file fails here, not in N tasks.
"$exe" validate "$scenario" > /dev/null

q() { printf '%q' "$1"; }
array_id=$(sbatch --parsable "${extra[@]}" --job-name=tb-shards --array=0-$((shards - 1)) \
  --output="$out/logs/shard_%a.log" \
  --wrap="$(q "$exe") run $(q "$scenario") --shard \${SLURM_ARRAY_TASK_ID}/$shards --db $(q "$out")/shard_\${SLURM_ARRAY_TASK_ID}.sqlite --no-report -q")
array_id="${array_id%%;*}"
merge_cmd="$(q "$exe") merge"
for ((i = 0; i < shards; i++)); do merge_cmd+=" $(q "$out/shard_$i.sqlite")"; done
merge_cmd+=" --db $(q "$out/results.sqlite") && $(q "$exe") report --db $(q "$out/results.sqlite") --out $(q "$out/report")"
wait_flag=()
[ "$wait" -eq 1 ] && wait_flag=(--wait)
echo "submitted shards: job array $array_id (0-$((shards - 1)))"
set +e
merge_id=$(sbatch --parsable "${extra[@]}" "${wait_flag[@]}" --job-name=tb-merge --dependency=afterok:"$array_id" \
  --kill-on-invalid-dep=yes --output="$out/logs/merge.log" --wrap="$merge_cmd")
rc=$?
set -e
echo "submitted merge + report: job ${merge_id%%;*} -> $out/report"
exit $rc
