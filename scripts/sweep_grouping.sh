#!/usr/bin/env bash
# Sweeps the reflex's grouping parameters and prints, per setting, the large groups per scene and the
# grouped Table II cells (gr, gr+pl, gr+col, gr+pl+col hypotheses per layout) as ratios to the paper's,
# with how many of the 16 lie within 2x (0.5-2). Counting only: each layout runs one grasp (max_pairs 1,
# mode gr), so a setting takes about a minute on 2 cores.
# Usage: scripts/sweep_grouping.sh [SETTING ...]
#   SETTING: comma-separated generator params, e.g. min_group_size=4,group_max_link_turn_deg=25;
#            "defaults" (the default when none is given) runs the paper scenarios as they are.
# Environment: TB_SWEEP_LAYOUTS=N (default: the scenarios' own), TB_SWEEP_SEED_OFFSET=K adds K to each
#   scenario's seed (other layouts than the calibration's: a check that a setting generalises);
#   TB_SWEEP_MIN_WITHIN=M exits 1 if a setting has fewer than M of the 16 cells within 2x (the CTest
#   case campaign.table2_reproduction).
# Needs a build (scripts/build.sh). Writes nothing outside a temporary directory.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${TB_BUILD_DIR:-build}
settings=("$@")
[ ${#settings[@]} -gt 0 ] || settings=(defaults)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
root=$(pwd)
status=0
echo "| setting | G plate, cup, c/k, 3 obj. | ratios plate / cup / c/k / 3 obj. (gr, gr+pl, gr+col, gr+pl+col) | within 2x |"
echo "|---|---|---|--:|"
n=0
for setting in "${settings[@]}"; do
  n=$((n + 1))
  extra=""
  if [ "$setting" != defaults ]; then
    IFS=',' read -ra kvs <<< "$setting"
    for kv in "${kvs[@]}"; do
      key=${kv%%=*}
      extra+="\n    ${key}: ${kv#*=}"
    done
  fi
  files=()
  for s in plate cup cup_knife box_cup_bottle; do
    f="$tmp/sweepg_${n}_$s.yaml"
    src="scenarios/paper/$s.yaml"
    seed=$(sed -n 's/^seed: \([0-9]*\).*/\1/p' "$src")
    # The scene path becomes absolute: the copy lives in the temporary directory.
    sed -e "s/^name: paper_/name: sweepg_${n}_/" -e "s/^seed: .*/seed: $((seed + ${TB_SWEEP_SEED_OFFSET:-0}))/" \
        -e "s|^scene: \.\./\.\./|scene: $root/|" \
        -e "s/^    max_pairs: .*/    max_pairs: 1/" -e "s/^    all_eight_pairs: .*/    all_eight_pairs: 0/" \
        -e "s/^    modes: .*/    modes: \"gr\"/" "$src" > "$f"
    [ -z "${TB_SWEEP_LAYOUTS:-}" ] || sed -i "s/^layouts: .*/layouts: $TB_SWEEP_LAYOUTS/" "$f"
    if [ -n "$extra" ]; then
      for kv in "${kvs[@]}"; do sed -i "/^    ${kv%%=*}:/d" "$f"; done
      sed -i "s/^    seed: 1$/    seed: 1$extra/" "$f"
    fi
    files+=("$f")
  done
  "$build/bin/testbed" run "${files[@]}" --db "$tmp/sweep_$n.sqlite" --report "$tmp/report_$n" --workers 2 --quiet \
    > /dev/null 2> "$tmp/log_$n" || { cat "$tmp/log_$n"; exit 1; }
  awk -F, -v setting="$setting" -v min_within="${TB_SWEEP_MIN_WITHIN:-0}" '
    NR == 1 { next }
    $2 ~ /^gr/ { r[$1, $2] = $3 / $4; g[$1] = $5; if (!($1 in seen)) { seen[$1] = 1; order[++k] = $1 } }
    END {
      split("gr gr+pl gr+col gr+pl+col", modes, " ")
      gs = ""; rs = ""; within = 0
      for (i = 1; i <= k; ++i) {
        s = order[i]; gs = gs (i > 1 ? ", " : "") sprintf("%.1f", g[s]); rs = rs (i > 1 ? " / " : "")
        for (m = 1; m <= 4; ++m) {
          x = r[s, modes[m]]; rs = rs (m > 1 ? " " : "") sprintf("%.2f", x)
          if (x >= 0.5 && x <= 2.0) ++within
        }
      }
      printf "| %s | %s | %s | %d/16 |\n", setting, gs, rs, within
      if (k != 4) { print "sweep_grouping: expected the 4 paper scenes in paper_table2.csv, found " k > "/dev/stderr"; exit 1 }
      if (within < min_within) {
        printf "sweep_grouping: %s: %d of 16 grouped cells within 2x of the paper, expected at least %d\n", setting, within, min_within > "/dev/stderr"
        exit 1
      }
    }' "$tmp/report_$n/paper_table2.csv" || status=1
done
exit $status
