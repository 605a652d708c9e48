#!/usr/bin/env bash
# Scale-out benchmark on a single-node Slurm cluster started here (scripts/slurm/local_cluster.sh);
# docs/scale_out.md explains the figures. Three measurements, each against its reference in the same run:
#   1. speed-up: one campaign (scenarios/bench_cup.yaml cut to --trials) as --shards array tasks via
#      submit.sh (shards + merge + report, until the merge job leaves the queue), against one process (`testbed run`, report
#      included) with --workers 1 and with --workers $(nproc); best of --repeat;
#   2. Slurm's scheduling overhead per shard: arrays of K no-op tasks (K = 1 and --shards*2), wall
#      time from sbatch until the array has left the queue; the slope is the cost of one more shard;
#   3. merge time per 10^5 trials: 4 shard databases of a 100000-trial campaign, each holding one
#      real trial copied to every trial index of its shard (sqlite3), merged by `testbed merge`;
#      then the same merge again (idempotent: nothing written).
# Prints Markdown with the load average before and after. Needs root, slurm-wlm and sqlite3.
# Usage: scripts/slurm/bench.sh [--trials 16] [--shards 4] [--repeat 2] [--testbed EXE] [--keep DIR]
set -euo pipefail
src="$(cd "$(dirname "$0")/../.." && pwd)"
trials=16 shards=4 repeat=2 exe="$src/build/bin/testbed" keep=""
while [ $# -gt 0 ]; do
  case "$1" in
    --trials) trials="$2"; shift 2 ;;
    --shards) shards="$2"; shift 2 ;;
    --repeat) repeat="$2"; shift 2 ;;
    --testbed) exe="$2"; shift 2 ;;
    --keep) keep="$2"; shift 2 ;;
    *) sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2 ;;
  esac
done
[ -x "$exe" ] || { echo "bench.sh: $exe not found (build first)" >&2; exit 2; }
for t in slurmctld slurmd sbatch sqlite3; do command -v "$t" > /dev/null || { echo "bench.sh: $t missing (scripts/setup.sh)" >&2; exit 2; }; done
dir="${keep:-$(mktemp -d)}"
mkdir -p "$dir"
. "$src/scripts/slurm/local_cluster.sh"
cleanup() { tb_slurm_stop; [ -n "$keep" ] || rm -rf "$dir"; }
trap cleanup EXIT
now() { date +%s.%N; }
secs() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", b - a }'; }
min() { printf '%s\n' "$@" | sort -g | head -n 1; }
load() { cut -d' ' -f1-3 /proc/loadavg; }
# Polls (every 0.1 s) until the job, or every task of the array, has left the queue: finer than
# `sbatch --wait`, whose poll interval grows to several seconds.
wait_job() {
  local id="${1%%;*}"
  [ -n "$id" ] || { echo "bench.sh: no job id" >&2; exit 1; }
  while [ -n "$(squeue -h -j "$id" 2> /dev/null)" ]; do sleep 0.1; done
}

# The benchmark scenario, cut to $trials layouts, scene path made absolute.
scen="$dir/bench.yaml"
sed -e "s|^scene: .*|scene: $src/models/scenes/cup.xml|" -e "s|^layouts: .*|layouts: $trials|" \
  "$src/scenarios/bench_cup.yaml" > "$scen"
"$exe" validate "$scen" > /dev/null

load_before=$(load)
tb_slurm_start "$dir/cluster"

# 1. Speed-up.
one=() par=() sl=()
for r in $(seq 1 "$repeat"); do
  rm -rf "$dir/single" "$dir/out"
  t0=$(now); "$exe" run "$scen" --db "$dir/single/a.sqlite" --report "$dir/single/rep1" -q --workers 1; t1=$(now)
  one+=("$(secs "$t0" "$t1")")
  t0=$(now); "$exe" run "$scen" --db "$dir/single/b.sqlite" --report "$dir/single/repN" -q --workers "$(nproc)"; t1=$(now)
  par+=("$(secs "$t0" "$t1")")
  t0=$(now)
  merge_id=$("$src/scripts/slurm/submit.sh" "$scen" --shards "$shards" --out "$dir/out" --testbed "$exe" \
    | sed -n 's/^submitted merge + report: job \([0-9]*\).*/\1/p')
  wait_job "$merge_id"
  t1=$(now)
  sl+=("$(secs "$t0" "$t1")")
  for f in "$dir/single/rep1"/*.csv; do  # the sharded run must give the same tables
    cmp -s "$f" "$dir/out/report/$(basename "$f")" \
      || { echo "bench.sh: $(basename "$f") of the Slurm run differs from the single process's" >&2; exit 1; }
  done
done
t_one=$(min "${one[@]}") t_par=$(min "${par[@]}") t_sl=$(min "${sl[@]}")

# 2. Scheduling overhead per shard: no-op arrays.
noop() {
  local k=$1 t0 t1
  t0=$(now)
  wait_job "$(sbatch --parsable --array=0-$((k - 1)) --output=/dev/null --wrap=true)"
  t1=$(now)
  secs "$t0" "$t1"
}
k2=$((shards * 2))
n1=() n2=()
for r in $(seq 1 "$repeat"); do n1+=("$(noop 1)"); n2+=("$(noop "$k2")"); done
t_n1=$(min "${n1[@]}") t_n2=$(min "${n2[@]}")
per_shard=$(awk -v a="$t_n1" -v b="$t_n2" -v k="$k2" 'BEGIN { printf "%.2f", (b - a) / (k - 1) }')
tb_slurm_stop

# 3. Merge time per 10^5 trials.
m="$dir/merge"
mkdir -p "$m"
big="$m/big.yaml"
sed -e "s|^layouts: .*|layouts: 100000|" "$scen" > "$big"
cols=$(sqlite3 "$dir/single/a.sqlite" "SELECT group_concat(name, ',') FROM pragma_table_info('trials')")
sel=$(echo "$cols" | sed -e 's/\btrial_index\b/L.x/' -e 's/\blayout_index\b/L.x/')
for i in 0 1 2 3; do
  "$exe" run "$big" --shard "$i/4" --stop-after 1 --db "$m/shard_$i.sqlite" --no-report -q || true
  sqlite3 "$m/shard_$i.sqlite" <<SQL
WITH RECURSIVE L(x) AS (SELECT $((i + 4)) UNION ALL SELECT x + 4 FROM L WHERE x + 4 < 100000)
INSERT INTO trials ($cols) SELECT $sel FROM trials, L WHERE trials.trial_index = $i;
UPDATE campaigns SET finished = 1;
SQL
done
rows=$(for i in 0 1 2 3; do sqlite3 "$m/shard_$i.sqlite" "SELECT count(*) FROM trials"; done | awk '{ n += $1 } END { print n }')
[ "$rows" -eq 100000 ] || { echo "bench.sh: synthesized $rows trials, expected 100000" >&2; exit 1; }
t0=$(now); "$exe" merge "$m"/shard_?.sqlite --db "$m/merged.sqlite" > /dev/null; t1=$(now)
t_merge=$(secs "$t0" "$t1")
t0=$(now); "$exe" merge "$m"/shard_?.sqlite --db "$m/merged.sqlite" > /dev/null; t1=$(now)
t_remerge=$(secs "$t0" "$t1")
size=$(du -k "$m/shard_0.sqlite" | cut -f1)
load_after=$(load)

ratio() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", a / b }'; }
cat <<MD
## Scale-out benchmark ($(date -u +%Y-%m-%dT%H:%MZ), $(nproc) cores, load average $load_before before, $load_after after)

Command: \`scripts/slurm/bench.sh --trials $trials --shards $shards --repeat $repeat\` (best of $repeat)

| measurement | value |
|---|---|
| one process, --workers 1 ($trials trials + report) | ${t_one} s (runs: ${one[*]}) |
| one process, --workers $(nproc) | ${t_par} s (runs: ${par[*]}) |
| Slurm, $shards shards + merge + report (submit.sh, until the merge job ends) | ${t_sl} s (runs: ${sl[*]}) |
| **speed-up Slurm vs one process --workers 1** | **$(ratio "$t_one" "$t_sl")x** |
| speed-up Slurm vs one process --workers $(nproc) | $(ratio "$t_par" "$t_sl")x |
| no-op array, 1 task (sbatch until it has left the queue) | ${t_n1} s (runs: ${n1[*]}) |
| no-op array, $k2 tasks | ${t_n2} s (runs: ${n2[*]}) |
| **Slurm scheduling overhead per extra shard** | **${per_shard} s** (fixed cost per submission ${t_n1} s) |
| **merge of 4 shards, 10^5 trials in all** | **${t_merge} s** per 10^5 trials (${size} KiB per shard file) |
| the same merge again (idempotent, nothing written) | ${t_remerge} s |
MD
