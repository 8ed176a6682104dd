/* Face-board wire protocol: CRC, frame encoder, incremental parser, payload layouts. */
#include "hardware/face_board/firmware/face_protocol.h"

#include <string.h>

static void put_u16(uint8_t* p, uint16_t v) {
  p[0] = (uint8_t)(v & 0xFFu);
  p[1] = (uint8_t)(v >> 8);
}
static void put_i16(uint8_t* p, int16_t v) { put_u16(p, (uint16_t)v); }
static void put_u32(uint8_t* p, uint32_t v) {
  put_u16(p, (uint16_t)(v & 0xFFFFu));
  put_u16(p + 2, (uint16_t)(v >> 16));
}
static uint16_t get_u16(const uint8_t* p) { return (uint16_t)(p[0] | (uint16_t)(p[1] << 8)); }
static int16_t get_i16(const uint8_t* p) { return (int16_t)get_u16(p); }
static uint32_t get_u32(const uint8_t* p) {
  return (uint32_t)get_u16(p) | ((uint32_t)get_u16(p + 2) << 16);
}

uint16_t face_crc16_update(uint16_t crc, uint8_t byte) {
  crc = (uint16_t)(crc ^ (uint16_t)(byte << 8));
  for (int bit = 0; bit < 8; ++bit) {
    crc = (crc & 0x8000u) ? (uint16_t)(((uint32_t)crc << 1) ^ 0x1021u)
                          : (uint16_t)((uint32_t)crc << 1);
  }
  return crc;
}

uint16_t face_crc16(const uint8_t* data, size_t n) {
  uint16_t crc = 0xFFFFu;
  for (size_t i = 0; i < n; ++i) crc = face_crc16_update(crc, data[i]);
  return crc;
}

size_t face_encode(uint8_t type, uint16_t seq, const uint8_t* payload, size_t length, uint8_t* out,
                   size_t out_size) {
  const size_t total = FACE_HEADER_SIZE + length + FACE_CRC_SIZE;
  if (length > FACE_MAX_PAYLOAD || out_size < total) return 0;
  out[0] = FACE_SYNC0;
  out[1] = FACE_SYNC1;
  out[2] = FACE_PROTOCOL_VERSION;
  out[3] = type;
  put_u16(out + 4, seq);
  out[6] = (uint8_t)length;
  if (length > 0) memcpy(out + FACE_HEADER_SIZE, payload, length);
  /* The CRC covers version through payload; the start marker only finds the frame. */
  put_u16(out + FACE_HEADER_SIZE + length, face_crc16(out + 2, FACE_HEADER_SIZE - 2 + length));
  return total;
}

/* ---- parser ---- */

enum { kNeedMore, kComplete, kBadCrc, kBadHeader, kNoSync };

/* Classifies the buffered bytes: a valid prefix that needs more bytes, a complete frame at the
 * front (possibly followed by more bytes), or a front that cannot start a frame. */
static int classify(const face_parser* p) {
  if (p->n >= 1 && p->buf[0] != FACE_SYNC0) return kNoSync;
  if (p->n >= 2 && p->buf[1] != FACE_SYNC1) return kNoSync;
  if (p->n >= 3 && p->buf[2] != FACE_PROTOCOL_VERSION) return kBadHeader;
  if (p->n < FACE_HEADER_SIZE) return kNeedMore;
  const size_t length = p->buf[6];
  if (length > FACE_MAX_PAYLOAD) return kBadHeader;
  const size_t total = FACE_HEADER_SIZE + length + FACE_CRC_SIZE;
  if (p->n < total) return kNeedMore;
  const uint16_t crc = face_crc16(p->buf + 2, FACE_HEADER_SIZE - 2 + length);
  return crc == get_u16(p->buf + FACE_HEADER_SIZE + length) ? kComplete : kBadCrc;
}

/* Drops `count` bytes from the front of the buffer. */
static void drop_front(face_parser* p, size_t count) {
  if (count >= p->n) {
    p->n = 0;
    return;
  }
  memmove(p->buf, p->buf + count, p->n - count);
  p->n = (uint16_t)(p->n - count);
}

/* Drops the front byte and everything up to the next possible start marker. */
static void resync(face_parser* p) {
  size_t next = 1;
  while (next < p->n && p->buf[next] != FACE_SYNC0) ++next;
  p->stats.resyncs++;
  p->stats.discarded_bytes += (uint32_t)next;
  drop_front(p, next);
}

/* Processes the buffer until it is a valid prefix waiting for more bytes (or empty). Each pass
 * removes at least one byte, so this ends. */
static void drain(face_parser* p, int expire, face_frame_handler handler, void* ctx) {
  while (p->n > 0) {
    int kind = classify(p);
    if (kind == kNeedMore) {
      if (!expire) return;
      /* A truncated frame: counted as a resync, not as a framing error. */
      expire = 0;
      resync(p);
      continue;
    }
    if (kind == kComplete) {
      const uint8_t length = p->buf[6];
      face_frame frame;
      frame.type = p->buf[3];
      frame.seq = get_u16(p->buf + 4);
      frame.length = length;
      frame.payload = p->buf + FACE_HEADER_SIZE;
      p->stats.frames++;
      if (handler) handler(ctx, &frame);
      drop_front(p, FACE_HEADER_SIZE + (size_t)length + FACE_CRC_SIZE);
      continue;
    }
    if (kind == kBadCrc) p->stats.crc_errors++;
    if (kind == kBadHeader) p->stats.framing_errors++;
    if (kind == kNoSync && p->n == 1) {
      /* Garbage byte with nothing buffered: drop it without counting a new resync for every
       * byte of a run of garbage. */
      p->stats.discarded_bytes++;
      p->n = 0;
      return;
    }
    resync(p);
  }
}

void face_parser_init(face_parser* parser) { memset(parser, 0, sizeof(*parser)); }

void face_parser_push(face_parser* parser, uint8_t byte, face_frame_handler handler, void* ctx) {
  /* drain() leaves at most a valid prefix, which is shorter than FACE_MAX_FRAME. */
  parser->buf[parser->n++] = byte;
  drain(parser, 0, handler, ctx);
}

void face_parser_feed(face_parser* parser, const uint8_t* data, size_t n,
                      face_frame_handler handler, void* ctx) {
  for (size_t i = 0; i < n; ++i) face_parser_push(parser, data[i], handler, ctx);
}

void face_parser_expire(face_parser* parser, face_frame_handler handler, void* ctx) {
  drain(parser, 1, handler, ctx);
}

/* ---- payloads ---- */

size_t face_pack_set_targets(const face_set_targets* msg, uint8_t* out) {
  if (msg->count == 0 || msg->count > FACE_MAX_SERVOS) return 0;
  out[0] = msg->count;
  for (size_t i = 0; i < msg->count; ++i) put_i16(out + 1 + 2 * i, msg->targets[i]);
  return 1 + 2 * (size_t)msg->count;
}

int face_unpack_set_targets(const uint8_t* payload, size_t length, face_set_targets* msg) {
  if (length < 1) return -1;
  const size_t count = payload[0];
  if (count == 0 || count > FACE_MAX_SERVOS || length != 1 + 2 * count) return -1;
  memset(msg, 0, sizeof(*msg));
  msg->count = (uint8_t)count;
  for (size_t i = 0; i < count; ++i) msg->targets[i] = get_i16(payload + 1 + 2 * i);
  return 0;
}

#define FACE_SERVO_RECORD_SIZE 14u
#define FACE_BOARD_RECORD_SIZE 5u

size_t face_pack_config(const face_config* msg, uint8_t* out) {
  out[0] = msg->item;
  if (msg->item == FACE_CONFIG_BOARD) {
    put_u16(out + 1, msg->board.watchdog_ms);
    put_u16(out + 3, msg->board.telemetry_period_ms);
    out[5] = msg->board.servo_count;
    return 1 + FACE_BOARD_RECORD_SIZE;
  }
  if (msg->item >= FACE_MAX_SERVOS) return 0;
  const face_servo_config* s = &msg->servo;
  put_i16(out + 1, s->lower);
  put_i16(out + 3, s->upper);
  put_i16(out + 5, s->neutral);
  put_u16(out + 7, s->pwm_at_lower_us);
  put_u16(out + 9, s->pwm_at_upper_us);
  put_u16(out + 11, s->slew_limit);
  out[13] = (uint8_t)s->direction;
  out[14] = s->flags;
  return 1 + FACE_SERVO_RECORD_SIZE;
}

int face_unpack_config(const uint8_t* payload, size_t length, face_config* msg) {
  if (length < 1) return -1;
  memset(msg, 0, sizeof(*msg));
  msg->item = payload[0];
  if (msg->item == FACE_CONFIG_BOARD) {
    if (length != 1 + FACE_BOARD_RECORD_SIZE) return -1;
    msg->board.watchdog_ms = get_u16(payload + 1);
    msg->board.telemetry_period_ms = get_u16(payload + 3);
    msg->board.servo_count = payload[5];
    return 0;
  }
  if (msg->item >= FACE_MAX_SERVOS || length != 1 + FACE_SERVO_RECORD_SIZE) return -1;
  face_servo_config* s = &msg->servo;
  s->lower = get_i16(payload + 1);
  s->upper = get_i16(payload + 3);
  s->neutral = get_i16(payload + 5);
  s->pwm_at_lower_us = get_u16(payload + 7);
  s->pwm_at_upper_us = get_u16(payload + 9);
  s->slew_limit = get_u16(payload + 11);
  s->direction = (int8_t)payload[13];
  s->flags = payload[14];
  return 0;
}

size_t face_pack_ack(const face_ack* msg, uint8_t* out) {
  out[0] = msg->acked_type;
  put_u16(out + 1, msg->acked_seq);
  out[3] = msg->status;
  return 4;
}

int face_unpack_ack(const uint8_t* payload, size_t length, face_ack* msg) {
  if (length != 4) return -1;
  msg->acked_type = payload[0];
  msg->acked_seq = get_u16(payload + 1);
  msg->status = payload[3];
  return 0;
}

#define FACE_TELEMETRY_FIXED 22u

size_t face_pack_telemetry(const face_telemetry* msg, uint8_t* out) {
  if (msg->servo_count > FACE_MAX_SERVOS) return 0;
  put_u16(out + 0, msg->last_seq);
  put_u16(out + 2, msg->faults);
  out[4] = msg->mode;
  out[5] = msg->servo_count;
  out[6] = msg->measured;
  out[7] = msg->watchdog_trips;
  put_u32(out + 8, msg->uptime_ms);
  put_u16(out + 12, msg->rx_frames);
  put_u16(out + 14, msg->crc_errors);
  put_u16(out + 16, msg->framing_errors);
  put_u16(out + 18, msg->discarded_bytes);
  put_u16(out + 20, msg->lost_frames);
  for (size_t i = 0; i < msg->servo_count; ++i)
    put_i16(out + FACE_TELEMETRY_FIXED + 2 * i, msg->positions[i]);
  return FACE_TELEMETRY_FIXED + 2 * (size_t)msg->servo_count;
}

int face_unpack_telemetry(const uint8_t* payload, size_t length, face_telemetry* msg) {
  if (length < FACE_TELEMETRY_FIXED) return -1;
  const size_t count = payload[5];
  if (count > FACE_MAX_SERVOS || length != FACE_TELEMETRY_FIXED + 2 * count) return -1;
  memset(msg, 0, sizeof(*msg));
  msg->last_seq = get_u16(payload + 0);
  msg->faults = get_u16(payload + 2);
  msg->mode = payload[4];
  msg->servo_count = (uint8_t)count;
  msg->measured = payload[6];
  msg->watchdog_trips = payload[7];
  msg->uptime_ms = get_u32(payload + 8);
  msg->rx_frames = get_u16(payload + 12);
  msg->crc_errors = get_u16(payload + 14);
  msg->framing_errors = get_u16(payload + 16);
  msg->discarded_bytes = get_u16(payload + 18);
  msg->lost_frames = get_u16(payload + 20);
  for (size_t i = 0; i < count; ++i)
    msg->positions[i] = get_i16(payload + FACE_TELEMETRY_FIXED + 2 * i);
  return 0;
}

size_t face_pack_estop(uint8_t action, uint8_t* out) {
  out[0] = action;
  return 1;
}

int face_unpack_estop(const uint8_t* payload, size_t length, uint8_t* action) {
  if (length != 1 || payload[0] > FACE_ESTOP_LIMP) return -1;
  *action = payload[0];
  return 0;
}

int face_servo_config_valid(const face_servo_config* s) {
  if (s->lower >= s->upper) return -1;
  if (s->neutral < s->lower || s->neutral > s->upper) return -1;
  if (s->direction != 1 && s->direction != -1) return -1;
  if (s->pwm_at_lower_us < 100 || s->pwm_at_lower_us > 3000) return -1;
  if (s->pwm_at_upper_us < 100 || s->pwm_at_upper_us > 3000) return -1;
  if (s->flags != 0) return -1;
  return 0;
}

int face_board_settings_valid(const face_board_settings* b) {
  if (b->watchdog_ms < 20 || b->watchdog_ms > 60000) return -1;
  if (b->telemetry_period_ms < 5 || b->telemetry_period_ms > 1000) return -1;
  if (b->servo_count < 1 || b->servo_count > FACE_MAX_SERVOS) return -1;
  return 0;
}
