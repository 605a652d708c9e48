#!/usr/bin/env bash
# The main job: set up, build, then run the default campaigns headless (SQLite file, OSMesa) and
# write the success-rate report. A second run resumes interrupted campaigns.
# Usage: scripts/run_campaign.sh [testbed run options], e.g. --workers 1, --fresh
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
mkdir -p results
workers=$(nproc 2>/dev/null || echo 2)
build/bin/testbed run scenarios/scripted/*.yaml \
  --db results/results.sqlite --report results/report --workers "$workers" "$@"
echo "tables: results/report/report.md (CSV and PNG beside it)"
