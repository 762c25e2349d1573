#!/bin/sh
# fw_profile.sh ELF PROFILE - where the firmware's cycles go, from the
# per-address cycle counts fw_bench writes (FW_BENCH_PROFILE=PROFILE; `make -f
# Makefile.avr profile` runs both). Per scenario, the cycles a tick:
# - of each context: the ELF symbol an address is in (an interrupt vector, main, or a
#   function called out of line; with -flto nearly everything is inlined into those);
# - of each source function: the C function whose lines the address comes from (the
#   ELF's line table, -g, and the last function definition above that line in its file;
#   a definition starts in column 0 with a name and "(", as this repository writes them).
set -eu
elf=$1
prof=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
awk '!/^#/ {print $2}' "$prof" | sort -u > "$tmp/pcs"
# address symbol file line
avr-addr2line -a -f -e "$elf" < "$tmp/pcs" | awk '
  /^0x/ { a = $1; n = 0; next }
  n == 0 { sym = $1; n = 1; next }
  { split($1, fl, ":"); sub(/ .*/, "", fl[2]); print a, sym, fl[1], fl[2] }' > "$tmp/map"
# address symbol function (the source function: file:name)
awk '{print $3}' "$tmp/map" | sort -u | while read -r f; do
  if [ -r "$f" ]; then
    awk -v f="$f" '/^[A-Za-z_][A-Za-z0-9_ *]*\(/ && !/;[[:space:]]*$/ {
        name = $0; sub(/\(.*/, "", name); sub(/.* \**/, "", name); print f, NR, name }' "$f"
  fi
done > "$tmp/defs"
awk 'FILENAME == ARGV[1] { d[$1, ++nd[$1]] = $2; dn[$1, nd[$1]] = $3; next }
     { fn = "?"; for (i = 1; i <= nd[$3]; i++) if (d[$3, i] <= $4 + 0) fn = dn[$3, i]
       base = $3; sub(/.*\//, "", base); print $1, $2, base ":" fn }' "$tmp/defs" "$tmp/map" > "$tmp/fmap"
awk -v names="clean sine140 sine240 sweep" '
  BEGIN { split(names, nm, " ") }
  FNR == NR { a = $1; sub(/^0x0*/, "", a); ctx[a] = $2; fn[a] = $3; next }
  /^#/ { bytes[$2] = $4; samples[$2] = $6; tickc[$2] = $8; next }
  /^W/ { a = $2; sub(/^0x0*/, "", a); s = substr($1, 2) + 0
    if (!(a in ctx)) { ctx[a] = "?"; fn[a] = "?" }
    waited[s] += $3
    if (!((s, fn[a]) in fw)) keys_w[s] = keys_w[s] " " fn[a]
    fw[s, fn[a]] += $3
    next }
  { a = $2; sub(/^0x0*/, "", a); c = $3; s = $1
    if (!(a in ctx)) { ctx[a] = "?"; fn[a] = "?" }
    total[s] += c
    if (!((s, ctx[a]) in fo)) keys_o[s] = keys_o[s] " " ctx[a]
    fo[s, ctx[a]] += c
    if (!((s, fn[a]) in fi)) keys_i[s] = keys_i[s] " " fn[a]
    fi[s, fn[a]] += c }
  END {
    for (s = 0; s < 4; s++) {
      if (!(s in total)) continue
      tick = tickc[s]
      ticks = total[s] / tick
      printf "%s: %.0f ticks of %.0f cycles, %d bytes sent (%.2f a tick), %d samples\n", nm[s + 1], ticks, tick,
             bytes[s], bytes[s] / ticks, samples[s]
      # The budget: the tick interrupt (the step, everything nested in it is its own vector),
      # the TX interrupt and its encoding per byte sent, the main loop (the rest).
      tickisr = fo[s, "__vector_11"]; rxisr = fo[s, "__vector_18"]; txisr = fo[s, "__vector_19"]
      stuff = fi[s, "obsctl_protocol.c:obsctl_proto_stuffer_run"] + fi[s, "crc16.h:"] + fi[s, "obsctl_crc16.h:obsctl_crc16_update"]
      poll = fi[s, "obsctl_uart.c:obsctl_uart_tx_poll"]
      printf "  budget a tick: tick interrupt %.1f, RX interrupt %.1f, TX interrupt %.1f, main loop %.1f (of %.0f)\n",
             tickisr / ticks, rxisr / ticks, txisr / ticks, (total[s] - tickisr - rxisr - txisr) / ticks, tick
      if (bytes[s] > 0)
        printf "  per byte sent: TX interrupt %.1f, TX poll %.1f, CRC + COBS (stuffer) %.1f cycles; line %.1f %% at 176 cycles a byte\n",
               txisr / bytes[s], poll / bytes[s], stuff / bytes[s], 100 * bytes[s] * 176 / total[s]
      printf "  line idle after a byte had left: %.1f cycles a tick, by where the CPU was when it fell free (>= 1):\n", waited[s] / ticks
      n = split(keys_w[s], k, " ")
      for (i = 1; i <= n; i++) if (fw[s, k[i]] / ticks >= 1) printf "    %-52s %8.1f %5.1f %%\n", k[i], fw[s, k[i]] / ticks, 100 * fw[s, k[i]] / waited[s]
      printf "  context (ELF symbol), cycles a tick:\n"
      n = split(keys_o[s], k, " ")
      for (i = 1; i <= n; i++) printf "    %-52s %8.1f %5.1f %%\n", k[i], fo[s, k[i]] / ticks, 100 * fo[s, k[i]] / total[s]
      printf "  source function, cycles a tick (>= 1):\n"
      n = split(keys_i[s], k, " ")
      for (i = 1; i <= n; i++) if (fi[s, k[i]] / ticks >= 1) printf "    %-52s %8.1f %5.1f %%\n", k[i], fi[s, k[i]] / ticks, 100 * fi[s, k[i]] / total[s]
    }
  }' "$tmp/fmap" "$prof" | awk '
  function flush(  i, j, t) {
    for (i = 1; i <= nb; i++) for (j = i + 1; j <= nb; j++) if (val[j] > val[i]) {
      t = buf[i]; buf[i] = buf[j]; buf[j] = t; t = val[i]; val[i] = val[j]; val[j] = t }
    for (i = 1; i <= nb; i++) print buf[i]
    nb = 0 }
  /^    / { buf[++nb] = $0; val[nb] = $2 + 0; next }
  { flush(); print }
  END { flush() }'
