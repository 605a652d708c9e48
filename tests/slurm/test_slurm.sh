#!/usr/bin/env bash
# A real single-node Slurm cluster (slurmctld + slurmd on this machine, auth/none, private ports
# and state under a scratch directory) runs scripts/slurm/submit.sh on a 10-trial campaign as 3
# shards; the merged report must equal a single-machine run's (every CSV byte for byte, report.md
# but for its "created at" line). Exit 77 (skipped) without slurm-wlm or root.
# Usage: test_slurm.sh TESTBED_EXE SOURCE_DIR SCRATCH_DIR
set -euo pipefail
exe="$1" src="$2" scratch="$3"
for t in slurmctld slurmd sbatch sinfo scontrol; do
  command -v "$t" > /dev/null || { echo "skip: $t not installed (apt-get install slurm-wlm)"; exit 77; }
done
[ "$(id -u)" -eq 0 ] || { echo "skip: the test cluster runs its daemons as root"; exit 77; }

dir="$scratch/slurm_$$"
rm -rf "$dir"
# shellcheck source=../../scripts/slurm/local_cluster.sh
. "$src/scripts/slurm/local_cluster.sh"
trap tb_slurm_stop EXIT
tb_slurm_start "$dir" || { echo "FAIL: node not idle"; exit 1; }

scenario="$src/tests/data/cup_resume.yaml"
"$src/scripts/slurm/submit.sh" "$scenario" --shards 3 --out "$dir/out" --testbed "$exe" --wait \
  || { echo "FAIL: submit.sh"; cat "$dir/out/logs/"* 2> /dev/null; exit 1; }

"$exe" run "$scenario" --db "$dir/single.sqlite" --report "$dir/single_report" -q
fail=0
for f in "$dir/single_report"/*; do
  name=$(basename "$f")
  case "$name" in *.png) continue ;; esac
  if [ "$name" = report.md ]; then
    cmp -s <(grep -v "created at" "$f") <(grep -v "created at" "$dir/out/report/$name") || { echo "FAIL: $name differs"; fail=1; }
  else
    cmp -s "$f" "$dir/out/report/$name" || { echo "FAIL: $name differs"; fail=1; }
  fi
done
for i in 0 1 2; do [ -f "$dir/out/shard_$i.sqlite" ] || { echo "FAIL: shard $i missing"; fail=1; }; done
"$exe" campaigns --db "$dir/out/results.sqlite" | grep -q " 10/10 " || { echo "FAIL: merged campaign not 10/10"; fail=1; }
[ "$fail" -eq 0 ] && echo "ok: 3 shards on slurm merged into the single-machine report"
exit "$fail"
