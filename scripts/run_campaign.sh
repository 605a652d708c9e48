#!/usr/bin/env bash
# The main job: set up, build, then regenerate paper [A]'s Table I and II with physics: the four scenes
# of scenarios/paper/ (plate; cup; cup and knife; box, cup and bottle), each over randomised layouts
# seen through the simulated stereo camera, reflex EGA grasps executed and judged (headless: SQLite
# file, OSMesa). Writes results/report/report.md (Table I/II beside the paper's numbers, success per
# EGA type, outcome classes, robot verdict vs ground truth), CSV files and PNG plots beside it, and
# explanation images (camera view, primitive pair, plane, planned gripper, end of trial) in
# results/explain/. A second run resumes interrupted campaigns.
#
# Usage: scripts/run_campaign.sh [--quick | --scripted] [testbed run options], e.g. --workers 1, --fresh
#   (default)   scenarios/paper/*.yaml: 6 layouts per scene, 2 pairs per filter mode, ~1,500 trials
#               (about 2-4 minutes on 2 cores)
#   --quick     scenarios/paper/quick/*.yaml: 2 layouts per scene, 1 pair per mode (under a minute);
#               report in results/quick/
#   --scripted  the scripted (hand-placed) campaigns of scenarios/scripted/ instead; report in
#               results/scripted/
# Environment: TB_SKIP_BUILD=1 skips setup and build and uses TB_BUILD_DIR (default build) as it is.
set -euo pipefail
cd "$(dirname "$0")/.."

set_name=paper
scenarios=(scenarios/paper/*.yaml)
out=results
case "${1:-}" in
  --quick) set_name=quick; scenarios=(scenarios/paper/quick/*.yaml); out=results/quick; shift ;;
  --scripted) set_name=scripted; scenarios=(scenarios/scripted/*.yaml); out=results/scripted; shift ;;
esac

build=${TB_BUILD_DIR:-build}
if [ "${TB_SKIP_BUILD:-0}" != 1 ]; then
  bash scripts/setup.sh
  bash scripts/build.sh
  build=build
fi
mkdir -p "$out"
workers=$(nproc 2>/dev/null || echo 2)
explain=()
[ "$set_name" = scripted ] || explain=(--explain "$out/explain")
start=$(date +%s)
"$build/bin/testbed" run "${scenarios[@]}" \
  --db "$out/results.sqlite" --report "$out/report" --workers "$workers" "${explain[@]}" "$@"
echo "run: $(( $(date +%s) - start )) s on $workers workers"
echo "tables: $out/report/report.md (CSV and PNG beside it)"
[ "$set_name" = scripted ] || echo "explanation images: $out/explain/"
