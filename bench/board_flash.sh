#!/usr/bin/env bash
# The flash-and-boot path on the virtual Duemilanove (obsctl board --pty), timed as a user
# meets it: make -f Makefile.avr flash (avrdude through Debian's ATmegaBOOT), then two
# obsctl log sessions, each opening the port and so resetting the board; the board's own
# log of resets and rate changes last. The figures of docs/serial.md, "The virtual board".
#   bench/board_flash.sh [BUILD_DIR] [duemilanove|uno]
# uno: the optiboot Makefile.avr builds (BUILD_DIR/optiboot), and the same firmware HEX
# flashed at the Uno's rate (the board headers differ in nothing compiled in).
set -euo pipefail
build=$(cd "${1:-build}" && pwd)
boardName=${2:-duemilanove}
boardArgs=()
[ "$boardName" = uno ] && boardArgs=(--board uno --bootloader "$build/optiboot/optiboot_atmega328.hex")
src=$(cd "$(dirname "$0")/.." && pwd)
out=$(mktemp -d)
trap 'kill "$board" 2>/dev/null || true; wait 2>/dev/null || true; rm -rf "$out"' EXIT
"$build/obsctl" board --pty "${boardArgs[@]}" --flash-file "$out/flash.bin" >"$out/board.txt" 2>&1 &
board=$!
for _ in $(seq 100); do grep -q '^pty: ' "$out/board.txt" && break; sleep 0.05; done
port=$(sed -n 's/^pty: //p' "$out/board.txt")
start=$EPOCHREALTIME
make --no-print-directory -C "$src" -f Makefile.avr flash OBSCTL="$build/obsctl" BUILD_DIR="$build/firmware" \
  BOARD="$boardName" \
  PORT="$port" 2>&1 | grep -E 'bytes of flash|Writing \||Reading \|'
echo "make flash: $(awk -v a="$start" -v b="$EPOCHREALTIME" 'BEGIN { printf "%.2f", b - a }') s wall"
for session in 1 2; do
  start=$EPOCHREALTIME
  "$build/obsctl" log --firmware "$build/firmware/gen/firmware.json" --port "$port" --seconds 3 --timeout 5 2>/dev/null | grep -E 'ping ->|^log:'
  echo "obsctl log $session: $(awk -v a="$start" -v b="$EPOCHREALTIME" 'BEGIN { printf "%.2f", b - a }') s wall"
done
kill -TERM "$board"
wait "$board" || true
grep -v '^pty: ' "$out/board.txt"
