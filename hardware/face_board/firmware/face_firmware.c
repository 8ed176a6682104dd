/* Face-board firmware core: see face_firmware.h. */
#include "hardware/face_board/firmware/face_firmware.h"

#include <string.h>

/* Milliseconds from `then` to `now` on the wrapping 32-bit clock; 0 when `then` is later (a
 * byte stamped by the UART interrupt after the main loop read the clock for its tick). */
static uint32_t elapsed_ms(uint32_t now, uint32_t then) {
  const uint32_t d = now - then;
  return d > 0x7FFFFFFFu ? 0u : d;
}

static int16_t clamp16(int32_t v, int16_t lo, int16_t hi) {
  if (v < lo) return lo;
  if (v > hi) return hi;
  return (int16_t)v;
}

uint16_t face_fw_pulse_for(const face_servo_config* s, int32_t position) {
  const int32_t pos = clamp16(position, s->lower, s->upper);
  int32_t a = s->pwm_at_lower_us;
  int32_t b = s->pwm_at_upper_us;
  if (s->direction < 0) {
    const int32_t t = a;
    a = b;
    b = t;
  }
  const int32_t span = (int32_t)s->upper - (int32_t)s->lower;
  /* |pos - lower| <= 65535 and |b - a| <= 2900: the product fits in 32 bits. */
  const int32_t num = (pos - s->lower) * (b - a);
  const int32_t rounded = (num >= 0 ? num + span / 2 : num - span / 2) / span;
  return (uint16_t)(a + rounded);
}

static void send(face_firmware* fw, uint8_t type, const uint8_t* payload, size_t length) {
  uint8_t frame[FACE_MAX_FRAME];
  const size_t n = face_encode(type, fw->tx_seq++, payload, length, frame, sizeof(frame));
  if (n > 0 && fw->write) fw->write(fw->write_ctx, frame, n);
}

static void send_ack(face_firmware* fw, const face_frame* frame, uint8_t status) {
  face_ack ack;
  uint8_t payload[FACE_MAX_PAYLOAD];
  ack.acked_type = frame->type;
  ack.acked_seq = frame->seq;
  ack.status = status;
  send(fw, FACE_MSG_ACK, payload, face_pack_ack(&ack, payload));
}

static void update_pwm(face_firmware* fw) {
  for (unsigned i = 0; i < FACE_MAX_SERVOS; ++i) {
    if (i >= fw->settings.servo_count || fw->mode == FACE_MODE_ESTOP_LIMP) {
      fw->pwm_us[i] = 0;
      continue;
    }
    fw->pwm_us[i] = face_fw_pulse_for(&fw->servos[i], face_fw_position(fw, i));
  }
}

int face_fw_init(face_firmware* fw, const face_board_settings* settings,
                 const face_servo_config* servos, face_fw_write_fn write, void* write_ctx,
                 uint32_t now_ms) {
  memset(fw, 0, sizeof(*fw));
  if (face_board_settings_valid(settings) != 0) return -1;
  for (unsigned i = 0; i < settings->servo_count; ++i)
    if (face_servo_config_valid(&servos[i]) != 0) return -1;
  fw->settings = *settings;
  memcpy(fw->servos, servos, sizeof(face_servo_config) * settings->servo_count);
  for (unsigned i = 0; i < settings->servo_count; ++i) {
    fw->target[i] = servos[i].neutral;
    fw->position_sub[i] = (int32_t)servos[i].neutral * 100;
  }
  face_parser_init(&fw->parser);
  fw->write = write;
  fw->write_ctx = write_ctx;
  fw->mode = FACE_MODE_IDLE;
  fw->now_ms = fw->boot_ms = fw->last_host_ms = fw->last_byte_ms = now_ms;
  fw->last_tick_ms = fw->last_telemetry_ms = now_ms;
  update_pwm(fw);
  return 0;
}

static int estopped(const face_firmware* fw) {
  return fw->mode == FACE_MODE_ESTOP_HOLD || fw->mode == FACE_MODE_ESTOP_LIMP;
}

static void handle_set_targets(face_firmware* fw, const face_frame* frame) {
  face_set_targets msg;
  if (face_unpack_set_targets(frame->payload, frame->length, &msg) != 0 ||
      msg.count != fw->settings.servo_count) {
    fw->bad_messages++;
    fw->events |= FACE_FAULT_FRAMING;
    return;
  }
  if (estopped(fw)) return; /* targets are ignored until the ESTOP is released */
  for (unsigned i = 0; i < msg.count; ++i) {
    const face_servo_config* s = &fw->servos[i];
    const int16_t t = clamp16(msg.targets[i], s->lower, s->upper);
    if (t != msg.targets[i]) fw->events |= FACE_FAULT_CLAMPED;
    fw->target[i] = t;
  }
  fw->mode = FACE_MODE_RUNNING;
}

static void handle_estop(face_firmware* fw, const face_frame* frame) {
  uint8_t action = 0;
  if (face_unpack_estop(frame->payload, frame->length, &action) != 0) {
    fw->bad_messages++;
    fw->events |= FACE_FAULT_FRAMING;
    send_ack(fw, frame, FACE_ACK_BAD_LENGTH);
    return;
  }
  if (action == FACE_ESTOP_RELEASE) {
    /* The targets stay where the stop froze them; a release outside a stop changes nothing
     * (it must not cut short a watchdog ramp). */
    if (estopped(fw)) fw->mode = FACE_MODE_IDLE;
  } else {
    for (unsigned i = 0; i < fw->settings.servo_count; ++i) fw->target[i] = face_fw_position(fw, i);
    fw->mode = action == FACE_ESTOP_LIMP ? FACE_MODE_ESTOP_LIMP : FACE_MODE_ESTOP_HOLD;
  }
  update_pwm(fw);
  send_ack(fw, frame, FACE_ACK_OK);
}

static void handle_config(face_firmware* fw, const face_frame* frame) {
  face_config msg;
  if (face_unpack_config(frame->payload, frame->length, &msg) != 0) {
    fw->bad_messages++;
    fw->events |= FACE_FAULT_FRAMING;
    send_ack(fw, frame, FACE_ACK_BAD_LENGTH);
    return;
  }
  if (msg.item == FACE_CONFIG_BOARD) {
    if (face_board_settings_valid(&msg.board) != 0) {
      send_ack(fw, frame, FACE_ACK_BAD_VALUE);
      return;
    }
    const uint8_t old_count = fw->settings.servo_count;
    fw->settings = msg.board;
    /* Servos that come into use start at their neutral. */
    for (unsigned i = old_count; i < msg.board.servo_count; ++i) {
      fw->target[i] = fw->servos[i].neutral;
      fw->position_sub[i] = (int32_t)fw->servos[i].neutral * 100;
    }
  } else {
    if (face_servo_config_valid(&msg.servo) != 0) {
      send_ack(fw, frame, FACE_ACK_BAD_VALUE);
      return;
    }
    fw->servos[msg.item] = msg.servo;
    /* New limits apply to the held target at once; the slew limit moves the output there. */
    fw->target[msg.item] = clamp16(fw->target[msg.item], msg.servo.lower, msg.servo.upper);
    if (msg.item >= fw->settings.servo_count)
      fw->position_sub[msg.item] = (int32_t)msg.servo.neutral * 100;
  }
  fw->configured = 1;
  update_pwm(fw);
  send_ack(fw, frame, FACE_ACK_OK);
}

static void on_frame(void* ctx, const face_frame* frame) {
  face_firmware* fw = (face_firmware*)ctx;
  if (fw->frame_hook) fw->frame_hook(fw->frame_hook_ctx, frame);
  if (frame->type >= 0x80u) {
    /* A board-to-host type on the host line: an echo or a wiring fault. */
    fw->bad_messages++;
    fw->events |= FACE_FAULT_FRAMING;
    return;
  }
  if (fw->have_host_seq) {
    const uint16_t gap = (uint16_t)(frame->seq - (uint16_t)(fw->last_host_seq + 1u));
    /* A gap of more than half the range is a reordered or repeated frame, not a loss. */
    if (gap != 0 && gap < 0x8000u) {
      fw->lost_frames += gap;
      fw->events |= FACE_FAULT_LOST;
    }
  }
  fw->have_host_seq = 1;
  fw->last_host_seq = frame->seq;
  fw->last_host_ms = fw->now_ms;
  switch (frame->type) {
    case FACE_MSG_SET_TARGETS:
      handle_set_targets(fw, frame);
      break;
    case FACE_MSG_HEARTBEAT:
      break;
    case FACE_MSG_ESTOP:
      handle_estop(fw, frame);
      break;
    case FACE_MSG_CONFIG:
      handle_config(fw, frame);
      break;
    default:
      fw->bad_messages++;
      fw->events |= FACE_FAULT_FRAMING;
      break;
  }
}

void face_fw_receive(face_firmware* fw, const uint8_t* data, size_t n, uint32_t now_ms) {
  if (n == 0) return;
  fw->now_ms = now_ms;
  const uint32_t crc_before = fw->parser.stats.crc_errors;
  const uint32_t framing_before = fw->parser.stats.framing_errors;
  face_parser_feed(&fw->parser, data, n, on_frame, fw);
  if (fw->parser.stats.crc_errors != crc_before) fw->events |= FACE_FAULT_CRC;
  if (fw->parser.stats.framing_errors != framing_before) fw->events |= FACE_FAULT_FRAMING;
  fw->last_byte_ms = now_ms;
}

static uint16_t fault_flags(const face_firmware* fw) {
  uint16_t flags = fw->events;
  if (fw->mode == FACE_MODE_WATCHDOG) flags |= FACE_FAULT_WATCHDOG;
  if (estopped(fw)) flags |= FACE_FAULT_ESTOP;
  if (!fw->configured) flags |= FACE_FAULT_DEFAULT_CONFIG;
  return flags;
}

static void send_telemetry(face_firmware* fw) {
  face_telemetry t;
  uint8_t payload[FACE_MAX_PAYLOAD];
  memset(&t, 0, sizeof(t));
  t.last_seq = fw->last_host_seq;
  t.faults = fault_flags(fw);
  t.mode = fw->mode;
  t.servo_count = fw->settings.servo_count;
  t.measured = 0;
  t.watchdog_trips = fw->watchdog_trips;
  t.uptime_ms = fw->now_ms - fw->boot_ms;
  t.rx_frames = (uint16_t)fw->parser.stats.frames;
  t.crc_errors = (uint16_t)fw->parser.stats.crc_errors;
  t.framing_errors = (uint16_t)(fw->parser.stats.framing_errors + fw->bad_messages);
  t.discarded_bytes = (uint16_t)fw->parser.stats.discarded_bytes;
  t.lost_frames = (uint16_t)fw->lost_frames;
  for (unsigned i = 0; i < t.servo_count; ++i) t.positions[i] = face_fw_position(fw, i);
  send(fw, FACE_MSG_TELEMETRY, payload, face_pack_telemetry(&t, payload));
  fw->events = 0;
}

void face_fw_tick(face_firmware* fw, uint32_t now_ms) {
  fw->now_ms = now_ms;
  const uint32_t step_ms = elapsed_ms(now_ms, fw->last_tick_ms);
  /* A step longer than a tick can be means this loop was stalled: the bytes that came in
   * meanwhile may still wait in the UART buffer, unread. Such a tick judges no timeout (the next
   * one does, once they are read); two in a row do. */
  const int judge = step_ms <= FACE_FW_MAX_STEP_MS || fw->skipped_stalled_tick;
  fw->skipped_stalled_tick = (uint8_t)!judge;
  if (judge && fw->parser.n > 0 &&
      elapsed_ms(now_ms, fw->last_byte_ms) > FACE_FW_INTERBYTE_TIMEOUT_MS)
    face_parser_expire(&fw->parser, on_frame, fw);

  if (judge && fw->mode == FACE_MODE_RUNNING &&
      elapsed_ms(now_ms, fw->last_host_ms) > fw->settings.watchdog_ms) {
    fw->mode = FACE_MODE_WATCHDOG;
    fw->watchdog_trips++;
    for (unsigned i = 0; i < fw->settings.servo_count; ++i) fw->target[i] = fw->servos[i].neutral;
  }

  const uint32_t dt_ms = step_ms > FACE_FW_MAX_STEP_MS ? FACE_FW_MAX_STEP_MS : step_ms;
  fw->last_tick_ms = now_ms;
  if (!estopped(fw)) {
    for (unsigned i = 0; i < fw->settings.servo_count; ++i) {
      const int32_t goal = (int32_t)fw->target[i] * 100;
      const uint16_t slew = fw->servos[i].slew_limit;
      /* slew is in 10 counts/s = 1/100 count per ms, i.e. `slew` sub-counts per ms. */
      const int32_t step = slew == 0 ? 0x7FFFFFFF : (int32_t)slew * (int32_t)dt_ms;
      const int32_t diff = goal - fw->position_sub[i];
      if (diff > step) {
        fw->position_sub[i] += step;
      } else if (diff < -step) {
        fw->position_sub[i] -= step;
      } else {
        fw->position_sub[i] = goal;
      }
    }
  }
  update_pwm(fw);

  if (elapsed_ms(now_ms, fw->last_telemetry_ms) >= fw->settings.telemetry_period_ms) {
    fw->last_telemetry_ms = now_ms;
    send_telemetry(fw);
  }
}

int16_t face_fw_position(const face_firmware* fw, unsigned servo) {
  if (servo >= FACE_MAX_SERVOS) return 0;
  const int32_t sub = fw->position_sub[servo];
  const int32_t counts = sub >= 0 ? (sub + 50) / 100 : (sub - 50) / 100;
  return (int16_t)counts;
}

uint16_t face_fw_pwm_us(const face_firmware* fw, unsigned servo) {
  return servo < FACE_MAX_SERVOS ? fw->pwm_us[servo] : 0;
}

uint8_t face_fw_mode(const face_firmware* fw) { return fw->mode; }

void face_fw_set_frame_hook(face_firmware* fw, face_frame_handler hook, void* ctx) {
  fw->frame_hook = hook;
  fw->frame_hook_ctx = ctx;
}
