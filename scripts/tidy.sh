#!/usr/bin/env bash
# Runs clang-tidy (Debian's clang-tidy-14, the checks of .clang-tidy) over every folder of the project
# and prints the findings per check, most frequent first; the full output goes to build/tidy.log.
# A translation unit whose every input (clang-tidy version, .clang-tidy, compile command, the contents
# of every file its depfile lists) is byte-identical to one a run found clean is skipped: the keys are
# in .ci/tidy_clean.txt, refreshed by each run (scripts/tidy.py; docs/hardening.md, "clang-tidy").
# Exits non-zero on any finding (.clang-tidy makes every check an error), on a file clang-tidy could
# not analyse, and when clang-tidy or build/compile_commands.json is missing. Part of CI (.ci/run,
# after the Release build that writes compile_commands.json and the depfiles).
# Usage: scripts/tidy.sh [JOBS] [--all]   (default: all cores; --all analyses every file)
set -euo pipefail
cd "$(dirname "$0")/.."
command -v python3 > /dev/null || { echo "tidy: FAILED: python3 not found (apt-get install clang-tidy-14 brings it)" >&2; exit 1; }
exec python3 scripts/tidy.py "$@"
