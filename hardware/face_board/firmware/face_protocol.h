/* The face-board wire protocol (hardware/face_board/PROTOCOL.md): frame codec, incremental
 * parser with resynchronisation, CRC-16/CCITT-FALSE and the payload layouts.
 *
 * Plain C11, shared by the host (rehearse_hardware) and the STM32 firmware: no heap, no stdio,
 * no HAL; every buffer has a fixed size. All multi-byte fields are little-endian. */
#ifndef REHEARSE_HARDWARE_FACE_BOARD_FIRMWARE_FACE_PROTOCOL_H_
#define REHEARSE_HARDWARE_FACE_BOARD_FIRMWARE_FACE_PROTOCOL_H_

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/** First and second start-marker bytes of every frame. */
#define FACE_SYNC0 0xA5u
#define FACE_SYNC1 0x5Au
/** Protocol version carried in every frame; a frame of another version is refused. */
#define FACE_PROTOCOL_VERSION 1u
/** Bytes before the payload: sync0, sync1, version, type, seq (2), length. */
#define FACE_HEADER_SIZE 7u
/** Bytes after the payload: the CRC (2). */
#define FACE_CRC_SIZE 2u
/** Largest payload a frame may carry; the parser refuses longer length fields. */
#define FACE_MAX_PAYLOAD 96u
/** Largest frame on the wire. */
#define FACE_MAX_FRAME (FACE_HEADER_SIZE + FACE_MAX_PAYLOAD + FACE_CRC_SIZE)
/** Servo channels of the board. */
#define FACE_MAX_SERVOS 25u

/** Message types. Host → board: 0x01..0x7F; board → host: 0x80..0xFF. */
#define FACE_MSG_SET_TARGETS 0x01u
#define FACE_MSG_HEARTBEAT 0x02u
#define FACE_MSG_ESTOP 0x03u
#define FACE_MSG_CONFIG 0x04u
#define FACE_MSG_TELEMETRY 0x81u
#define FACE_MSG_ACK 0x82u

/** ESTOP actions. */
#define FACE_ESTOP_RELEASE 0u
#define FACE_ESTOP_HOLD 1u
#define FACE_ESTOP_LIMP 2u

/** CONFIG item that addresses the board settings instead of a servo index. */
#define FACE_CONFIG_BOARD 0xFFu

/** ACK status codes. */
#define FACE_ACK_OK 0u
#define FACE_ACK_BAD_LENGTH 1u
#define FACE_ACK_BAD_VALUE 2u

/** Board modes reported in TELEMETRY. */
#define FACE_MODE_IDLE 0u
#define FACE_MODE_RUNNING 1u
#define FACE_MODE_WATCHDOG 2u
#define FACE_MODE_ESTOP_HOLD 3u
#define FACE_MODE_ESTOP_LIMP 4u

/** TELEMETRY fault flags. Bits 0..2 are states; bits 8.. are events since the last TELEMETRY. */
#define FACE_FAULT_WATCHDOG 0x0001u       /**< host silent: ramping to / holding neutral */
#define FACE_FAULT_ESTOP 0x0002u          /**< emergency stop latched */
#define FACE_FAULT_DEFAULT_CONFIG 0x0004u /**< no CONFIG received since boot */
#define FACE_FAULT_CLAMPED 0x0100u        /**< a target was outside its limits and clamped */
#define FACE_FAULT_CRC 0x0200u            /**< a frame failed its CRC */
#define FACE_FAULT_FRAMING 0x0400u        /**< bad version, length, type or payload */
#define FACE_FAULT_LOST 0x0800u           /**< a gap in the host's sequence numbers */

/** Default host-silence timeout of the board watchdog. */
#define FACE_DEFAULT_WATCHDOG_MS 300u
/** Default telemetry period. */
#define FACE_DEFAULT_TELEMETRY_MS 20u

/** Fixed-point joint units: one count is 1e-4 rad (revolute) or 1e-5 m (prismatic). */
#define FACE_COUNTS_PER_RAD 10000.0
#define FACE_COUNTS_PER_M 100000.0

/** CRC-16/CCITT-FALSE: poly 0x1021, init 0xFFFF, no reflection, no final XOR; "123456789" →
 * 0x29B1. */
uint16_t face_crc16(const uint8_t* data, size_t n);
/** Feeds one byte into a running CRC-16/CCITT-FALSE (start from 0xFFFF). */
uint16_t face_crc16_update(uint16_t crc, uint8_t byte);

/** Writes one frame into `out`. Returns the frame size, or 0 when `length` exceeds
 * FACE_MAX_PAYLOAD or `out_size` is too small. */
size_t face_encode(uint8_t type, uint16_t seq, const uint8_t* payload, size_t length, uint8_t* out,
                   size_t out_size);

/** A frame the parser accepted; `payload` points into the parser and is valid only during the
 * handler call. */
typedef struct face_frame {
  uint8_t type;
  uint16_t seq;
  uint8_t length;
  const uint8_t* payload;
} face_frame;

/** Called once for every frame that passed the CRC. */
typedef void (*face_frame_handler)(void* ctx, const face_frame* frame);

/** What the parser saw. Counters wrap. */
typedef struct face_parser_stats {
  uint32_t frames;          /**< frames accepted */
  uint32_t crc_errors;      /**< complete frames whose CRC did not match */
  uint32_t framing_errors;  /**< headers with a bad version or an oversize length */
  uint32_t resyncs;         /**< times the parser dropped bytes to find the next start marker */
  uint32_t discarded_bytes; /**< bytes dropped while resynchronising */
} face_parser_stats;

/** Incremental frame parser: fed one byte at a time, bounded memory. After a bad frame it
 * rescans the bytes it buffered for the next start marker, so a corrupted length byte never
 * costs the good frames that follow. */
typedef struct face_parser {
  uint8_t buf[FACE_MAX_FRAME];
  uint16_t n;
  face_parser_stats stats;
} face_parser;

/** Empties the parser and zeroes its counters. */
void face_parser_init(face_parser* parser);
/** Feeds one byte; calls `handler` for every frame it completes (possibly several after a
 * rescan). */
void face_parser_push(face_parser* parser, uint8_t byte, face_frame_handler handler, void* ctx);
/** Feeds `n` bytes. */
void face_parser_feed(face_parser* parser, const uint8_t* data, size_t n,
                      face_frame_handler handler, void* ctx);
/** Gives up on a partial frame (the line went quiet in the middle of it) and rescans what was
 * buffered. */
void face_parser_expire(face_parser* parser, face_frame_handler handler, void* ctx);

/** SET_TARGETS payload: one target per servo in counts. */
typedef struct face_set_targets {
  uint8_t count;
  int16_t targets[FACE_MAX_SERVOS];
} face_set_targets;

/** Per-servo CONFIG record (14 bytes on the wire). Positions in counts. */
typedef struct face_servo_config {
  int16_t lower;            /**< lowest allowed position */
  int16_t upper;            /**< highest allowed position */
  int16_t neutral;          /**< rest position; the watchdog ramps here */
  uint16_t pwm_at_lower_us; /**< pulse width at `lower` (direction +1) */
  uint16_t pwm_at_upper_us; /**< pulse width at `upper` (direction +1) */
  uint16_t slew_limit;      /**< max speed in 10 counts/s (1 mrad/s revolute); 0 = none */
  int8_t direction;         /**< +1, or -1 for a servo mounted mirrored (pulse ends swap) */
  uint8_t flags;            /**< reserved, 0 */
} face_servo_config;

/** Board settings carried by CONFIG item FACE_CONFIG_BOARD (5 bytes on the wire). */
typedef struct face_board_settings {
  uint16_t watchdog_ms;         /**< host silence before ramping to neutral (20..60000) */
  uint16_t telemetry_period_ms; /**< TELEMETRY period (5..1000) */
  uint8_t servo_count;          /**< servos in use (1..FACE_MAX_SERVOS) */
} face_board_settings;

/** CONFIG payload: item = FACE_CONFIG_BOARD (board settings) or a servo index. */
typedef struct face_config {
  uint8_t item;
  face_board_settings board;
  face_servo_config servo;
} face_config;

/** ACK payload: the acknowledged message and its outcome. */
typedef struct face_ack {
  uint8_t acked_type;
  uint16_t acked_seq;
  uint8_t status;
} face_ack;

/** TELEMETRY payload. */
typedef struct face_telemetry {
  uint16_t last_seq;                  /**< sequence number of the last valid host frame */
  uint16_t faults;                    /**< FACE_FAULT_* */
  uint8_t mode;                       /**< FACE_MODE_* */
  uint8_t servo_count;                /**< entries in `positions` */
  uint8_t measured;                   /**< 1: positions are measured; 0: commanded outputs */
  uint8_t watchdog_trips;             /**< times the watchdog tripped (wraps) */
  uint32_t uptime_ms;                 /**< board clock */
  uint16_t rx_frames;                 /**< valid host frames (wraps) */
  uint16_t crc_errors;                /**< host frames refused by CRC (wraps) */
  uint16_t framing_errors;            /**< bad headers, unknown types, malformed payloads (wraps) */
  uint16_t discarded_bytes;           /**< bytes dropped while resynchronising (wraps) */
  uint16_t lost_frames;               /**< sum of gaps in the host's sequence numbers (wraps) */
  int16_t positions[FACE_MAX_SERVOS]; /**< output positions in counts */
} face_telemetry;

/** Packers write the payload into `out` (at least FACE_MAX_PAYLOAD bytes) and return its
 * length (0 on an invalid struct). Unpackers return 0 on success, -1 on a malformed payload. */
size_t face_pack_set_targets(const face_set_targets* msg, uint8_t* out);
int face_unpack_set_targets(const uint8_t* payload, size_t length, face_set_targets* msg);
size_t face_pack_config(const face_config* msg, uint8_t* out);
int face_unpack_config(const uint8_t* payload, size_t length, face_config* msg);
size_t face_pack_ack(const face_ack* msg, uint8_t* out);
int face_unpack_ack(const uint8_t* payload, size_t length, face_ack* msg);
size_t face_pack_telemetry(const face_telemetry* msg, uint8_t* out);
int face_unpack_telemetry(const uint8_t* payload, size_t length, face_telemetry* msg);
size_t face_pack_estop(uint8_t action, uint8_t* out);
int face_unpack_estop(const uint8_t* payload, size_t length, uint8_t* action);

/** 0 when the servo record is usable: lower < upper, neutral within them, direction ±1,
 * pulses within 100..3000 µs, flags 0; -1 otherwise. */
int face_servo_config_valid(const face_servo_config* servo);
/** 0 when the board settings are within their documented ranges; -1 otherwise. */
int face_board_settings_valid(const face_board_settings* board);

#ifdef __cplusplus
}
#endif

#endif /* REHEARSE_HARDWARE_FACE_BOARD_FIRMWARE_FACE_PROTOCOL_H_ */
