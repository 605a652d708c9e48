#!/usr/bin/env bash
# Fails if any file under algorithms/ or devices/ includes a MuJoCo or sim/ header, or any file under
# examples/ (algorithms developed against the simulator: docs/developing.md) a MuJoCo, sim/ or
# evaluation/ (ground-truth scoring) header, or if a header-only sim/ header that MuJoCo-free code includes
# (the scenario's plain structs, SplitMix64) includes MuJoCo or another header.
set -u
cd "$1" || exit 2
bad=$(grep -rnE '#include *[<"](mujoco/|sim/)' algorithms devices 2>/dev/null || true)
if [ -n "$bad" ]; then
  echo "algorithms/ and devices/ must not include MuJoCo or sim/ headers:"
  echo "$bad"
  exit 1
fi
bad=$(grep -rnE '#include *[<"](mujoco/|sim/|evaluation/)' examples 2>/dev/null || true)
if [ -n "$bad" ]; then
  echo "examples/ must not include MuJoCo, sim/ or evaluation/ headers:"
  echo "$bad"
  exit 1
fi
for h in sim/object_randomisation.h sim/split_mix64.h sim/render/image_realism_params.h; do
  bad=$(grep -nE '#include *"' "$h" 2>/dev/null; grep -nE '#include *<mujoco/' "$h" 2>/dev/null)
  if [ ! -f "$h" ] || [ -n "$bad" ]; then
    echo "$h must exist and stay header only with no MuJoCo or project include (campaign/campaign_spec.h, MuJoCo-free, includes it):"
    echo "$bad"
    exit 1
  fi
done
count=$(find algorithms devices examples -name '*.h' -o -name '*.cc' | wc -l)
echo "checked $count files: no MuJoCo or sim/ include"
