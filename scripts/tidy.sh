#!/usr/bin/env bash
# Runs clang-tidy (Debian's clang-tidy-14, the checks of .clang-tidy) over every folder of the project
# and prints the findings per check, most frequent first; the full output goes to build/tidy.log.
# Needs a configured build/ (its compile_commands.json: scripts/build.sh). Not part of CI: about 14
# minutes on one core (docs/hardening.md, "clang-tidy").
# Usage: scripts/tidy.sh [JOBS]   (default: all cores)
set -euo pipefail
cd "$(dirname "$0")/.."
command -v run-clang-tidy-14 > /dev/null || { echo "tidy: run-clang-tidy-14 not found (apt-get install clang-tidy-14)"; exit 1; }
[ -f build/compile_commands.json ] || { echo "tidy: build/compile_commands.json missing: run scripts/build.sh first"; exit 1; }
jobs=${1:-$(nproc 2>/dev/null || echo 2)}
root=$(pwd)
run-clang-tidy-14 -p build -j "$jobs" -quiet \
  "$root/(algorithms|devices|sim|campaign|evaluation|experiments|reporting|apps|bench|examples|fuzz|tests)/" > build/tidy.log 2>&1 || true
# One line per distinct finding (a header's finding is reported once per file that includes it).
sed -r 's/\x1b\[[0-9;]*m//g' build/tidy.log | grep -E "^$root/.*(warning|error): " | sort -u > build/tidy_findings.txt || true
echo "tidy: $(wc -l < build/tidy_findings.txt) distinct findings (build/tidy_findings.txt), per check:"
sed -E 's/.*\[([^]]+)\]$/\1/' build/tidy_findings.txt | sort | uniq -c | sort -rn
