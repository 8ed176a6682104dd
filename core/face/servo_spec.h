#pragma once

#include <string>
#include <vector>

#include "core/robot/robot_model.h"

namespace rehearse::core {

/// One servo of a face board: the channel, the joint it drives and how its pulse is made.
struct Servo {
  /// Board channel, 0 … N−1 (servos are stored by id).
  int id = 0;
  /// URDF joint name.
  std::string joint;
  /// Commanded travel [lower, upper] in joint units (rad or m).
  double lower = 0.0;
  double upper = 0.0;
  /// Rest position (joint units), inside [lower, upper].
  double neutral = 0.0;
  /// +1: the pulse grows with the displacement; −1: reversed (mirror-mounted servo).
  int direction = 1;
  /// Pulse width (µs) at `lower` and at `upper` for direction +1; swapped for direction −1.
  double pwm_lower_us = 1000.0;
  double pwm_upper_us = 2000.0;
  /// What the servo moves (free text, may be empty).
  std::string description;
};

/// The servos of a face head, by id (servos[k].id == k).
struct ServoSpec {
  std::vector<Servo> servos;
  /// The file it came from, for messages.
  std::string source;

  int size() const { return static_cast<int>(servos.size()); }
  /// Index of the servo driving `joint`, or −1.
  int FindJoint(const std::string& joint) const;
  /// Neutral positions in id order (joint units).
  std::vector<double> neutral_positions() const;
};

/// Pulse width (µs) for a position of the servo (joint units): linear from range end to range
/// end, as `direction` orders them; positions outside the range extrapolate (callers clamp).
double PulseWidthUs(const Servo& servo, double position);

/// Loads a servo spec YAML: `servos:` a list of maps with id, joint, range [lower, upper],
/// neutral, direction (+1/−1), pwm_us [at lower, at upper] and optional description. Every
/// key is checked; unknown keys are refused. Ids must be 0 … N−1 with no gap or repeat,
/// joints distinct, lower < upper, lower ≤ neutral ≤ upper, pulse widths in 400 … 2600 µs and
/// different. With `model`, every joint must be a revolute or prismatic joint of it and the
/// range must lie inside its URDF limits. Throws std::runtime_error
/// "FILE:LINE: servos[3].range: expected ..., found ...".
ServoSpec LoadServoSpec(const std::string& path, const RobotModel* model = nullptr);

}  // namespace rehearse::core
