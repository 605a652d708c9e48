#!/usr/bin/env bash
# libFuzzer runs of the readers of untrusted files (docs/hardening.md).
#   scripts/fuzz.sh TARGET|all SECONDS [-- LIBFUZZER_ARGS...]   fuzz each target for SECONDS
#   scripts/fuzz.sh corpus                                       rebuild fuzz/corpus/ from scenarios/, tests/data/
# TARGET: scenario, calibration or results_store. Builds build-fuzz/ (clang-14, -DTB_FUZZ=ON: ASan +
# UBSan + coverage) first. New inputs go to build-fuzz/work/TARGET (the checked-in corpus is only read);
# a crash stops the run, is saved under build-fuzz/artifacts/TARGET/ and exits 1: copy it to
# fuzz/regressions/TARGET/, fix the bug, and ctest -L fuzz replays it from then on.
# Prints one line per target: executions, seconds, crashes.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
targets=(scenario calibration results_store)

usage() { sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }

# --- corpus: seeds from the project's own files --------------------------------------------------
if [ "${1:-}" = corpus ]; then
  out="$root/fuzz/corpus"
  rm -rf "$out/scenario" "$out/calibration" "$out/results_store"
  mkdir -p "$out/scenario" "$out/calibration" "$out/results_store"
  # Scenarios: every file under scenarios/ and tests/data/, its scene made relative to the repo
  # root (the fuzz target resolves scenes there).
  while IFS= read -r f; do
    rel=${f#"$root"/}
    name=$(echo "$rel" | tr '/' '_')
    dir=$(dirname "$f")
    scene=$(sed -n 's/^\(- \)\{0,1\}scene: *//p' "$f" | head -n 1)
    if [ -n "$scene" ] && [ -e "$dir/$scene" ]; then
      newscene=$(realpath -m --relative-to="$root" "$dir/$scene")
      sed "s|^\(- \)\{0,1\}scene: .*|\1scene: $newscene|" "$f" > "$out/scenario/$name"
    else
      cp "$f" "$out/scenario/$name"
    fi
  done < <(find "$root/scenarios" "$root/tests/data" -name '*.yaml' ! -name '*calib*' | sort)
  # Calibrations: the good and the malformed ones under tests/data/.
  find "$root/tests/data" -type f -name '*calib*' | sort | while IFS= read -r f; do
    cp "$f" "$out/calibration/$(echo "${f#"$root"/}" | tr '/' '_')"
  done
  # Results stores: real databases from a small campaign (whole and sharded), shrunk to 512-byte
  # pages, in rollback and in WAL mode, and one with a damaged schema.
  exe="$root/build/bin/testbed"
  [ -x "$exe" ] || { echo "fuzz.sh corpus: $exe missing (build first)" >&2; exit 1; }
  command -v sqlite3 > /dev/null || { echo "fuzz.sh corpus: sqlite3 missing (scripts/setup.sh)" >&2; exit 1; }
  tmp=$(mktemp -d)
  trap 'rm -rf "$tmp"' EXIT
  "$exe" run "$root/tests/data/cup_resume.yaml" --db "$tmp/whole.sqlite" --no-report -q
  "$exe" run "$root/tests/data/cup_resume.yaml" --shard 1/3 --db "$tmp/shard.sqlite" --no-report -q
  "$exe" run "$root/tests/data/cup_resume.yaml" --stop-after 2 --db "$tmp/unfinished.sqlite" --no-report -q || true
  for db in whole shard unfinished; do
    sqlite3 "$tmp/$db.sqlite" "PRAGMA journal_mode=DELETE; PRAGMA page_size=512; VACUUM;" > /dev/null
    cp "$tmp/$db.sqlite" "$out/results_store/$db"
  done
  cp "$tmp/whole.sqlite" "$tmp/wal.sqlite"
  sqlite3 "$tmp/wal.sqlite" "PRAGMA journal_mode=WAL;" > /dev/null
  cp "$tmp/wal.sqlite" "$out/results_store/wal"
  cp "$tmp/whole.sqlite" "$tmp/damaged.sqlite"
  sqlite3 "$tmp/damaged.sqlite" "DROP TABLE trials; VACUUM;"
  cp "$tmp/damaged.sqlite" "$out/results_store/no_trials_table"
  sqlite3 "$tmp/empty_schema.sqlite" "PRAGMA page_size=512; CREATE TABLE t(x); DROP TABLE t; VACUUM;"
  cp "$tmp/empty_schema.sqlite" "$out/results_store/empty_schema"
  for t in "${targets[@]}"; do echo "corpus: $t: $(ls "$out/$t" | wc -l) inputs"; done
  exit 0
fi

# --- fuzz -------------------------------------------------------------------------------------
[ $# -ge 2 ] || usage
which=$1 seconds=$2
shift 2
[ "${1:-}" = -- ] && shift
[[ "$seconds" =~ ^[1-9][0-9]*$ ]] || { echo "fuzz.sh: SECONDS: expected a positive integer, got '$seconds'" >&2; exit 2; }
case "$which" in
  all) run=("${targets[@]}") ;;
  scenario|calibration|results_store) run=("$which") ;;
  *) echo "fuzz.sh: unknown target '$which' (scenario, calibration, results_store, all)" >&2; exit 2 ;;
esac
command -v clang++-14 > /dev/null || { echo "fuzz.sh: clang++-14 missing (scripts/setup.sh)" >&2; exit 2; }

bdir="$root/build-fuzz"
jobs=$(nproc 2>/dev/null || echo 2)
if [ ! -f "$bdir/CMakeCache.txt" ]; then
  CC=clang-14 CXX=clang++-14 cmake -S "$root" -B "$bdir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTB_FUZZ=ON \
    -DBUILD_TESTING=OFF > "$bdir.log" 2>&1 || { cat "$bdir.log"; exit 1; }
fi
cmake --build "$bdir" -j"$jobs" --target "${run[@]/#/fuzz_}" >> "$bdir.log" 2>&1 || { tail -n 60 "$bdir.log"; exit 1; }

# Sanitizer findings abort (a crash for libFuzzer); leaks are reported too.
export ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
status=0
for t in "${run[@]}"; do
  work="$bdir/work/$t" art="$bdir/artifacts/$t"
  mkdir -p "$work" "$art"
  seeds=("$root/fuzz/corpus/$t")
  [ -d "$root/fuzz/regressions/$t" ] && seeds+=("$root/fuzz/regressions/$t")
  log="$bdir/fuzz_$t.log"
  set +e
  "$bdir/bin/fuzz_$t" -max_total_time="$seconds" -print_final_stats=1 -rss_limit_mb=2048 \
    -malloc_limit_mb=1024 -timeout=10 -artifact_prefix="$art/" "$@" "$work" "${seeds[@]}" > "$log" 2>&1
  rc=$?
  set -e
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  # -fork mode prints no final stats: its last progress line "#N: cov: ..." has the total.
  [ -n "$execs" ] || execs=$(sed -n 's/^#\([0-9]*\): cov:.*/\1/p' "$log" | tail -n 1)
  crashes=$(find "$art" -type f | wc -l)
  echo "fuzz: $t: ${execs:-?} executions, ${seconds} s budget, exit $rc, $crashes crash file(s) in $art (log $log)"
  if [ "$rc" -ne 0 ]; then
    status=1
    grep -m 5 -E "ERROR|violation|SUMMARY|Test unit written" "$log" >&2 || tail -n 20 "$log" >&2
  fi
done
exit $status
