/* libFuzzer target for the face-board frame parser and the firmware core. Not part of the
 * CMake build or CI: run.sh builds it with clang (-fsanitize=fuzzer,address,undefined) when
 * clang is installed. Invariants: the parser never holds a full buffer, every delivered frame
 * re-encodes to a frame with the same CRC, and the firmware's pulses stay within 100 .. 3000 us. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "hardware/face_board/firmware/face_firmware.h"

static void check_frame(void* ctx, const face_frame* frame) {
  (void)ctx;
  uint8_t out[FACE_MAX_FRAME];
  const size_t n =
      face_encode(frame->type, frame->seq, frame->payload, frame->length, out, sizeof(out));
  if (n != FACE_HEADER_SIZE + frame->length + FACE_CRC_SIZE) abort();
  if (face_crc16(out + 2, n - 4) != (uint16_t)(out[n - 2] | (out[n - 1] << 8))) abort();
}

static void sink(void* ctx, const uint8_t* data, size_t n) {
  (void)ctx;
  (void)data;
  (void)n;
}

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  face_parser parser;
  face_parser_init(&parser);
  for (size_t i = 0; i < size; ++i) {
    face_parser_push(&parser, data[i], check_frame, NULL);
    if (parser.n >= FACE_MAX_FRAME) abort();
  }
  face_parser_expire(&parser, check_frame, NULL);

  /* The same bytes into the firmware, with the clock advanced by the low bits of each byte. */
  face_board_settings settings = {300, 20, 25};
  face_servo_config servos[FACE_MAX_SERVOS];
  for (unsigned i = 0; i < FACE_MAX_SERVOS; ++i) {
    face_servo_config s = {-7850, 7850, 0, 1000, 2000, 500, 1, 0};
    servos[i] = s;
  }
  face_firmware fw;
  if (face_fw_init(&fw, &settings, servos, sink, NULL, 0) != 0) abort();
  uint32_t now = 0;
  for (size_t i = 0; i < size; ++i) {
    face_fw_receive(&fw, data + i, 1, now);
    now += data[i] & 7u;
    face_fw_tick(&fw, now);
    for (unsigned s = 0; s < fw.settings.servo_count; ++s) {
      /* Whatever CONFIG the bytes carried, a pulse comes from a validated record. */
      const uint16_t pwm = face_fw_pwm_us(&fw, s);
      if (pwm != 0 && (pwm < 100 || pwm > 3000)) abort();
    }
  }
  return 0;
}
