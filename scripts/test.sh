#!/usr/bin/env bash
# Builds everything and runs every test: see README.md. CI runs the plain suite (.ci/run).
#   scripts/test.sh              the Release build in build/
#   scripts/test.sh --sanitize   ASan + UBSan with clang in build-asan/, the libFuzzer
#                                targets included and run (docs/fuzzing.md)
set -euo pipefail
cd "$(dirname "$0")/.."
sanitize=0
case "${1:-}" in
  "") ;;
  --sanitize) sanitize=1 ;;
  *) echo "usage: scripts/test.sh [--sanitize]" >&2; exit 2 ;;
esac
scripts/install-deps.sh
if [ "$sanitize" -eq 0 ]; then
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
  cmake --build build -j"$(nproc)"
  cd build
  ctest --output-on-failure -j"$(nproc)"
else
  # Debug keeps Eigen's index assertions, -O1 keeps the exact checks fast enough.
  CC=clang-14 CXX=clang++-14 cmake -S . -B build-asan -DOBSCTL_SANITIZE=ON -DOBSCTL_FUZZ=ON \
    -DOBSCTL_BUILD_BENCH=OFF -DCMAKE_BUILD_TYPE=Debug \
    -DCMAKE_CXX_FLAGS_DEBUG="-g -O1" -DCMAKE_C_FLAGS_DEBUG="-g -O1"
  cmake --build build-asan -j"$(nproc)"
  cd build-asan
  # Reports go to files, so that one from a program a test runs and only checks the exit
  # code of (obsctl, a fuzz target) still fails the run.
  logs="$PWD/sanitizer-reports"
  rm -rf "$logs"
  mkdir -p "$logs"
  status=0
  ASAN_OPTIONS="detect_leaks=1:log_path=$logs/asan" \
  UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:log_path=$logs/ubsan" \
    ctest --output-on-failure -j"$(nproc)" || status=$?
  if [ -n "$(ls -A "$logs")" ]; then
    echo "sanitizer reports in $logs:" >&2
    cat "$logs"/* >&2
    status=1
  fi
  exit "$status"
fi
