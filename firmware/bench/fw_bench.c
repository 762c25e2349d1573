/*
  fw_bench.c - measures the firmware under simavr: per noise scenario, RESET,
  SET_SCENARIO, START, SECONDS simulated seconds of streaming, STOP, STATUS; prints
  min/median/max cycles per step from tick to step end (from the SAMPLE frames and
  STATUS), overruns, drops, seq gaps and the UART load; and, measured by simavr rather
  than the firmware, the worst time from Timer1's compare match to the RETI of its
  interrupt over the streaming run (the step plus every interrupt load of its tick, all
  in: "all-in"), apart for the ticks in which the USART RX interrupt ran (a command
  arriving).
  Host-only; the numbers go in docs/benchmarks.md.

  usage: fw_bench ELF [SECONDS] [DECIMATION]   (`make -f Makefile.avr bench`)
  FW_BENCH_DUMP=FILE writes every sample's raw words (the protocol's w32) in hex.
  FW_BENCH_PROFILE=FILE writes, per scenario, the cycles simavr spent at each program
  address over the streaming run ("scenario address cycles", the address in bytes; an
  interrupt's entry is charged to the instruction it interrupted; a line
  "# scenario bytes B samples S tick T" gives what the run sent and the tick's cycles; "Wscenario address cycles" the
  line's idle time after a byte had left, charged to where the CPU was then):
  firmware/bench/fw_profile.sh turns them into cycles a tick per function.

  Not the project's simavr harness (host/src/simavr), just enough of one to measure.
*/
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <avr_uart.h>
#include <sim_avr.h>
#include <sim_elf.h>
#include <sim_interrupts.h>

#include "obsctl_vocabulary.h"
#include "protocol/obsctl_protocol.h"

#define MAX_SAMPLES 200000

static avr_t *avr;
static avr_irq_t *uart_in;
static uint8_t frame_buf[OBSCTL_PROTO_MAX_FRAME_BYTES];
static obsctl_cobs_decoder_t dec;
static obsctl_proto_dims_t dims;
static int have_dims;

/* Per run. */
static uint32_t cycles[MAX_SAMPLES];
static size_t n_samples;
static uint32_t seq_gaps, bad_frames, acks, naks, bytes_out;
static int last_seq[2] = {-1, -1}; /* the stream's and the replies' */
static obsctl_proto_status_reply_t status;
static int got_status;
static uint32_t last_step;
static uint16_t last_overruns, last_drops;
/* FW_BENCH_DUMP=file: every sample's raw words in hex (fixed-point raw values or float
   bits, as the build keeps them), to diff two builds' streams. */
static FILE *dump;
static uint8_t scenario_now;
/* FW_BENCH_PROFILE=file: cycles per program address (bytes; 32 KiB of flash). */
static FILE *profile;
static uint64_t pc_cycles[32768 / 2];
/* And the line's idle time while a byte could have gone: from the moment the last byte
   has left (simavr takes the next only then) to the next write of UDR0, charged to the
   address the CPU was at when the line fell free. At 5 kHz and a decimation the link
   cannot carry there is always a frame to send, so this is the line time lost. */
#define LINE_BYTE_CYCLES 176u /* 1 Mbaud, simavr's 11 bits a byte */
static uint64_t line_wait[32768 / 2];
static avr_cycle_count_t last_write, line_free_at;
static uint32_t line_free_pc;
static int line_free_seen;
static int timing_on; /* while a scenario streams */

static void on_frame(void)
{
  obsctl_proto_frame_t f;
  if (obsctl_proto_parse(dec.buf, dec.len, &f) != OBSCTL_PROTO_OK) {
    bad_frames++;
    return;
  }
  {
    int *last = &last_seq[obsctl_proto_seq_stream(f.type)];
    if (*last >= 0 && (uint16_t)(*last + 1) != f.seq) {
      seq_gaps += (uint16_t)(f.seq - *last - 1);
    }
    *last = f.seq;
  }
  switch (f.type) {
    case OBSCTL_PROTO_MSG_SAMPLE: {
      uint32_t x[8], xh[8], u[8], y[8];
      obsctl_proto_sample_t s = {0, x, xh, u, y, 0, 0, 0};
      if (!have_dims || obsctl_proto_decode_sample(&f, &dims, &s) != OBSCTL_PROTO_OK) {
        bad_frames++;
        return;
      }
      if (n_samples < MAX_SAMPLES) {
        cycles[n_samples++] = s.cycles;
      }
      if (dump != NULL) {
        uint8_t i;
        fprintf(dump, "%u %u", (unsigned)scenario_now, s.step);
        for (i = 0; i < dims.n; i++) fprintf(dump, " %08x %08x", (unsigned)x[i], (unsigned)xh[i]);
        for (i = 0; i < dims.m; i++) fprintf(dump, " %08x", (unsigned)u[i]);
        for (i = 0; i < dims.p; i++) fprintf(dump, " %08x", (unsigned)y[i]);
        fprintf(dump, "\n");
      }
      last_step = s.step;
      last_overruns = s.overruns;
      last_drops = s.drops;
      break;
    }
    case OBSCTL_PROTO_MSG_PING_REPLY: {
      obsctl_proto_ping_reply_t r;
      if (obsctl_proto_decode_ping_reply(&f, &r) == OBSCTL_PROTO_OK) {
        dims.n = r.n;
        dims.m = r.m;
        dims.p = r.p;
        have_dims = 1;
      }
      break;
    }
    case OBSCTL_PROTO_MSG_STATUS_REPLY:
      got_status = obsctl_proto_decode_status_reply(&f, &status) == OBSCTL_PROTO_OK;
      break;
    case OBSCTL_PROTO_MSG_ACK: acks++; break;
    case OBSCTL_PROTO_MSG_NAK: naks++; break;
    default: bad_frames++; break;
  }
}

static void on_uart_byte(struct avr_irq_t *irq, uint32_t value, void *param)
{
  (void)irq;
  (void)param;
  bytes_out++;
  if (profile != NULL && timing_on && line_free_seen && line_free_pc / 2 < sizeof line_wait / sizeof line_wait[0]) {
    line_wait[line_free_pc / 2] += avr->cycle - line_free_at;
  }
  last_write = avr->cycle;
  line_free_seen = 0;
  if (obsctl_cobs_decoder_feed(&dec, (uint8_t)value) == OBSCTL_COBS_DEC_FRAME) {
    on_frame();
  }
}

/* The tick interrupt as simavr sees it: its vector's PENDING goes up at the compare
   match and RUNNING down at its RETI (nested interrupts have vectors of their own). */
#define TICK_VECTOR 11 /* TIMER1_COMPA on the ATmega328P */
#define RX_VECTOR 18   /* USART_RX */
static avr_cycle_count_t tick_matched;
/* The tick's length: the mean over the matches seen (simavr notes a match after the
   instruction it falls in, a cycle or three late). */
static avr_cycle_count_t first_match;
static uint64_t matches;
static int tick_rx;
static uint32_t tick_all_in_max, tick_all_in_max_rx, ticks_timed;

static void on_tick_pending(struct avr_irq_t *irq, uint32_t value, void *param)
{
  (void)irq;
  (void)param;
  if (value) {
    if (matches++ == 0) {
      first_match = avr->cycle;
    }
    tick_matched = avr->cycle;
    tick_rx = 0;
  }
}

static void on_tick_running(struct avr_irq_t *irq, uint32_t value, void *param)
{
  (void)irq;
  (void)param;
  if (!value && timing_on && tick_matched != 0) {
    const uint32_t d = (uint32_t)(avr->cycle - tick_matched);
    uint32_t *worst = tick_rx ? &tick_all_in_max_rx : &tick_all_in_max;
    if (d > *worst) {
      *worst = d;
    }
    ticks_timed++;
  }
}

static void on_rx_running(struct avr_irq_t *irq, uint32_t value, void *param)
{
  (void)irq;
  (void)param;
  if (value) {
    tick_rx = 1;
  }
}

static void run_cycles(uint64_t n)
{
  const avr_cycle_count_t end = avr->cycle + n;
  while (avr->cycle < end) {
    const uint32_t pc = avr->pc;
    const avr_cycle_count_t c0 = avr->cycle;
    int st = avr_run(avr);
    if (profile != NULL && timing_on && pc / 2 < sizeof pc_cycles / sizeof pc_cycles[0]) {
      pc_cycles[pc / 2] += avr->cycle - c0;
      if (!line_free_seen && avr->cycle >= last_write + LINE_BYTE_CYCLES) {
        line_free_seen = 1;
        line_free_at = last_write + LINE_BYTE_CYCLES;
        line_free_pc = avr->pc;
      }
    }
    if (st == cpu_Done || st == cpu_Crashed) {
      fprintf(stderr, "simavr stopped (state %d)\n", st);
      exit(1);
    }
  }
}

/* Commands are at most 10 bytes: well inside simavr's 63-byte input FIFO. */
static void send_cmd(uint8_t type, const uint8_t *payload, size_t len)
{
  static uint16_t seq;
  uint8_t wire[OBSCTL_PROTO_MAX_WIRE_BYTES];
  size_t n = 0, i;
  if (obsctl_proto_encode(type, seq++, payload, len, wire, sizeof wire, &n) != OBSCTL_PROTO_OK) {
    exit(1);
  }
  for (i = 0; i < n; i++) {
    avr_raise_irq(uart_in, wire[i]);
  }
  run_cycles(avr->frequency / 100); /* 10 ms: handled and answered */
}

static int cmp_u32(const void *a, const void *b)
{
  const uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
  return x < y ? -1 : x > y;
}

int main(int argc, char **argv)
{
  static const char *names[] = OBSCTL_SCENARIO_NAMES;
  elf_firmware_t fw;
  uint32_t flags = 0;
  double seconds;
  avr_irq_t *tick_irq;
  avr_irq_t *rx_irq;
  uint16_t decimation;
  uint8_t s;
  uint32_t overruns_before = 0, drops_before = 0;
  if (argc < 2) {
    fprintf(stderr, "usage: %s ELF [SECONDS] [DECIMATION]\n", argv[0]);
    return 2;
  }
  seconds = argc > 2 ? atof(argv[2]) : 10.0;
  decimation = (uint16_t)(argc > 3 ? atoi(argv[3]) : 0);
  memset(&fw, 0, sizeof fw);
  if (elf_read_firmware(argv[1], &fw) != 0 || fw.mmcu[0] == 0) {
    fprintf(stderr, "cannot read %s (or it has no .mmcu section)\n", argv[1]);
    return 1;
  }
  avr = avr_make_mcu_by_name(fw.mmcu);
  avr_init(avr);
  avr_load_firmware(avr, &fw);
  avr_ioctl(avr, AVR_IOCTL_UART_GET_FLAGS('0'), &flags);
  flags &= ~(uint32_t)(AVR_UART_FLAG_POLL_SLEEP | AVR_UART_FLAG_STDIO);
  avr_ioctl(avr, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);
  avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT), on_uart_byte, NULL);
  uart_in = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT);
  tick_irq = avr_get_interrupt_irq(avr, TICK_VECTOR);
  rx_irq = avr_get_interrupt_irq(avr, RX_VECTOR);
  if (tick_irq == NULL || rx_irq == NULL) {
    fprintf(stderr, "no Timer1 compare or USART RX vector in simavr's %s\n", fw.mmcu);
    return 1;
  }
  avr_irq_register_notify(tick_irq + AVR_INT_IRQ_PENDING, on_tick_pending, NULL);
  avr_irq_register_notify(tick_irq + AVR_INT_IRQ_RUNNING, on_tick_running, NULL);
  avr_irq_register_notify(rx_irq + AVR_INT_IRQ_RUNNING, on_rx_running, NULL);
  obsctl_cobs_decoder_init(&dec, frame_buf, sizeof frame_buf);
  if (getenv("FW_BENCH_DUMP") != NULL) {
    dump = fopen(getenv("FW_BENCH_DUMP"), "w");
  }
  if (getenv("FW_BENCH_PROFILE") != NULL && (profile = fopen(getenv("FW_BENCH_PROFILE"), "w")) == NULL) {
    fprintf(stderr, "cannot write %s\n", getenv("FW_BENCH_PROFILE"));
    return 1;
  }

  printf("%s: %s at %u Hz, %.1f s per scenario\n", argv[1], fw.mmcu, (unsigned)fw.frequency, seconds);
  run_cycles(fw.frequency / 100);
  send_cmd(OBSCTL_PROTO_MSG_PING, NULL, 0);
  if (!have_dims) {
    fprintf(stderr, "no PING_REPLY\n");
    return 1;
  }
  if (decimation) {
    const uint8_t d[2] = {(uint8_t)decimation, (uint8_t)(decimation >> 8)};
    send_cmd(OBSCTL_PROTO_MSG_SET_DECIMATION, d, 2);
  }
  /* STATUS overruns and drops are totals since power-up (RESET keeps them): a scenario's
     are the difference from the STATUS after the one before. */
  printf("scenario  samples  min    median max    all-in    overruns drops gaps bad  bytes/s  line%%  step\n");
  for (s = 0; s < 4; s++) {
    avr_cycle_count_t t0;
    uint32_t bytes0;
    double rate, line;
    send_cmd(OBSCTL_PROTO_MSG_STOP, NULL, 0);
    send_cmd(OBSCTL_PROTO_MSG_SET_SCENARIO, &s, 1);
    scenario_now = s;
    send_cmd(OBSCTL_PROTO_MSG_RESET, NULL, 0);
    n_samples = 0;
    seq_gaps = bad_frames = 0;
    bytes0 = bytes_out;
    t0 = avr->cycle;
    send_cmd(OBSCTL_PROTO_MSG_START, NULL, 0);
    tick_all_in_max = tick_all_in_max_rx = ticks_timed = 0;
    memset(pc_cycles, 0, sizeof pc_cycles);
    memset(line_wait, 0, sizeof line_wait);
    line_free_seen = 0;
    timing_on = 1;
    run_cycles((uint64_t)(seconds * fw.frequency));
    timing_on = 0;
    if (profile != NULL) {
      size_t a;
      fprintf(profile, "# %u bytes %u samples %zu tick %u\n", (unsigned)s, (unsigned)(bytes_out - bytes0), n_samples,
              matches > 1 ? (unsigned)((double)(tick_matched - first_match) / (double)(matches - 1) + 0.5) : 0u);
      for (a = 0; a < sizeof pc_cycles / sizeof pc_cycles[0]; a++) {
        if (pc_cycles[a] != 0) {
          fprintf(profile, "%u 0x%zx %llu\n", (unsigned)s, 2 * a, (unsigned long long)pc_cycles[a]);
        }
        if (line_wait[a] != 0) {
          fprintf(profile, "W%u 0x%zx %llu\n", (unsigned)s, 2 * a, (unsigned long long)line_wait[a]);
        }
      }
    }
    rate = (bytes_out - bytes0) / ((double)(avr->cycle - t0) / fw.frequency);
    line = 100.0 * rate * 11.0 / 1e6; /* simavr: 11 bits a byte at 1 Mbaud */
    send_cmd(OBSCTL_PROTO_MSG_STOP, NULL, 0);
    got_status = 0;
    send_cmd(OBSCTL_PROTO_MSG_STATUS, NULL, 0);
    qsort(cycles, n_samples, sizeof cycles[0], cmp_u32);
    printf("%-9s %-8zu %-6u %-6u %-6u %-9u %-8u %-5u %-4u %-4u %-8.0f %-6.1f %u\n", names[s], n_samples,
           n_samples ? cycles[0] : 0, n_samples ? cycles[n_samples / 2] : 0, n_samples ? cycles[n_samples - 1] : 0,
           tick_all_in_max, got_status ? status.overruns - overruns_before : 0xFFFFFFFFu,
           got_status ? status.drops - drops_before : 0xFFFFFFFFu, seq_gaps, bad_frames, rate, line,
           got_status ? status.step : 0);
    if (got_status) {
      overruns_before = status.overruns;
      drops_before = status.drops;
    }
    if (got_status) {
      printf("          STATUS: min %u max %u cycles (%u in a step that received bytes), max rate %u Hz, crc_errors %u rx_errors %u, rx bytes %u dropped %u overruns %u, drops since power-up %u, last sample step %u (overruns %u drops %u)\n",
             status.min_cycles, status.max_cycles, status.max_cycles_rx, status.max_rate_hz, status.crc_errors,
             status.rx_errors, status.rx_bytes, status.rx_dropped, status.rx_overruns, status.drops, last_step,
             last_overruns, last_drops);
    }
    printf("          all-in (simavr, compare match to RETI) over the %u ticks streamed: worst %u cycles, %u in "
           "a tick that received bytes\n",
           ticks_timed, tick_all_in_max, tick_all_in_max_rx);
  }
  return 0;
}
