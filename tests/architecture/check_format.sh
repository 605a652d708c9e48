#!/usr/bin/env bash
# Every tracked C++ file is formatted as .clang-format says (clang-format 14, Debian's clang-format-14).
# Prints each file that is not, with the first lines clang-format would change; exit 1 if any.
# Fix: git ls-files '*.cc' '*.h' | xargs clang-format-14 -i
set -euo pipefail
root=${1:?usage: check_format.sh REPO_ROOT}
cd "$root"
fmt=$(command -v clang-format-14 || true)
[ -n "$fmt" ] || { echo "clang-format-14 not found: scripts/setup.sh installs it"; exit 1; }
bad=0
if git rev-parse --git-dir > /dev/null 2>&1; then
  mapfile -t files < <(git ls-files '*.cc' '*.h')
else
  mapfile -t files < <(find . -path ./build -prune -o \( -name '*.cc' -o -name '*.h' \) -print | sed 's|^\./||' | sort)
fi
for f in "${files[@]}"; do
  if ! "$fmt" --style=file "$f" | cmp -s - "$f"; then
    echo "not formatted: $f"
    "$fmt" --style=file "$f" | diff "$f" - | head -n 6 || true
    bad=1
  fi
done
[ $bad = 0 ] && echo "formatted: ${#files[@]} files"
exit $bad
