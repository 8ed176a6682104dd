#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "core/face/servo_spec.h"

namespace rehearse::core {

/// A pose of the face: what it shows, as a face input vector (kNumFaceInputs values).
struct TemplatePose {
  /// What the pose does, in words ("raise the left outer brow").
  std::string action;
  /// Blendshape weights (0..1) and head angles (rad) the face shows in this pose.
  Eigen::VectorXd x;
};

/// The animator's link between one servo and the blendshapes: the face the servo alone shows at
/// one end of its range (`pose`), and optionally at the other end (`opposite`).
struct MotionTemplate {
  /// Servo id (index into ServoSpec::servos) and its joint.
  int servo = 0;
  std::string joint;
  /// True: `pose` is the servo at the upper end of its range; false: at the lower end.
  bool at_upper = true;
  TemplatePose pose;
  std::optional<TemplatePose> opposite;
};

/// A calibration pair: a face (x) and the servo positions that show it on the head.
struct CalibrationPair {
  Eigen::VectorXd x;
  /// Servo positions in joint units, one per servo id (servos the file does not name: neutral).
  Eigen::VectorXd servo_positions;
};

/// All templates of a head (one per servo, by servo id), its mirrored servo pairs and the
/// calibration pairs.
struct MotionTemplates {
  std::vector<MotionTemplate> templates;
  /// Servo ids mirrored left/right (first, second).
  std::vector<std::pair<int, int>> symmetric_pairs;
  std::vector<CalibrationPair> calibration;
  std::string source;
};

/// Loads templates YAML (format in assets/robots/bionic_head25/templates.yaml): `templates:` a
/// list with servo (id), joint, action, at (lower|upper), blendshapes {name: weight} and optional
/// opposite {action, blendshapes}; `symmetric_pairs:` [[joint, joint], ...]; `calibration:` a
/// list of {blendshapes: {...}, servos: {joint: position}}. Names are ARKit blendshapes or
/// headYaw/headPitch/headRoll (case-insensitive). Checked against `spec`: one template per servo,
/// the joint matching the servo's, the template's end different from neutral, `opposite` only
/// where the other end differs from neutral, weights in [0, 1] (angles within ±π), each servo in
/// at most one pair, calibration positions inside the servo ranges. Unknown keys are refused.
/// Throws std::runtime_error "FILE:LINE: templates[4].blendshapes.eyeBlinkLft: ...".
MotionTemplates LoadMotionTemplates(const std::string& path, const ServoSpec& spec);

}  // namespace rehearse::core
