#pragma once

#include <string>
#include <vector>

#include "hardware/face_board/firmware/face_protocol.h"

namespace rehearse::hardware {

/// One servo channel of the face board as the host knows it, in SI units (rad; m for a
/// prismatic joint). The same fields as assets/robots/bionic_head25/servos.yaml.
struct FaceServo {
  int id = 0;                     ///< board channel, 0 .. 24
  std::string joint;              ///< joint of the head model this servo drives
  double lower = 0.0;             ///< lowest position (rad)
  double upper = 0.0;             ///< highest position (rad)
  double neutral = 0.0;           ///< rest position; the board's watchdog ramps here (rad)
  int direction = 1;              ///< +1, or -1 when the servo is mounted mirrored
  double pwm_at_lower_us = 1000;  ///< pulse width at `lower` for direction +1 (µs)
  double pwm_at_upper_us = 2000;  ///< pulse width at `upper` for direction +1 (µs)
  double slew_limit = 5.0;        ///< the board's speed limit (rad/s); 0 = none
  double counts_per_unit = FACE_COUNTS_PER_RAD;  ///< wire fixed point: 1e4/rad, 1e5/m
};

/// What the host sends in CONFIG: the servo table and the board settings.
struct FaceBoardConfig {
  std::vector<FaceServo> servos;  ///< ids 0 .. N-1 in order
  int watchdog_ms = FACE_DEFAULT_WATCHDOG_MS;
  int telemetry_period_ms = FACE_DEFAULT_TELEMETRY_MS;
};

/// Reads a servo table: `servos: [{id, joint, range: [lo, hi], neutral, direction: ±1,
/// pwm_us: [at_lo, at_hi]}]`, optional `slew_rad_s` per servo. Ids must be 0 .. N-1 (any order;
/// returned sorted), N ≤ 25. Throws std::runtime_error naming the file, the line, the key, what
/// was expected and what was found.
std::vector<FaceServo> LoadFaceServos(const std::string& path);

/// The documented default table until the head's servo spec is given: 25 channels `servo_00` ..
/// `servo_24`, ±0.785 rad, neutral 0, 1000 .. 2000 µs, direction +1, 5 rad/s.
std::vector<FaceServo> DefaultFaceServos();

/// Checks a servo as LoadFaceServos does (`where` prefixes the message) and converts it to the
/// firmware's record. Throws std::invalid_argument when a value does not fit the wire format.
face_servo_config ToFirmwareServo(const FaceServo& servo, const std::string& where = "servo");

/// The board settings for `config`. Throws std::invalid_argument outside the documented ranges.
face_board_settings ToFirmwareSettings(const FaceBoardConfig& config);

/// SI value → wire counts, rounded and saturated to int16.
int16_t ToCounts(double value, double counts_per_unit);

}  // namespace rehearse::hardware
