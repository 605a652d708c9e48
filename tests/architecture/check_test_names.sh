#!/usr/bin/env bash
# One test-file naming pattern: every Catch2 test source under tests/ is named test_<what>.cc
# (headers and helpers are not tests: they hold no TEST_CASE). Prints the offenders; exit 1 if any.
set -euo pipefail
root=${1:?usage: check_test_names.sh REPO_ROOT}
bad=0
while IFS= read -r f; do
  case "$(basename "$f")" in
    test_*.cc) ;;
    *) echo "test source not named test_<what>.cc: ${f#"$root"/}"; bad=1 ;;
  esac
done < <(grep -rl --include='*.cc' 'TEST_CASE(' "$root/tests" | sort)
exit $bad
