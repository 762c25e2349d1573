/*
  step_cycles.c - the bare cost of obsctl_loop_step on the AVR, no interrupts: Timer1
  at prescaler 1 around each of 10,000 steps per scenario, printed on UART0 (simavr
  echoes it). Also one table sin, one noise sine, a float multiply and add, and with the
  fixed-point step (firmware.arithmetic = "fixed") one fixed sine and one multiply-add.
  make -f Makefile.avr step-cycles
*/
#include "bench_io.h"
#include "loop/obsctl_loop.h"
#include "obsctl_fw_config.h"
static obsctl_loop_t loop;
volatile float sink;
int main(void) {
  bench_start();
  /* The numbers this build's budget is judged by (obsctl step-budget reads them here). */
  printf("budget rate_hz %lu f_cpu %lu share_percent %lu latency_cycles %lu rx_burst_cycles %lu\n",
         (unsigned long)OBSCTL_RATE_HZ, (unsigned long)F_CPU, (unsigned long)OBSCTL_FW_STEP_SHARE_PERCENT,
         (unsigned long)OBSCTL_FW_STEP_LATENCY_CYCLES, (unsigned long)OBSCTL_FW_STEP_RX_BURST_CYCLES);
  obsctl_loop_init(&loop);
  for (uint8_t s = 0; s < 4; s++) {
    obsctl_loop_set_scenario(&loop, s);
    obsctl_loop_reset(&loop);
    uint16_t mn = 65535, mx = 0; uint32_t sum = 0;
    for (int k = 0; k < 10000; k++) {
      TCNT1 = 0;
      obsctl_loop_step(&loop);
      uint16_t t = TCNT1;
      if (t < mn) {
        mn = t;
      }
      if (t > mx) {
        mx = t;
      }
      sum += t;
    }
    printf("scenario %u min %u max %u mean %lu\n", s, mn, mx, sum / 10000);
  }
  TCNT1 = 0; sink = obsctl_sin_table(0.7f); uint16_t t = TCNT1; printf("sin_table %u\n", t);
  TCNT1 = 0; sink = obsctl_sin_turns24(12345678); t = TCNT1; printf("sin_turns %u\n", t);
  volatile float a = 1.2345f, b = 2.345f;
  TCNT1 = 0; sink = a * b; t = TCNT1; printf("mul %u\n", t);
  TCNT1 = 0; sink = a + b; t = TCNT1; printf("add %u\n", t);
#if OBSCTL_LOOP_FIXED
  static volatile int32_t fv = 123456789, facc = -42;
  printf("arithmetic fixed\n");
  TCNT1 = 0; facc = obsctl_fx_sin_turns((uint32_t)fv); t = TCNT1; printf("fx_sin %u\n", t);
  TCNT1 = 0; facc = obsctl_fx_mac(facc, (const int32_t *)&fv, 40000u); t = TCNT1; printf("fx_mac %u\n", t);
#else
  printf("arithmetic float\n");
#endif
  bench_end();
}
