/* The serial protocol between the host and the arm's firmware: one header,
 * included by both (C99 for avr-gcc, C++ for the host), no allocation.
 *
 * On the wire a frame is COBS(packet) followed by a 0x00 delimiter, so a
 * receiver resynchronises at the next 0x00 after any corruption. A packet:
 *
 *   version u8 | type u8 | seq u8 | length u8 | payload[length] | crc u16 (LE)
 *
 * The CRC is CRC-16/MCRF4XX (MAVLink's X.25: reflected 0x1021, init 0xFFFF,
 * no final xor; avr-libc's _crc_ccitt_update) over version..payload.
 * Multi-byte fields are little-endian. Pulses are microseconds. */
#ifndef MEARM_PROTOCOL_PROTOCOL_H_
#define MEARM_PROTOCOL_PROTOCOL_H_

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

enum {
  MEARM_PROTOCOL_VERSION = 1,
  MEARM_JOINTS = 5,
  MEARM_MAX_PAYLOAD = 32,
  MEARM_HEADER_BYTES = 4,
  MEARM_CRC_BYTES = 2,
  MEARM_MAX_PACKET = MEARM_HEADER_BYTES + MEARM_MAX_PAYLOAD + MEARM_CRC_BYTES,
  /* COBS adds one byte per 254 and the delimiter one more. */
  MEARM_MAX_FRAME = MEARM_MAX_PACKET + MEARM_MAX_PACKET / 254 + 2
};

/* Message types. */
enum {
  MEARM_MSG_HELLO = 1,      /* firmware → host, after reset and on request */
  MEARM_MSG_ARM = 2,        /* host → firmware: start pulses at the last SET_JOINTS (or hold) */
  MEARM_MSG_DISARM = 3,     /* host → firmware: stop pulses */
  MEARM_MSG_ESTOP = 4,      /* host → firmware: stop pulses, refuse ARM until reset */
  MEARM_MSG_SET_JOINTS = 5, /* host → firmware: 5 pulses */
  MEARM_MSG_ACK = 6,        /* firmware → host */
  MEARM_MSG_NACK = 7,       /* firmware → host */
  MEARM_MSG_STATE = 8       /* firmware → host, periodically */
};

/* What decoding a frame can find. */
typedef enum {
  MEARM_DECODE_OK = 0,
  MEARM_DECODE_EMPTY = 1,       /* no bytes before the delimiter */
  MEARM_DECODE_BAD_COBS = 2,    /* a code byte points past the end, or a 0x00 inside */
  MEARM_DECODE_TOO_SHORT = 3,   /* fewer bytes than a header and a CRC */
  MEARM_DECODE_BAD_LENGTH = 4,  /* length field disagrees with the bytes received */
  MEARM_DECODE_BAD_CRC = 5,
  MEARM_DECODE_BAD_VERSION = 6,
  MEARM_DECODE_TOO_LONG = 7     /* more than MEARM_MAX_PACKET bytes */
} mearm_decode_status;

typedef struct {
  uint8_t version, type, seq, length;
  uint8_t payload[MEARM_MAX_PAYLOAD];
} mearm_packet;

/* CRC-16/MCRF4XX, one byte at a time (bit-for-bit avr-libc's _crc_ccitt_update). */
static inline uint16_t mearm_crc16_update(uint16_t crc, uint8_t byte) {
  uint8_t d = (uint8_t)(byte ^ (uint8_t)(crc & 0xFFu));
  d = (uint8_t)(d ^ (uint8_t)(d << 4));
  return (uint16_t)((((uint16_t)d << 8) | (uint8_t)(crc >> 8)) ^ (uint8_t)(d >> 4) ^ ((uint16_t)d << 3));
}

static inline uint16_t mearm_crc16(const uint8_t* data, size_t n) {
  uint16_t crc = 0xFFFFu;
  for (size_t i = 0; i < n; ++i) crc = mearm_crc16_update(crc, data[i]);
  return crc;
}

/* COBS-encodes n bytes into dst (capacity cap), without the delimiter.
 * Returns the encoded size, or 0 when cap is under n + n / 254 + 1. */
static inline size_t mearm_cobs_encode(const uint8_t* src, size_t n, uint8_t* dst, size_t cap) {
  size_t out = 1, code_at = 0;
  uint8_t code = 1;
  if (cap < n + n / 254 + 1) return 0;
  for (size_t i = 0; i < n; ++i) {
    if (src[i] == 0) {
      dst[code_at] = code;
      code_at = out++;
      code = 1;
    } else {
      dst[out++] = src[i];
      if (++code == 0xFF && i + 1 < n) { /* a full block; none starts after the last byte */
        dst[code_at] = code;
        code_at = out++;
        code = 1;
      }
    }
  }
  dst[code_at] = code;
  return out;
}

/* Decodes n COBS bytes (no delimiter) into dst (capacity cap). Returns the
 * decoded size, or -1 on malformed input or when dst is too small. */
static inline long mearm_cobs_decode(const uint8_t* src, size_t n, uint8_t* dst, size_t cap) {
  size_t in = 0, out = 0;
  while (in < n) {
    const uint8_t code = src[in++];
    if (code == 0) return -1;
    for (uint8_t k = 1; k < code; ++k) {
      if (in >= n || src[in] == 0 || out >= cap) return -1;
      dst[out++] = src[in++];
    }
    if (code != 0xFF && in < n) {
      if (out >= cap) return -1;
      dst[out++] = 0;
    }
  }
  return (long)out;
}

/* Builds a whole frame (COBS packet + 0x00) into out (capacity cap, at least
 * MEARM_MAX_FRAME is always enough). Returns its size, or 0 when length is
 * over MEARM_MAX_PAYLOAD or out is too small. */
static inline size_t mearm_frame_encode(uint8_t type, uint8_t seq, const uint8_t* payload, uint8_t length,
                                        uint8_t* out, size_t cap) {
  uint8_t packet[MEARM_MAX_PACKET];
  size_t n = 0, encoded;
  uint16_t crc;
  if (length > MEARM_MAX_PAYLOAD) return 0;
  packet[n++] = MEARM_PROTOCOL_VERSION;
  packet[n++] = type;
  packet[n++] = seq;
  packet[n++] = length;
  for (uint8_t i = 0; i < length; ++i) packet[n++] = payload[i];
  crc = mearm_crc16(packet, n);
  packet[n++] = (uint8_t)(crc & 0xFFu);
  packet[n++] = (uint8_t)(crc >> 8);
  if (cap < 1) return 0;
  encoded = mearm_cobs_encode(packet, n, out, cap - 1);
  if (encoded == 0) return 0;
  out[encoded] = 0;
  return encoded + 1;
}

/* Decodes the bytes of one frame received before its 0x00 delimiter. */
static inline mearm_decode_status mearm_frame_decode(const uint8_t* frame, size_t n, mearm_packet* p) {
  uint8_t packet[MEARM_MAX_PACKET];
  long got;
  size_t body;
  uint16_t crc;
  if (n == 0) return MEARM_DECODE_EMPTY;
  if (n > MEARM_MAX_FRAME) return MEARM_DECODE_TOO_LONG;
  got = mearm_cobs_decode(frame, n, packet, sizeof packet);
  if (got < 0) return MEARM_DECODE_BAD_COBS;
  if ((size_t)got < MEARM_HEADER_BYTES + MEARM_CRC_BYTES) return MEARM_DECODE_TOO_SHORT;
  body = (size_t)got - MEARM_CRC_BYTES;
  if (packet[3] > MEARM_MAX_PAYLOAD || (size_t)packet[3] + MEARM_HEADER_BYTES != body) return MEARM_DECODE_BAD_LENGTH;
  crc = mearm_crc16(packet, body);
  if (packet[body] != (uint8_t)(crc & 0xFFu) || packet[body + 1] != (uint8_t)(crc >> 8)) return MEARM_DECODE_BAD_CRC;
  if (packet[0] != MEARM_PROTOCOL_VERSION) return MEARM_DECODE_BAD_VERSION;
  p->version = packet[0];
  p->type = packet[1];
  p->seq = packet[2];
  p->length = packet[3];
  for (uint8_t i = 0; i < p->length; ++i) p->payload[i] = packet[MEARM_HEADER_BYTES + i];
  return MEARM_DECODE_OK;
}

/* Little-endian fields. */
static inline void mearm_put_u16(uint8_t* at, uint16_t v) {
  at[0] = (uint8_t)(v & 0xFFu);
  at[1] = (uint8_t)(v >> 8);
}
static inline uint16_t mearm_get_u16(const uint8_t* at) { return (uint16_t)(at[0] | ((uint16_t)at[1] << 8)); }

/* Payloads. */
typedef struct {
  uint8_t protocol_version;
  uint16_t firmware_version;
  uint8_t joint_count;
  uint16_t pulse_min_us[MEARM_JOINTS], pulse_max_us[MEARM_JOINTS];
  uint8_t reset_cause; /* MCUSR bits: 1 power-on, 2 external, 4 brown-out, 8 watchdog */
} mearm_hello;
enum { MEARM_HELLO_BYTES = 1 + 2 + 1 + 4 * MEARM_JOINTS + 1 };

typedef struct {
  uint16_t pulse_us[MEARM_JOINTS];
} mearm_set_joints;
enum { MEARM_SET_JOINTS_BYTES = 2 * MEARM_JOINTS };

/* ACK and NACK statuses. */
enum {
  MEARM_STATUS_OK = 0,
  MEARM_STATUS_CLAMPED = 1,      /* applied, some joints clamped to their limits (mask says which) */
  MEARM_STATUS_NOT_ARMED = 2,    /* SET_JOINTS stored, no pulses until ARM */
  MEARM_STATUS_ESTOPPED = 3,     /* refused: ESTOP holds until reset */
  MEARM_STATUS_BAD_PAYLOAD = 4,  /* the payload size is wrong for the type */
  MEARM_STATUS_UNKNOWN_TYPE = 5,
  MEARM_STATUS_NO_TARGET = 6     /* ARM refused: no SET_JOINTS yet, so nowhere to start the pulses */
};
typedef struct {
  uint8_t seq, status, clamped_mask;
} mearm_ack;
enum { MEARM_ACK_BYTES = 3 };

/* STATE flags. */
enum {
  MEARM_FLAG_ARMED = 1,
  MEARM_FLAG_HOLDING = 2,   /* no valid frame for the hold timeout: pulses held */
  MEARM_FLAG_DETACHED = 4,  /* no valid frame for the detach timeout: pulses stopped */
  MEARM_FLAG_ESTOP = 8
};
typedef struct {
  uint16_t applied_us[MEARM_JOINTS];
  uint8_t flags;
  uint16_t crc_errors, overrun_errors, framing_errors;
} mearm_state;
enum { MEARM_STATE_BYTES = 2 * MEARM_JOINTS + 1 + 6 };

static inline uint8_t mearm_hello_pack(const mearm_hello* h, uint8_t* out) {
  uint8_t n = 0;
  out[n++] = h->protocol_version;
  mearm_put_u16(out + n, h->firmware_version), n += 2;
  out[n++] = h->joint_count;
  for (int i = 0; i < MEARM_JOINTS; ++i) mearm_put_u16(out + n, h->pulse_min_us[i]), n += 2;
  for (int i = 0; i < MEARM_JOINTS; ++i) mearm_put_u16(out + n, h->pulse_max_us[i]), n += 2;
  out[n++] = h->reset_cause;
  return n;
}
static inline int mearm_hello_unpack(const mearm_packet* p, mearm_hello* h) {
  uint8_t n = 0;
  if (p->type != MEARM_MSG_HELLO || p->length != MEARM_HELLO_BYTES) return 0;
  h->protocol_version = p->payload[n++];
  h->firmware_version = mearm_get_u16(p->payload + n), n += 2;
  h->joint_count = p->payload[n++];
  for (int i = 0; i < MEARM_JOINTS; ++i) h->pulse_min_us[i] = mearm_get_u16(p->payload + n), n += 2;
  for (int i = 0; i < MEARM_JOINTS; ++i) h->pulse_max_us[i] = mearm_get_u16(p->payload + n), n += 2;
  h->reset_cause = p->payload[n];
  return 1;
}

static inline uint8_t mearm_set_joints_pack(const mearm_set_joints* s, uint8_t* out) {
  for (int i = 0; i < MEARM_JOINTS; ++i) mearm_put_u16(out + 2 * i, s->pulse_us[i]);
  return MEARM_SET_JOINTS_BYTES;
}
static inline int mearm_set_joints_unpack(const mearm_packet* p, mearm_set_joints* s) {
  if (p->type != MEARM_MSG_SET_JOINTS || p->length != MEARM_SET_JOINTS_BYTES) return 0;
  for (int i = 0; i < MEARM_JOINTS; ++i) s->pulse_us[i] = mearm_get_u16(p->payload + 2 * i);
  return 1;
}

static inline uint8_t mearm_ack_pack(const mearm_ack* a, uint8_t* out) {
  out[0] = a->seq;
  out[1] = a->status;
  out[2] = a->clamped_mask;
  return MEARM_ACK_BYTES;
}
static inline int mearm_ack_unpack(const mearm_packet* p, mearm_ack* a) {
  if ((p->type != MEARM_MSG_ACK && p->type != MEARM_MSG_NACK) || p->length != MEARM_ACK_BYTES) return 0;
  a->seq = p->payload[0];
  a->status = p->payload[1];
  a->clamped_mask = p->payload[2];
  return 1;
}

static inline uint8_t mearm_state_pack(const mearm_state* s, uint8_t* out) {
  uint8_t n = 0;
  for (int i = 0; i < MEARM_JOINTS; ++i) mearm_put_u16(out + n, s->applied_us[i]), n += 2;
  out[n++] = s->flags;
  mearm_put_u16(out + n, s->crc_errors), n += 2;
  mearm_put_u16(out + n, s->overrun_errors), n += 2;
  mearm_put_u16(out + n, s->framing_errors), n += 2;
  return n;
}
static inline int mearm_state_unpack(const mearm_packet* p, mearm_state* s) {
  uint8_t n = 0;
  if (p->type != MEARM_MSG_STATE || p->length != MEARM_STATE_BYTES) return 0;
  for (int i = 0; i < MEARM_JOINTS; ++i) s->applied_us[i] = mearm_get_u16(p->payload + n), n += 2;
  s->flags = p->payload[n++];
  s->crc_errors = mearm_get_u16(p->payload + n), n += 2;
  s->overrun_errors = mearm_get_u16(p->payload + n), n += 2;
  s->framing_errors = mearm_get_u16(p->payload + n);
  return 1;
}

#ifdef __cplusplus
}
#endif

#endif /* MEARM_PROTOCOL_PROTOCOL_H_ */
