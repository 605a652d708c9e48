#!/usr/bin/env bash
# Fails if any file under algorithms/ or devices/ includes a MuJoCo or sim/ header.
set -u
cd "$1" || exit 2
bad=$(grep -rnE '#include *[<"](mujoco/|sim/)' algorithms devices 2>/dev/null || true)
if [ -n "$bad" ]; then
  echo "algorithms/ and devices/ must not include MuJoCo or sim/ headers:"
  echo "$bad"
  exit 1
fi
count=$(find algorithms devices -name '*.h' -o -name '*.cc' | wc -l)
echo "checked $count files: no MuJoCo or sim/ include"
