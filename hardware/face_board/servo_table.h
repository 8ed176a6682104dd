#pragma once

#include <string>
#include <vector>

#include "core/face/servo_spec.h"
#include "core/robot/robot_model.h"
#include "hardware/face_board/firmware/face_protocol.h"

namespace rehearse::hardware {

/// One servo channel of the face board as the host knows it, in SI units (rad; m for a
/// prismatic joint): a core::Servo of the head's servo spec with what the wire adds (the fixed
/// point of its joint type and the board's slew limit). Made by FaceServosFromSpec.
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

/// Slew limits the board applies (the servo spec does not carry them).
struct FaceServoOptions {
  double slew_rad_s = 5.0;  ///< revolute servos (rad/s); 0 = none
  double slew_m_s = 0.25;   ///< prismatic servos (m/s); 0 = none
};

/// The board's servo table for a servo spec (core::LoadServoSpec, the one servos.yaml loader):
/// one FaceServo per spec servo, in id order. With `model`, a servo driving a prismatic joint
/// gets the 1e-5 m fixed point and `slew_m_s`; without it every servo is revolute. Throws
/// std::runtime_error naming the spec's file and the servo when the spec does not fit the wire
/// format (more than 25 servos, a range beyond ±3.2767 rad, narrower than a count, ...).
std::vector<FaceServo> FaceServosFromSpec(const core::ServoSpec& spec,
                                          const core::RobotModel* model = nullptr,
                                          FaceServoOptions options = {});

/// The documented default table until the head's servo spec is given: 25 channels `servo_00` ..
/// `servo_24`, ±0.785 rad, neutral 0, 1000 .. 2000 µs, direction +1, 5 rad/s.
std::vector<FaceServo> DefaultFaceServos();

/// Checks a servo against the wire format (`where` prefixes the message) and converts it to the
/// firmware's record. Throws std::invalid_argument when a value does not fit the wire format.
face_servo_config ToFirmwareServo(const FaceServo& servo, const std::string& where = "servo");

/// The board settings for `config`. Throws std::invalid_argument outside the documented ranges.
face_board_settings ToFirmwareSettings(const FaceBoardConfig& config);

/// SI value → wire counts, rounded and saturated to int16.
int16_t ToCounts(double value, double counts_per_unit);

}  // namespace rehearse::hardware
