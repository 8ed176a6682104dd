#pragma once

#include <string>
#include <vector>

#include "core/motion/gait.h"
#include "core/motion/human_motion.h"
#include "core/motion/shape_adaptation.h"
#include "core/robot/robot_model.h"
#include "core/trajectory/joint_trajectory.h"

namespace rehearse::core {

/// Reads a human motion by extension: `.npy` (HumanML3D positions, `npy_fps`, `sample`) or
/// `.bvh` (`bvh_scale` metres per unit; 0 detects). Throws the reader's std::runtime_error.
HumanMotion ReadHumanMotion(const std::string& path, double npy_fps = 20.0, int sample = 0,
                            double bvh_scale = 0.0);

/// Options of Retarget.
struct RetargetOptions {
  GaitThresholds gait;
  /// Output frame rate; 0 keeps the input's.
  double fps = 0.0;
  /// Height of the robot's root (pelvis) when standing (m): the base height of the output.
  double standing_root_height_m = 0.93;
};

/// The retargeted motion and what it took.
struct RetargetResult {
  /// All joints of the robot (fingers and legs at their default), with a base trajectory.
  JointTrajectory trajectory;
  std::vector<GaitSegment> segments;
  /// Mean key-point error per input frame after IK (m), and over the whole motion.
  std::vector<double> frame_error_m;
  double mean_error_m = 0.0;
  double max_error_m = 0.0;
  /// Remarks for the report (e.g. which gait the legs got).
  std::vector<std::string> notes;
};

/// Human motion → robot joint trajectory: gait classification of the root path, shape
/// adaptation of the key points to the robot's segment lengths, and per-frame upper-body IK
/// (core/motion/upper_body_ik.h) warm-started from the previous frame. The base follows the
/// human pelvis over the floor and its heading (from the hips), at the standing root height;
/// the legs hold the robot's standing stance in every segment (walking and turning segments
/// are reported; their stepping is the gait controller's, so the base trajectory is written
/// for the physics replay to assist). Throws std::runtime_error when the map lacks a joint.
RetargetResult Retarget(const HumanMotion& motion, const RobotModel& model,
                        const RetargetConfig& config, const JointMap& map,
                        const RetargetOptions& options = {});

}  // namespace rehearse::core
