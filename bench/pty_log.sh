#!/usr/bin/env bash
# obsctl log against obsctl simavr --pty for SECONDS of wall time at one decimation: the
# bridge's real-time fidelity (max lag) and the logger's throughput, as in docs/benchmarks.md.
#   bench/pty_log.sh [BUILD_DIR] [DECIMATION] [SECONDS]
set -euo pipefail
build=${1:-build}
decimation=${2:-10}
seconds=${3:-10}
out=$(mktemp -d)
trap 'kill "$bridge" 2>/dev/null || true; wait 2>/dev/null || true; rm -rf "$out"' EXIT
"$build/obsctl" simavr "$build/firmware/obsctl_fw.elf" --pty >"$out/bridge.txt" 2>&1 &
bridge=$!
for _ in $(seq 100); do grep -q '^pty: ' "$out/bridge.txt" && break; sleep 0.05; done
port=$(sed -n 's/^pty: //p' "$out/bridge.txt")
"$build/obsctl" log --firmware "$build/firmware/gen/firmware.json" --port "$port" --seconds "$seconds" --send "decimation=$decimation" --send start \
  --csv "$out/log.csv" --tolerate gap || true
kill -TERM "$bridge"
wait "$bridge" || true
grep -v '^pty: ' "$out/bridge.txt"
