#!/usr/bin/env bash
# Configures and builds the project into build/ (Release). Idempotent and incremental.
# Usage: scripts/build.sh [extra cmake configure arguments]
# The whole output goes to build.log; the terminal gets a line at every 10 % of the build (from the
# generator's progress: make's "[ 42%]", ninja's "[12/345]") with the time since the start, and on a
# failure the last 60 lines of the log (exit status non-zero).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
start=$SECONDS
elapsed() { local s=$((SECONDS - start)); printf '%dm%02ds' $((s / 60)) $((s % 60)); }

# Copies stdin to build.log and prints "build:  40% (2m13s)" each time the progress passes a multiple
# of 10 %.
progress() {
  local next=10 line pct
  while IFS= read -r line; do
    printf '%s\n' "$line" >&3
    pct=""
    if [[ $line =~ ^\[\ *([0-9]+)%\] ]]; then
      pct=${BASH_REMATCH[1]}
    elif [[ $line =~ ^\[([0-9]+)/([0-9]+)\] ]] && [ "${BASH_REMATCH[2]}" -gt 0 ]; then
      pct=$((100 * BASH_REMATCH[1] / BASH_REMATCH[2]))
    fi
    if [ -n "$pct" ] && [ "$pct" -ge "$next" ]; then
      printf 'build: %3d%% (%s)\n' "$pct" "$(elapsed)"
      next=$((pct / 10 * 10 + 10))
    fi
  done
}

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "$@" > build.log 2>&1 || { cat build.log; exit 1; }
echo "build: configured (-j${jobs}; log in build.log)"
# pipefail: the pipeline fails when cmake --build does, whatever progress() returns.
if ! cmake --build build -j"$jobs" 2>&1 | progress 3>> build.log; then
  tail -n 60 build.log
  echo "build: FAILED after $(elapsed) (log in build.log)" >&2
  exit 1
fi
echo "build: ok in $(elapsed) (log in build.log)"
