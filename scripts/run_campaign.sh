#!/usr/bin/env bash
# The main job: set up, build, then regenerate paper [A]'s Table I and II with physics: the four scenes
# of scenarios/paper/ (plate; cup; cup and knife; box, cup and bottle), each over randomised layouts
# seen through the simulated stereo camera, reflex EGA grasps executed and judged (headless: SQLite
# file, OSMesa). Writes results/report/report.md (Table I/II beside the paper's numbers, success per
# EGA type, outcome classes, robot verdict vs ground truth), CSV files and PNG plots beside it, and
# explanation images (camera view, primitive pair, plane, planned gripper, end of trial) in
# results/explain/. A second run resumes interrupted campaigns.
#
# Usage: scripts/run_campaign.sh [--quick | --ablations | --scripted] [testbed run options], e.g. --workers 1
#   (default)   scenarios/paper/*.yaml (4 layouts per scene; every emitted pair tested once with its
#               chosen EGA, one pair per mode with all 8) and the held-out scenes scenarios/heldout/*.yaml
#               (bowl, pan, mug: objects no default was chosen on); about 5 minutes on 2 cores
#   --ablations the default set plus scenarios/ablation/*.yaml: the oracle ablation (ground-truth 3D
#               primitives: the "why grasps fail" table) and the paper's unsigned plane normal, on the
#               same layouts (about 25 minutes on 2 cores); report in results/ablations/
#   --quick     scenarios/paper/quick/*.yaml: 2 layouts per scene (about a minute); report in results/quick/
#   --scripted  the scripted (hand-placed) campaigns of scenarios/scripted/ instead; report in
#               results/scripted/
# Environment: TB_SKIP_BUILD=1 skips setup and build and uses TB_BUILD_DIR (default build) as it is.
set -euo pipefail
cd "$(dirname "$0")/.."

set_name=paper
scenarios=(scenarios/paper/*.yaml scenarios/heldout/*.yaml)
out=results
case "${1:-}" in
  --quick) set_name=quick; scenarios=(scenarios/paper/quick/*.yaml); out=results/quick; shift ;;
  --ablations) set_name=ablations; scenarios+=(scenarios/ablation/*.yaml); out=results/ablations; shift ;;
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
