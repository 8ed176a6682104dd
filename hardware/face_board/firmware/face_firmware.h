/* The face board's firmware core, free of any HAL: frame handling, limit clamp, slew limit,
 * host watchdog (ramp to neutral), ESTOP, TELEMETRY and the PWM pulse width of every servo.
 *
 * An STM32 project compiles face_protocol.c and face_firmware.c, feeds received UART bytes to
 * face_fw_receive(), calls face_fw_tick() from its main loop (every 1..10 ms), copies
 * face_fw_pwm_us() into its timer compare registers after each tick, and sends the bytes its
 * write callback hands over. All state lives in one fixed-size struct; no heap, no stdio. */
#ifndef REHEARSE_HARDWARE_FACE_BOARD_FIRMWARE_FACE_FIRMWARE_H_
#define REHEARSE_HARDWARE_FACE_BOARD_FIRMWARE_FACE_FIRMWARE_H_

#include <stddef.h>
#include <stdint.h>

#include "hardware/face_board/firmware/face_protocol.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Byte-out callback: queue `n` bytes for the UART (a whole frame per call). */
typedef void (*face_fw_write_fn)(void* ctx, const uint8_t* data, size_t n);

/** Longest gap between two bytes of one frame before the parser gives the frame up. */
#define FACE_FW_INTERBYTE_TIMEOUT_MS 20u
/** Longest time step the slew limiter integrates at once (a stalled loop does not jump). */
#define FACE_FW_MAX_STEP_MS 50u

/** Everything the firmware knows. Treat as opaque; read it through the accessors. */
typedef struct face_firmware {
  face_board_settings settings;
  face_servo_config servos[FACE_MAX_SERVOS];
  int32_t position_sub[FACE_MAX_SERVOS]; /**< output positions in 1/100 count */
  int16_t target[FACE_MAX_SERVOS];       /**< clamped targets in counts */
  uint16_t pwm_us[FACE_MAX_SERVOS];      /**< pulse widths; 0 = no pulse (limp) */
  face_parser parser;
  face_fw_write_fn write;
  void* write_ctx;
  face_frame_handler frame_hook;
  void* frame_hook_ctx;
  uint8_t mode;
  uint8_t configured;
  uint8_t have_host_seq;
  uint8_t watchdog_trips;
  uint8_t skipped_stalled_tick; /**< the last tick came after a stall and judged no timeout */
  uint16_t events;              /**< event fault bits since the last TELEMETRY */
  uint16_t last_host_seq;
  uint16_t tx_seq;
  uint32_t lost_frames;
  uint32_t bad_messages;
  uint32_t now_ms;
  uint32_t boot_ms;
  uint32_t last_host_ms;
  uint32_t last_byte_ms;
  uint32_t last_tick_ms;
  uint32_t last_telemetry_ms;
} face_firmware;

/** Starts the board at `now_ms` with the compiled-in settings and servo table (copied); every
 * servo sits at its neutral. `servos` holds settings->servo_count records. Returns 0, or -1 when
 * a setting or record is invalid (the board then refuses to start). */
int face_fw_init(face_firmware* fw, const face_board_settings* settings,
                 const face_servo_config* servos, face_fw_write_fn write, void* write_ctx,
                 uint32_t now_ms);

/** Byte-in: hands received bytes to the parser; complete frames are handled at once (an ACK
 * may be written from inside this call). */
void face_fw_receive(face_firmware* fw, const uint8_t* data, size_t n, uint32_t now_ms);

/** Advances the board clock: watchdog, slew limiter, PWM outputs, periodic TELEMETRY.
 *
 * Times are compared as differences on the wrapping 32-bit clock; a frame or byte stamped later
 * than `now_ms` (an interrupt that ran after the loop read its clock) counts as just arrived.
 * A tick that comes more than FACE_FW_MAX_STEP_MS after the previous one (the loop itself was
 * stalled) neither trips the watchdog nor expires a partial frame: what the host sent during
 * the stall may still be unread. The next tick judges both with the full elapsed time, so a
 * host that really went silent still trips it. */
void face_fw_tick(face_firmware* fw, uint32_t now_ms);

/** Optional: `hook` sees every frame that passed the CRC, before the board acts on it (a
 * debug LED, a log, an emulator's record). NULL removes it. */
void face_fw_set_frame_hook(face_firmware* fw, face_frame_handler hook, void* ctx);

/** Output position of a servo in counts (after clamp and slew limit). */
int16_t face_fw_position(const face_firmware* fw, unsigned servo);
/** Pulse width for a servo in µs (0 while limp or for a servo out of range). */
uint16_t face_fw_pwm_us(const face_firmware* fw, unsigned servo);
/** Current mode, FACE_MODE_*. */
uint8_t face_fw_mode(const face_firmware* fw);
/** Pulse width for position `position` (counts) of a servo record: linear between the pulse
 * ends, the ends swapped when direction is -1, the position clamped into [lower, upper]. */
uint16_t face_fw_pulse_for(const face_servo_config* servo, int32_t position);

#ifdef __cplusplus
}
#endif

#endif /* REHEARSE_HARDWARE_FACE_BOARD_FIRMWARE_FACE_FIRMWARE_H_ */
