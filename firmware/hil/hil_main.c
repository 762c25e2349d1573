/*
  hil_main.c - the hardware-in-the-loop firmware (make -f Makefile.avr HIL=1): the
  observer and the controller only; the plant is integrated by the host
  (`obsctl hil`), which sends y and receives u over UART0.

  HIL timing (docs/hil.md; `obsctl simulate --hil` reproduces it on the host):
  the chip's Timer1 tick is the clock. At tick k the chip
    1. takes y_k, the HIL_Y for step k received since tick k-1; when it has not
       arrived, the tick is a missed deadline: counted, and the observer uses the
       last y received (held, as a sampled sensor whose new sample is late);
    2. computes u_k = -K xhat_k and queues HIL_U (step k, u_k, xhat_k, the step of
       the y it uses, the round trip of y_k in cycles, the cycles of step k-1, the
       missed count), the UART sending it at once;
    3. steps the observer: xhat_k+1 from xhat_k, u_k, y_k.
  The host, on u_k, integrates x_k+1 over one period with u_k held, samples y_k+1
  with the scenario's noise and sends it; it must arrive before tick k+1.
  The loop starts at the first tick after START and y_0; RESET goes back to xhat0
  and step 0 and waits for a new y_0 (obsctl hil sends STOP, RESET, START, y_0).

  The state lives in the normal firmware's obsctl_app (its loop record holds xhat,
  u, y and the step), so PING, START, STOP, RESET and STATUS are the normal
  firmware's handlers (obsctl_cmd.c, obsctl_link.c); only HIL_Y is handled here.
  SET_SCENARIO and SET_DECIMATION are accepted but do nothing here: the noise is the
  host's, and every step answers.

  Frames are handled as soon as their last byte is popped, so the round trip measured
  is the link's and the host's, not a queue's.
*/
#include <avr/interrupt.h>
#include <stddef.h>

#include "loop/obsctl_loop_halves.h"
#include "obsctl_app.h"
#include "obsctl_cmd.h"
#include "obsctl_fw_config.h"
#include "obsctl_link.h"
#include "obsctl_tick.h"
#include "obsctl_uart.h"

_Static_assert(OBSCTL_HIL_FITS(OBSCTL_N, OBSCTL_M, OBSCTL_P), "HIL frames of this plant do not fit one frame");
_Static_assert(OBSCTL_HIL_U_WIRE_BYTES(OBSCTL_N, OBSCTL_M) <= OBSCTL_FW_SLOT_BYTES, "a HIL_U must fit a TX slot");
_Static_assert(OBSCTL_HIL_Y_WIRE_BYTES(OBSCTL_P) <= OBSCTL_FW_RX_RING_BYTES, "a HIL_Y must fit the RX ring");

static const obsctl_proto_dims_t dims = {OBSCTL_N, OBSCTL_M, OBSCTL_P};

static uint8_t rx_buf[OBSCTL_FW_MAX2(OBSCTL_PROTO_MAX_CMD_FRAME_BYTES, OBSCTL_HIL_Y_FRAME_BYTES(OBSCTL_P))];

/* Step the held y (rec->y of the current record) belongs to; none at power-up. */
static uint32_t y_step = UINT32_MAX;
/* Cycles from the tick of step y_step-1 to the HIL_Y decoded, and whether that was
   before the tick of step y_step (a y decoded later is held, not fresh: its tick may
   have run already, or be running late because the decode delayed it). */
static uint32_t y_cycles;
static uint8_t y_in_time;
/* Ticks whose y had not arrived, since power-up. */
static uint32_t missed;
/* Tick of the step that ran last, and its cycles (tick to observer done). */
static uint16_t prev_tick;
static uint32_t prev_cycles;

static obsctl_loop_record_t *current(void)
{
  return obsctl_loop_now(&obsctl_app.loop);
}

static void take_y(const obsctl_proto_frame_t *f)
{
  obsctl_loop_record_t *r = current();
  float y[OBSCTL_P];
  obsctl_proto_hil_y_t h;
  uint8_t i;
  h.y = y;
  if (obsctl_proto_decode_hil_y(f, &dims, &h) != OBSCTL_PROTO_OK) {
    obsctl_link_nak(f->type, f->seq, OBSCTL_PROTO_NAK_BAD_LENGTH);
    return;
  }
  /* y for the coming tick, or a late one still newer than the held y (a held y
     from before a RESET has a step ahead of the loop); anything else is ignored. */
  if (h.step > r->step || (h.step != r->step && y_step <= r->step && y_step >= h.step)) {
    return;
  }
  for (i = 0; i < OBSCTL_P; i++) {
    r->y[i] = y[i];
  }
  y_step = h.step;
  y_cycles = h.step == 0 ? 0u : obsctl_tick_cycles_since(prev_tick);
  y_in_time = (uint8_t)(h.step == r->step && y_cycles < OBSCTL_TICK_CYCLES);
}

/* Replies are only described by the command handler (obsctl_link.h); this firmware has
   slack enough at its rates to pack and stuff one whole as soon as the link can take it. */
static void send_replies(void)
{
  while (obsctl_link_pending() && obsctl_link_stuff(255)) {
  }
  obsctl_uart_tx_grant(255);
}

static void frame(void)
{
  obsctl_proto_frame_t f;
  const uint8_t ok = obsctl_proto_parse(rx_buf, obsctl_app.rx.len, &f) == OBSCTL_PROTO_OK;
  if (ok && f.type == OBSCTL_PROTO_MSG_HIL_Y) {
    take_y(&f);
  } else {
    if (ok && f.type == OBSCTL_PROTO_MSG_RESET) {
      y_step = UINT32_MAX; /* wait for a new y_0 */
    }
    obsctl_cmd_frame(rx_buf, obsctl_app.rx.len);
    send_replies();
  }
}

static void poll_rx(void)
{
  uint8_t b;
  if (obsctl_link_pending()) {
    send_replies();
  }
  if (obsctl_uart_rx_pop(&b)) {
    const uint8_t ev = obsctl_cobs_decoder_feed(&obsctl_app.rx, b);
    if (ev == OBSCTL_COBS_DEC_FRAME) {
      frame();
    } else if (ev != OBSCTL_COBS_DEC_NONE) {
      obsctl_cmd_dropped(ev);
      send_replies();
    }
  }
}

static void send_u(const obsctl_loop_record_t *r, uint8_t fresh)
{
  uint8_t *slot = obsctl_uart_tx_claim(0);
  const uint16_t seq = obsctl_app.tx_seq++;
  size_t len = 0;
  obsctl_proto_hil_u_t h;
  if (slot == NULL) {
    obsctl_app.drops++;
    return;
  }
  h.step = r->step;
  /* obsctl_real is float on the AVR: the record's arrays are the wire's f32. */
  h.u = (float *)r->u;
  h.xhat = (float *)r->xhat;
  h.y_step = y_step;
  h.y_cycles = fresh ? y_cycles : 0u;
  h.cycles = prev_cycles;
  h.missed = missed;
  if (obsctl_proto_encode_hil_u(seq, &dims, &h, slot, OBSCTL_FW_SLOT_BYTES, &len) == OBSCTL_PROTO_OK) {
    obsctl_uart_tx_commit((uint8_t)len);
    obsctl_uart_tx_grant(255);
  }
}

static void step(uint16_t now)
{
  obsctl_loop_record_t *r = current();
  obsctl_loop_record_t *next = obsctl_loop_after(&obsctl_app.loop);
  obsctl_real bu[OBSCTL_N];
  const uint8_t fresh = (uint8_t)(y_step == r->step && y_in_time);
  uint32_t cycles;
  uint8_t i;
  if (!fresh) {
    missed++;
  }
  obsctl_hot_control(r->xhat, r->u);
  send_u(r, fresh);
  obsctl_hot_dt_bu(r->u, bu);
  obsctl_loop_observe(r->xhat, r->u, bu, r->y, next->xhat);
  for (i = 0; i < OBSCTL_P; i++) {
    next->y[i] = r->y[i]; /* held until the next y arrives */
  }
  next->step = r->step + 1u;
  obsctl_loop_advance(&obsctl_app.loop);
  prev_tick = now;
  cycles = obsctl_tick_cycles_since(now);
  prev_cycles = cycles;
  if (cycles < obsctl_app.min_cycles) {
    obsctl_app.min_cycles = cycles;
  }
  if (cycles > obsctl_app.max_cycles) {
    obsctl_app.max_cycles = cycles;
  }
}

int main(void)
{
  uint16_t last;

  obsctl_loop_init(&obsctl_app.loop);
  obsctl_app.decimation = 1;
  obsctl_app_reset_loop();
  obsctl_app.running = 0;
  obsctl_cobs_decoder_init(&obsctl_app.rx, rx_buf, sizeof rx_buf);
  obsctl_uart_init();
  obsctl_tick_init();
  last = obsctl_tick_count();
  sei();

  for (;;) {
    uint16_t now;
    const obsctl_loop_record_t *r;
    while ((now = obsctl_tick_count()) == last) {
      poll_rx();
    }
    r = current();
    /* Running once START and y_0 are in (RESET sends the step back to 0). */
    if (obsctl_app.running && (r->step > 0 || y_step == 0)) {
      /* A tick that came while the last step still ran: counted, not run twice. */
      obsctl_app.overruns += (uint16_t)(now - last - 1u);
      step(now);
    }
    last = now;
  }
}
