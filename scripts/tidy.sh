#!/usr/bin/env bash
# Runs clang-tidy (Debian's clang-tidy-14, the checks of .clang-tidy) over every folder of the project
# and prints the findings per check, most frequent first; the full output goes to build/tidy.log.
# Exits non-zero on any finding (.clang-tidy makes every check an error), on a file clang-tidy could
# not analyse, and when clang-tidy or build/compile_commands.json is missing. Part of CI (.ci/run,
# after the Release build that writes compile_commands.json); docs/hardening.md, "clang-tidy", gives
# the measured time.
# Usage: scripts/tidy.sh [JOBS]   (default: all cores)
set -euo pipefail
cd "$(dirname "$0")/.."
fail() {
  echo "tidy: FAILED: $*" >&2
  exit 1
}
for tool in run-clang-tidy-14 clang-tidy-14; do
  command -v "$tool" > /dev/null || fail "$tool not found (apt-get install clang-tidy-14)"
done
[ -f build/compile_commands.json ] || fail "build/compile_commands.json missing: run scripts/build.sh first"
jobs=${1:-$(nproc 2>/dev/null || echo 2)}
root=$(pwd)
folders="algorithms|devices|sim|campaign|evaluation|experiments|reporting|apps|bench|examples|fuzz|tests"
start=$SECONDS
rc=0
run-clang-tidy-14 -clang-tidy-binary "$(command -v clang-tidy-14)" -p build -j "$jobs" -quiet \
  "$root/($folders)/" > build/tidy.log 2>&1 || rc=$?
# One line per distinct finding (a header's finding is reported once per file that includes it).
sed -r 's/\x1b\[[0-9;]*m//g' build/tidy.log | grep -E "^$root/.*(warning|error): " | sort -u \
  > build/tidy_findings.txt || true
files=$(grep -cE "^\S*clang-tidy-14 .* $root/($folders)/" build/tidy.log || true)
findings=$(wc -l < build/tidy_findings.txt)
echo "tidy: $files files in $((SECONDS - start)) s (-j$jobs), $findings distinct findings (build/tidy_findings.txt)"
sed -E 's/.*\[([^],]+)(,-warnings-as-errors)?\]$/\1/' build/tidy_findings.txt | sort | uniq -c | sort -rn
[ "$files" -gt 0 ] || fail "no file analysed (build/tidy.log)"
[ "$findings" -eq 0 ] || fail "$findings findings (build/tidy_findings.txt; a false positive takes a NOLINT(check): reason)"
[ "$rc" -eq 0 ] || { tail -n 30 build/tidy.log; fail "run-clang-tidy exited $rc (build/tidy.log)"; }
echo "tidy: ok"
