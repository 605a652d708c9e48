#!/usr/bin/env bash
# Builds the project with AddressSanitizer + UndefinedBehaviorSanitizer (TB_SANITIZE=ON) into
# build-asan/ and runs the tests there. Any sanitizer finding fails the test that triggers it
# (UBSan does not recover; ASan aborts).
# Usage: scripts/test_sanitize.sh [ctest options]; default: the CI subset below (its executables only).
# CI runs the subset TB_SANITIZE_LABELS (a ctest -L regex); the reason and the measured times are in
# docs/hardening.md. Pass -L . (or any ctest options) to run something else, e.g. the whole suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
jobs=$(nproc 2>/dev/null || echo 2)
# Compilation is most of this step's time: -O0 -g1 (line tables, enough for the sanitizers' stack
# traces) compiles about 3x faster than -O1 -g; the hot folders (devices, algorithms, sim) get -O1
# (TB_HOT_FLAGS), the sanitizers' recommended level, so the tests still run in minutes. NDEBUG as in
# Release.
cmake -S . -B build-asan -DTB_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTB_HOT_FLAGS=-O1 \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O0 -g1 -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O0 -g1 -DNDEBUG" \
  > build-asan.log 2>&1 || { cat build-asan.log; exit 1; }
# The CI subset's executables only (their libraries follow); TB_SANITIZE_TARGETS=all builds everything.
targets="${TB_SANITIZE_TARGETS:-testbed test_campaign_spec test_results_store test_wilson test_campaign_report test_paper_tables
  test_campaign_run test_ega_campaign test_cli test_cli_hardening test_bad_corpus test_drivers
  fuzz_replay_scenario fuzz_replay_calibration fuzz_replay_results_store}"
# shellcheck disable=SC2086
cmake --build build-asan -j"$jobs" --target $targets >> build-asan.log 2>&1 || { tail -n 60 build-asan.log; exit 1; }
echo "build-asan: ok (log in build-asan.log)"
export ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}"  # LSan reads its suppressions below
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$(pwd)/scripts/sanitize/lsan.supp}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
# The kill/resume soak is left out: it tests signal timing, not memory safety, and is the slowest case.
labels="${TB_SANITIZE_LABELS:-campaign|apps|fuzz|drivers}"
if [ $# -eq 0 ]; then set -- -L "$labels" -E "SIGKILL at 12 random moments"; fi
ctest --test-dir build-asan --output-on-failure -j"$jobs" "$@"
