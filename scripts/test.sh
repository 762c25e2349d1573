#!/usr/bin/env bash
# Builds everything and runs every test: see README.md. CI runs this with no argument
# (.ci/run): both suites, one after the other; the run fails if either does.
#   scripts/test.sh              the Release build in build/ and its suite, then the
#                                sanitized build in build-asan/ and its suite
#   scripts/test.sh --plain      the Release build and its suite only
#   scripts/test.sh --sanitize   the sanitized build and its suite only: ASan + UBSan with
#                                clang-14, the libFuzzer targets included and run
#                                (docs/fuzzing.md, which has the times)
set -euo pipefail
cd "$(dirname "$0")/.."
plain=1
sanitize=1
case "${1:-}" in
  "") ;;
  --plain) sanitize=0 ;;
  --sanitize) plain=0 ;;
  *) echo "usage: scripts/test.sh [--plain | --sanitize]" >&2; exit 2 ;;
esac
scripts/install-deps.sh
# ccache, when there is one, serves unchanged files in either build.
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
status=0
if [ "$plain" -eq 1 ]; then
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "${launcher[@]}"
  cmake --build build -j"$(nproc)"
  ctest --test-dir build --output-on-failure -j"$(nproc)" || status=$?
fi
if [ "$sanitize" -eq 1 ]; then
  # Debug keeps Eigen's index assertions, -O1 keeps the exact checks fast enough. Line
  # tables are all a sanitizer report needs (function, file, line, inlined frames); full
  # debug info made each object about 6 times larger, its compile about a third slower,
  # and every leak check slower, because LeakSanitizer symbolizes a leak's stack to match
  # it against the suppressions (docs/fuzzing.md, Sanitizers).
  CC=clang-14 CXX=clang++-14 cmake -S . -B build-asan -DOBSCTL_SANITIZE=ON -DOBSCTL_FUZZ=ON \
    -DOBSCTL_BUILD_BENCH=OFF -DCMAKE_BUILD_TYPE=Debug \
    -DCMAKE_CXX_FLAGS_DEBUG="-gline-tables-only -O1" -DCMAKE_C_FLAGS_DEBUG="-gline-tables-only -O1" \
    "${launcher[@]}"
  cmake --build build-asan -j"$(nproc)"
  # Reports go to files, so that one from a program a test runs and only checks the exit
  # code of (obsctl, a fuzz target) still fails the run.
  logs="$PWD/build-asan/sanitizer-reports"
  rm -rf "$logs"
  mkdir -p "$logs"
  # One prefix for both: with both runtimes in a program, UBSAN_OPTIONS's log_path is read
  # last and wins for ASan's reports too.
  # symbolize=0: every program of the suite leaks CLN's string at exit (suppressed), and
  # LeakSanitizer symbolizes a leak's stack before it looks at the suppressions, so every
  # exit started llvm-symbolizer on its program: 0.13 to 0.22 CPU-s a process, more than
  # the whole of a short obsctl run (docs/fuzzing.md, Sanitizers). The suppressions match
  # libraries by name, which needs no symbolizer; the rare report is symbolized below.
  ASAN_OPTIONS="detect_leaks=1:symbolize=0:log_path=$logs/report" \
  UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:symbolize=0:log_path=$logs/report" \
    ctest --test-dir build-asan --output-on-failure -j"$(nproc)" || status=$?
  if [ -n "$(ls -A "$logs")" ]; then
    echo "sanitizer reports in $logs:" >&2
    for report in "$logs"/*; do
      ASAN_SYMBOLIZER_PATH="$(command -v llvm-symbolizer-14)" asan_symbolize-14 -d < "$report" >&2 ||
        cat "$report" >&2
    done
    status=1
  fi
fi
exit "$status"
