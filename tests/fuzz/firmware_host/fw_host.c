/* fw_host.c - see fw_host.h */
#include "fw_host.h"

#include <string.h>

#include "obsctl_app.h"
#include "obsctl_cmd.h"
#include "obsctl_fw_config.h"
#include "obsctl_link.h"
#include "obsctl_uart.h"

/* What obsctl_tick.c and obsctl_uart.c define on the chip. */
volatile uint16_t obsctl_tick_ticks;
volatile uint8_t obsctl_uart_rx_step_budget = OBSCTL_FW_RX_STEP_BYTES;
volatile uint8_t obsctl_host_ucsr0b;
static uint32_t rx_taken;

/* One TX slot, sent whole at commit: a line of infinite speed. */
static uint8_t slot[OBSCTL_FW_SLOT_BYTES];
static uint8_t sent[4096];
static size_t sent_len;

void obsctl_uart_init(void) {}

uint8_t *obsctl_uart_tx_claim(uint8_t reserve)
{
  (void)reserve;
  return slot;
}

void obsctl_uart_tx_commit(uint8_t len)
{
  if (len > sizeof slot || sent_len + len > sizeof sent) {
    /* Only a reply per byte received is ever pending: the caller drains after each. */
    __builtin_trap();
  }
  memcpy(sent + sent_len, slot, len);
  sent_len += len;
}

/* Replies go to the same capture as the slots: in order, the caller drains after each. */
uint8_t *obsctl_uart_tx_claim_reply(void)
{
  return slot;
}

void obsctl_uart_tx_commit_reply(uint8_t len)
{
  obsctl_uart_tx_commit(len);
  obsctl_uart_tx_reply_coming = 0;
}

volatile uint8_t obsctl_uart_tx_reply_coming;

/* No quiet window (the HIL firmware's setting, obsctl_uart.h): a slot is held only while a
   reply is on its way. */
uint8_t obsctl_uart_tx_slots_held(void)
{
  return obsctl_uart_tx_reply_coming;
}
/* The polled firmware's reply interrupt: the line here sends everything at commit. */
void obsctl_uart_tx_hurry(void) {}
uint8_t obsctl_uart_rx_waiting(void)
{
  return 0;
}

void obsctl_uart_tx_poll(void) {}
void obsctl_uart_tx_service(void) {}
void obsctl_uart_tx_grant(uint8_t bytes) { (void)bytes; }
uint8_t obsctl_uart_rx_pop(uint8_t *b)
{
  (void)b;
  return 0;
}

/* Every byte is taken as it arrives: none dropped, no overrun. */
void obsctl_uart_rx_counts(uint32_t *taken, uint32_t *dropped, uint32_t *overruns)
{
  *taken = rx_taken;
  *dropped = 0;
  *overruns = 0;
}

static uint8_t rx_buf[OBSCTL_PROTO_MAX_CMD_FRAME_BYTES];

void fw_host_power_up(void)
{
  /* The link's and the handler's own statics carry over; they are idle between bytes. */
  memset(&obsctl_app, 0, sizeof obsctl_app);
  obsctl_loop_init(&obsctl_app.loop);
  obsctl_app.decimation = OBSCTL_DECIMATION;
  obsctl_app_reset_loop();
  obsctl_app.running = OBSCTL_FW_AUTOSTART;
  obsctl_cobs_decoder_init(&obsctl_app.rx, rx_buf, sizeof rx_buf);
  sent_len = 0;
  rx_taken = 0;
}

uint8_t fw_host_receive(uint8_t byte)
{
  const uint8_t ev = obsctl_cobs_decoder_feed(&obsctl_app.rx, byte);
  rx_taken++;
  if (ev == OBSCTL_COBS_DEC_NONE) {
    return ev;
  }
  if (!obsctl_link_reply_free()) {
    __builtin_trap(); /* the last reply was not sent: cannot happen with this line */
  }
  if (ev == OBSCTL_COBS_DEC_FRAME) {
    obsctl_cmd_frame(rx_buf, obsctl_app.rx.len);
  } else {
    obsctl_cmd_dropped(ev);
  }
  while (obsctl_link_stuff(OBSCTL_FW_STUFF_CHUNK_BYTES * 4u)) {
  }
  return ev;
}

fw_host_state_t fw_host_state(void)
{
  fw_host_state_t s;
  s.running = obsctl_app.running;
  s.scenario = obsctl_app.loop.noise.scenario;
  s.request = obsctl_app.request;
  s.decimation = obsctl_app.decimation;
  s.crc_errors = obsctl_app.crc_errors;
  return s;
}

size_t fw_host_take_sent(uint8_t *out, size_t cap)
{
  const size_t n = sent_len < cap ? sent_len : cap;
  memcpy(out, sent, n);
  memmove(sent, sent + n, sent_len - n);
  sent_len -= n;
  return n;
}

uint8_t fw_host_scenario_count(void) { return OBSCTL_SCENARIO_COUNT; }
uint8_t fw_host_n(void) { return OBSCTL_N; }
uint8_t fw_host_m(void) { return OBSCTL_M; }
uint8_t fw_host_p(void) { return OBSCTL_P; }
