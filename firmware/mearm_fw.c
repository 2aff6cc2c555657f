/* mearm-twin firmware for the Arduino Uno (ATmega328P, 16 MHz).
 *
 * Five servos on PD2..PD6 (Uno pins D2..D6), one after another in a 20 ms
 * frame, each pulse timed by the Timer1 compare-A interrupt in CTC mode
 * (prescaler 8: 0.5 us ticks; no hardware PWM mode). The host speaks
 * src/protocol/protocol.h over the UART at 115200 baud.
 *
 * Safety: no pulses until the host has sent a SET_JOINTS and then ARM;
 * every pulse clamped to its joint's limits whatever the host sends; the
 * applied pulse slews toward the target at most MEARM_SLEW_US per frame;
 * MEARM_HOLD_MS without a valid frame holds (flag HOLDING), MEARM_DETACH_MS
 * stops the pulses (flag DETACHED, needs ARM again); ESTOP stops them until
 * reset; the watchdog (250 ms) resets a stalled loop; HELLO reports why the
 * chip last reset (MCUSR). */
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>
#include <avr/wdt.h>
#include <stdint.h>

#include "protocol/protocol.h"

#ifndef F_CPU
#define F_CPU 16000000UL
#endif
#ifndef MEARM_HOLD_MS
#define MEARM_HOLD_MS 250
#endif
#ifndef MEARM_DETACH_MS
#define MEARM_DETACH_MS 2000
#endif
#ifndef MEARM_SLEW_US
#define MEARM_SLEW_US 80 /* per 20 ms frame: 4000 us/s, about 400 deg/s at 10 us/deg */
#endif
#ifndef MEARM_STATE_EVERY_FRAMES
#define MEARM_STATE_EVERY_FRAMES 5 /* a STATE every 100 ms */
#endif
#define MEARM_FIRMWARE_VERSION 0x0100u
#define FRAME_TICKS 40000u /* 20 ms at 0.5 us */

/* Per-joint pulse limits (base, shoulder, elbow, gripper pitch, gripper). */
static const uint16_t kMinUs[MEARM_JOINTS] = {600, 600, 600, 700, 900};
static const uint16_t kMaxUs[MEARM_JOINTS] = {2400, 2400, 2400, 2300, 2100};

/* The reset cause, saved before anything clears it (MCUSR). */
uint8_t mcusr_at_reset __attribute__((section(".noinit")));
void save_reset_cause(void) __attribute__((naked, used, section(".init3")));
void save_reset_cause(void) {
  mcusr_at_reset = MCUSR;
  MCUSR = 0;
  wdt_disable();
}

/* Shared with the Timer1 ISR. */
static volatile uint16_t applied_us[MEARM_JOINTS];
static volatile uint8_t pulses_on;   /* armed and attached */
static volatile uint16_t frames;     /* 20 ms frames since reset (wraps) */
static volatile int8_t channel = -1; /* the pulse now timed, or -1 in the gap */
static volatile uint8_t next_bits;   /* the servo pins of PORTD after the coming compare */
static volatile uint16_t gap_ticks = FRAME_TICKS;

/* UART receive: two frame buffers, so that the main loop decodes one while
 * the interrupt fills the other, without interrupts off. */
static volatile uint8_t rx_buf[2][MEARM_MAX_FRAME];
static volatile uint8_t rx_len[2], rx_full[2];
static volatile uint8_t rx_w, rx_overflow;
static uint8_t rx_r;

static uint16_t target_us[MEARM_JOINTS];
static uint8_t have_target, armed, estop, holding, detached;
static uint16_t last_valid_frame;
static volatile uint16_t crc_errors, overrun_errors, framing_errors;
static uint8_t tx_seq;

#define SERVO_PINS 0x7Cu
#define SERVO_BIT(c) ((uint8_t)(1u << (2 + (c))))

/* Every edge is written a fixed EDGE_DELAY_TICKS after its compare match
 * (TCNT1 restarts from 0 at the match, so it counts the time since), from a
 * value made ready by the last one: however long another interrupt kept
 * this one waiting (the UART's, at most about 3 us with the prologue), every
 * edge is late by the same amount and each pulse is exactly its compare
 * interval, to a tick (0.5 us). */
#define EDGE_DELAY_TICKS 12u /* 6 us */
ISR(TIMER1_COMPA_vect) {
  while (TCNT1L < EDGE_DELAY_TICKS) {
  }
  PORTD = (uint8_t)((PORTD & (uint8_t)~SERVO_PINS) | next_bits);
  if (++channel < MEARM_JOINTS) { /* pulse `channel` has just begun */
    const uint16_t ticks = (uint16_t)(applied_us[channel] * 2u);
    OCR1A = ticks - 1;
    gap_ticks -= ticks;
    next_bits = (channel + 1 < MEARM_JOINTS && pulses_on) ? SERVO_BIT(channel + 1) : 0;
  } else { /* the rest of the 20 ms frame has just begun */
    OCR1A = gap_ticks - 1;
    gap_ticks = FRAME_TICKS;
    channel = -1;
    ++frames;
    next_bits = pulses_on ? SERVO_BIT(0) : 0;
  }
}

/* Interrupts back on once the byte is read, so that a servo edge never
 * waits behind this one. */
ISR(USART_RX_vect) {
  const uint8_t status = UCSR0A;
  const uint8_t byte = UDR0;
  sei();
  if (status & (1u << FE0)) ++framing_errors;
  if (status & (1u << DOR0)) ++overrun_errors;
  const uint8_t w = rx_w;
  if (byte == 0) {
    if (rx_overflow) {
      ++overrun_errors;
      rx_overflow = 0;
      rx_len[w] = 0;
    } else if (rx_len[w] > 0) {
      if (rx_full[w ^ 1u]) { /* the main loop has not taken the last one: drop this */
        ++overrun_errors;
        rx_len[w] = 0;
      } else {
        rx_full[w] = 1;
        rx_w = (uint8_t)(w ^ 1u);
        rx_len[w ^ 1u] = 0;
      }
    }
    return;
  }
  if (rx_len[w] < MEARM_MAX_FRAME) rx_buf[w][rx_len[w]++] = byte;
  else rx_overflow = 1;
}

/* Transmit ring: send() queues and returns, the UDRE interrupt drains it,
 * so a 38-byte STATE (3.3 ms on the wire) never keeps the loop from taking
 * the next received frame. */
#define TX_RING 128u /* a power of two: three STATEs */
static volatile uint8_t tx_buf[TX_RING];
static volatile uint8_t tx_head, tx_tail; /* head: the loop's next write; tail: the interrupt's next byte */

/* Interrupts back on at once, and left on to the end (the epilogue too): a
 * servo edge never waits behind a byte. The UDRE interrupt is off while the
 * byte is written; turned back on it may enter again at once, but only once
 * (the data register is then full). The loop never runs inside an interrupt,
 * so tx_head is stable here. */
ISR(USART_UDRE_vect) {
  UCSR0B &= (uint8_t)~(1u << UDRIE0);
  sei();
  const uint8_t t = tx_tail;
  UDR0 = tx_buf[t];
  const uint8_t next = (uint8_t)((t + 1u) & (TX_RING - 1u));
  tx_tail = next;
  if (next != tx_head) UCSR0B |= (uint8_t)(1u << UDRIE0);
}

static void uart_put(uint8_t b) {
  const uint8_t h = tx_head;
  const uint8_t next = (uint8_t)((h + 1u) & (TX_RING - 1u));
  while (next == tx_tail) { /* full: the interrupt is draining it */
  }
  tx_buf[h] = b;
  cli();
  tx_head = next;
  UCSR0B |= (uint8_t)(1u << UDRIE0);
  sei();
}

static void send(uint8_t type, const uint8_t* payload, uint8_t length) {
  uint8_t frame[MEARM_MAX_FRAME];
  const size_t n = mearm_frame_encode(type, tx_seq++, payload, length, frame, sizeof frame);
  for (size_t i = 0; i < n; ++i) uart_put(frame[i]);
}

static void send_hello(void) {
  mearm_hello h;
  uint8_t payload[MEARM_MAX_PAYLOAD];
  h.protocol_version = MEARM_PROTOCOL_VERSION;
  h.firmware_version = MEARM_FIRMWARE_VERSION;
  h.joint_count = MEARM_JOINTS;
  for (uint8_t i = 0; i < MEARM_JOINTS; ++i) h.pulse_min_us[i] = kMinUs[i], h.pulse_max_us[i] = kMaxUs[i];
  h.reset_cause = mcusr_at_reset;
  send(MEARM_MSG_HELLO, payload, mearm_hello_pack(&h, payload));
}

static void send_ack(uint8_t type, uint8_t seq, uint8_t status, uint8_t mask) {
  mearm_ack a;
  uint8_t payload[MEARM_ACK_BYTES];
  a.seq = seq;
  a.status = status;
  a.clamped_mask = mask;
  send(type, payload, mearm_ack_pack(&a, payload));
}

/* A 16-bit variable the interrupts write, read whole (interrupts off for
 * a few cycles only). */
static uint16_t read16(volatile uint16_t* v) {
  uint16_t x;
  cli();
  x = *v;
  sei();
  return x;
}

static uint16_t frames_now(void) { return read16(&frames); }

static void send_state(void) {
  mearm_state s;
  uint8_t payload[MEARM_STATE_BYTES];
  for (uint8_t i = 0; i < MEARM_JOINTS; ++i) s.applied_us[i] = read16(&applied_us[i]);
  s.crc_errors = read16(&crc_errors);
  s.overrun_errors = read16(&overrun_errors);
  s.framing_errors = read16(&framing_errors);
  s.flags = (uint8_t)((armed ? MEARM_FLAG_ARMED : 0) | (holding ? MEARM_FLAG_HOLDING : 0) |
                      (detached ? MEARM_FLAG_DETACHED : 0) | (estop ? MEARM_FLAG_ESTOP : 0));
  send(MEARM_MSG_STATE, payload, mearm_state_pack(&s, payload));
}

static void set_pulses(uint8_t on) {
  cli();
  pulses_on = on;
  sei();
}

static void handle(const mearm_packet* p) {
  last_valid_frame = frames_now();
  holding = 0;
  switch (p->type) {
    case MEARM_MSG_HELLO:
      send_hello();
      break;
    case MEARM_MSG_SET_JOINTS: {
      mearm_set_joints s;
      uint8_t mask = 0;
      if (!mearm_set_joints_unpack(p, &s)) {
        send_ack(MEARM_MSG_NACK, p->seq, MEARM_STATUS_BAD_PAYLOAD, 0);
        break;
      }
      for (uint8_t i = 0; i < MEARM_JOINTS; ++i) {
        uint16_t v = s.pulse_us[i];
        if (v < kMinUs[i]) v = kMinUs[i], mask |= (uint8_t)(1u << i);
        if (v > kMaxUs[i]) v = kMaxUs[i], mask |= (uint8_t)(1u << i);
        target_us[i] = v;
      }
      if (!have_target) { /* the first target is where the pulses start: no jump on ARM */
        cli();
        for (uint8_t i = 0; i < MEARM_JOINTS; ++i) applied_us[i] = target_us[i];
        sei();
      }
      have_target = 1;
      send_ack(MEARM_MSG_ACK, p->seq, !armed ? MEARM_STATUS_NOT_ARMED : mask ? MEARM_STATUS_CLAMPED : MEARM_STATUS_OK,
               mask);
      break;
    }
    case MEARM_MSG_ARM:
      if (estop) {
        send_ack(MEARM_MSG_NACK, p->seq, MEARM_STATUS_ESTOPPED, 0);
      } else if (!have_target) {
        send_ack(MEARM_MSG_NACK, p->seq, MEARM_STATUS_NO_TARGET, 0);
      } else {
        armed = 1;
        detached = 0;
        set_pulses(1);
        send_ack(MEARM_MSG_ACK, p->seq, MEARM_STATUS_OK, 0);
      }
      break;
    case MEARM_MSG_DISARM:
      armed = 0;
      set_pulses(0);
      send_ack(MEARM_MSG_ACK, p->seq, MEARM_STATUS_OK, 0);
      break;
    case MEARM_MSG_ESTOP:
      estop = 1;
      armed = 0;
      set_pulses(0);
      send_ack(MEARM_MSG_ACK, p->seq, MEARM_STATUS_OK, 0);
      break;
#ifdef MEARM_TEST_HOOKS
    case 0x7F: /* tests only: stall the loop until the watchdog resets the chip */
      for (;;) {
      }
#endif
    default:
      send_ack(MEARM_MSG_NACK, p->seq, MEARM_STATUS_UNKNOWN_TYPE, 0);
  }
}

/* Once a frame: slew the applied pulses, watch the link. */
static void on_frame(void) {
  const uint16_t since_ms = (uint16_t)((uint16_t)(frames_now() - last_valid_frame) * 20u);
  if (armed && since_ms >= MEARM_DETACH_MS) {
    armed = 0;
    detached = 1;
    holding = 0;
    set_pulses(0);
  } else if (armed && since_ms >= MEARM_HOLD_MS) {
    holding = 1;
  }
  if (armed && !holding) {
    for (uint8_t i = 0; i < MEARM_JOINTS; ++i) {
      uint16_t a = applied_us[i];
      const uint16_t t = target_us[i];
      if (t > a) a = (uint16_t)(t - a > MEARM_SLEW_US ? a + MEARM_SLEW_US : t);
      else if (t < a) a = (uint16_t)(a - t > MEARM_SLEW_US ? a - MEARM_SLEW_US : t);
      cli();
      applied_us[i] = a;
      sei();
    }
  }
}

int main(void) {
  for (uint8_t i = 0; i < MEARM_JOINTS; ++i) applied_us[i] = 1500;
  DDRD |= SERVO_PINS; /* PD2..PD6 out, low */
  PORTD &= (uint8_t)~SERVO_PINS;
  /* UART 115200 8N1, double speed (UBRR 16: 2.1% error). */
  UCSR0A = (uint8_t)(1u << U2X0);
  UBRR0H = 0;
  UBRR0L = 16;
  UCSR0B = (uint8_t)((1u << RXEN0) | (1u << TXEN0) | (1u << RXCIE0));
  UCSR0C = (uint8_t)((1u << UCSZ01) | (1u << UCSZ00));
  /* Timer1 CTC on OCR1A, prescaler 8. */
  TCCR1A = 0;
  TCCR1B = (uint8_t)((1u << WGM12) | (1u << CS11));
  OCR1A = FRAME_TICKS - 1;
  TIMSK1 = (uint8_t)(1u << OCIE1A);
  wdt_enable(WDTO_250MS);
  sei();
  send_hello();

  uint16_t last_frame = frames_now();
  uint8_t state_countdown = MEARM_STATE_EVERY_FRAMES;
  set_sleep_mode(SLEEP_MODE_IDLE); /* timers and the UART run on; any interrupt wakes */
  for (;;) {
    wdt_reset();
    /* Nothing to do: idle until the next interrupt (a servo edge at least
     * every 17 ms, well inside the 250 ms watchdog). sei; sleep is atomic. */
    cli();
    if (!rx_full[rx_r] && frames == last_frame) {
      sleep_enable();
      sei();
      sleep_cpu();
      sleep_disable();
    }
    sei();
    if (rx_full[rx_r]) {
      mearm_packet p;
      mearm_decode_status s;
      uint8_t frame[MEARM_MAX_FRAME];
      const uint8_t n = rx_len[rx_r];
      for (uint8_t i = 0; i < n; ++i) frame[i] = rx_buf[rx_r][i]; /* the interrupt leaves a full buffer alone */
      rx_full[rx_r] = 0;
      rx_r ^= 1u;
      s = mearm_frame_decode(frame, n, &p);
      if (s == MEARM_DECODE_OK) {
        handle(&p);
      } else {
        cli(); /* the RX interrupt counts too */
        if (s == MEARM_DECODE_BAD_CRC) ++crc_errors;
        else ++framing_errors;
        sei();
      }
    }
    const uint16_t now = frames_now();
    if (now != last_frame) {
      last_frame = now;
      on_frame();
      if (--state_countdown == 0) {
        state_countdown = MEARM_STATE_EVERY_FRAMES;
        if (have_target) send_state();
      }
    }
  }
}
