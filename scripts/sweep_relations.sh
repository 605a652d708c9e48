#!/usr/bin/env bash
# Sweeps the co-planarity and co-colority thresholds of the ega generator and prints, per scene, the
# share of ungrouped pairs each relation keeps (Table II: pl / none and col / none hypotheses) beside
# the paper's. Perception only matters here: each layout runs one grasp (max_pairs 1, mode gr).
# Usage: scripts/sweep_relations.sh [thresholds...]   (default 0.80 0.85 0.90 0.93 0.95)
# Needs a build (scripts/build.sh). Writes nothing outside a temporary directory.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${TB_BUILD_DIR:-build}
values=("$@")
[ ${#values[@]} -gt 0 ] || values=(0.80 0.85 0.90 0.93 0.95)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
root=$(pwd)
echo "| threshold | scene | pl keeps (paper) | col keeps (paper) |"
echo "|---|---|--:|--:|"
for v in "${values[@]}"; do
  files=()
  for s in plate cup cup_knife box_cup_bottle; do
    # The scene path becomes absolute: the copy lives in the temporary directory.
    f="$tmp/sweep_${v}_$s.yaml"
    sed -e "s/^name: paper_/name: sweep_${v}_/" -e "s|^scene: \.\./\.\./|scene: $root/|" \
        -e "s/^    max_pairs: .*/    max_pairs: 1/" -e "s/^    all_eight_pairs: .*/    all_eight_pairs: 0/" \
        -e "s/^    modes: .*/    modes: \"gr\"/" -e "/^    min_coplanarity:/d" \
        -e "s/^    seed: 1$/    seed: 1\n    min_coplanarity: $v\n    min_cocolority: $v/" \
        "scenarios/paper/$s.yaml" > "$f"
    files+=("$f")
  done
  "$build/bin/testbed" run "${files[@]}" --db "$tmp/sweep.sqlite" --report "$tmp/report_$v" --workers 2 --quiet \
    > /dev/null 2> "$tmp/log_$v" || { cat "$tmp/log_$v"; exit 1; }
  awk -F, -v v="$v" '
    NR > 1 && $2 == "none" { none[$1] = $3 }
    NR > 1 && $2 == "pl" { pl[$1] = $3; ppl[$1] = $4 }
    NR > 1 && $2 == "col" { col[$1] = $3; pcol[$1] = $4 }
    NR > 1 && $2 == "none" { pnone[$1] = $4; order[++n] = $1 }
    END {
      for (i = 1; i <= n; ++i) {
        s = order[i]
        printf "| %s | %s | %.0f %% (%.0f %%) | %.0f %% (%.0f %%) |\n", v, s, 100 * pl[s] / none[s],
               100 * ppl[s] / pnone[s], 100 * col[s] / none[s], 100 * pcol[s] / pnone[s]
      }
    }' "$tmp/report_$v/paper_table2.csv"
done
