#!/bin/sh
# The CTest fuzz_crash_fails_the_run: run_fuzzer.sh, as the fuzz_NAME tests call it, on
# fuzz_canary (a planted heap overflow its seed reaches) must exit non-zero, keep the
# crashing input in WORK/artifacts/ and write AddressSanitizer's report to the log_path
# folder. The report goes to WORK.reports/, not to the folder scripts/test.sh watches,
# where this expected report would fail the suite.
#   crash_fails_run.sh RUN_FUZZER FUZZER WORK SEED_DIR
set -u
run=$1
fuzzer=$2
work=$3
seeds=$4
reports=$work.reports
rm -rf "$reports"
mkdir -p "$reports"
# Both variables: in a program with both runtimes, UBSAN_OPTIONS's log_path is read last and
# wins, for ASan's reports too.
ASAN_OPTIONS="detect_leaks=1:log_path=$reports/report" UBSAN_OPTIONS="print_stacktrace=1:log_path=$reports/report" \
  sh "$run" "$fuzzer" "$work" 1000 64 "$seeds" > "$work.log" 2>&1
rc=$?
fail() { echo "$1" >&2; cat "$work.log" >&2; exit 1; }
[ "$rc" -ne 0 ] || fail "run_fuzzer.sh exited 0 on a target that crashes"
ls "$work"/artifacts/crash-* > /dev/null 2>&1 || fail "no crash-* input kept in $work/artifacts/"
grep -qs "AddressSanitizer: heap-buffer-overflow" "$reports"/report.* || fail "no AddressSanitizer report in $reports/"
echo "run_fuzzer.sh: exit $rc on the planted crash, input kept, report written"
