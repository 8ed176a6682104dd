#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "core/motion/gait_cycle.h"
#include "core/motion/genetic_search.h"
#include "core/motion/human_motion.h"
#include "core/robot/robot_model.h"

namespace rehearse::core {

/// A point matched between a human skeleton and the robot.
struct KeyPoint {
  std::string name;
  /// Index of the parent key point in RetargetConfig::key_points; -1 for the root.
  int parent = -1;
  /// Index of the robot marker (RobotModel::markers()) it corresponds to.
  int robot_marker = -1;
  /// Weight of its IK residual.
  double weight = 1.0;
};

/// A box on the robot that the arms' targets are kept out of (`keep_out.boxes`).
struct KeepOutBox {
  /// Index into RobotModel::links(): the box moves with this link.
  int link = -1;
  /// Centre in the link frame and half extents along the link axes (m), already grown by the
  /// clearance.
  Eigen::Vector3d center_link = Eigen::Vector3d::Zero();
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();
};

/// A robot link whose orientation follows a key point's joint rotation, where the input motion
/// has rotations (BVH) (`orientations:` in retarget.yaml).
///
/// The target is R_link(t) = R_joint(t) · R_rest_pose · R_world_link_neutral: the link as it is
/// in the robot's neutral pose, turned into the skeleton's rest pose (JointMap::rest_poses, a
/// property of the skeleton) and then by the joint's rotation from that rest pose.
struct OrientationKey {
  /// Index into RetargetConfig::key_points: its skeleton joint (through the joint map) gives
  /// the rotation.
  int key_point = -1;
  /// Index into RobotModel::links().
  int link = -1;
  /// IK residual weight per radian. 0: the error is measured and reported
  /// (RetargetResult::orientation_errors) but neither the IK nor the genetic search follows it.
  double weight = 0.3;
  /// The link's orientation in the robot world frame when the robot stands in the neutral pose
  /// (upright facing +x, arms hanging at the sides, palms toward the thighs, thumbs forward,
  /// head facing forward): `neutral_rpy` when given, else the link's FK orientation at q = 0
  /// (humanoid58's q = 0 is that pose; identity for its head and palm links).
  Eigen::Matrix3d R_world_link_neutral = Eigen::Matrix3d::Identity();
};

/// The retargeting description of a robot (`retarget.yaml` beside its URDF).
struct RetargetConfig {
  /// Parents come before their children; key_points[0] is the root.
  std::vector<KeyPoint> key_points;
  /// Coordinates the per-frame IK solves, by joint name.
  std::vector<std::string> ik_joints;
  /// The genetic local search after the IK (`ga:`; absent keys keep the GaOptions defaults).
  GaOptions ga;
  /// Orientation targets taken from the input's joint rotations when it has them.
  std::vector<OrientationKey> orientation_keys;
  /// Keep-out boxes and the key-point segments (parent, child; e.g. elbow → wrist) kept out of
  /// them: a target point or segment inside a box is moved out sideways (along the box's x or y,
  /// whichever is shorter) before the IK, so a hand brought to the hip does not put the
  /// forearm through the pelvis.
  std::vector<KeepOutBox> keep_out_boxes;
  std::vector<std::pair<int, int>> keep_out_segments;
  /// Per segment: how far past its child point the check goes along the segment (m; the
  /// optional third value of a `segments` entry, 0 when absent): the hand beyond the wrist.
  std::vector<double> keep_out_extensions_m;
  /// The kinematic gait that replaces the legs in walking and turning segments (`gait:`;
  /// absent keys keep the GaitParameters defaults).
  GaitParameters gait;
  /// Seed of the genetic search's random numbers (`seed:`): the same input, config and seed
  /// give the same output.
  uint64_t seed = 1;
  std::string source;

  int Find(const std::string& name) const;
};

/// Reads a retarget.yaml and resolves it against the robot. Throws std::runtime_error
/// "FILE:LINE: ..." on unknown keys, a parent that is not an earlier key point, a marker the
/// robot lacks, an unknown or fixed ik joint, a missing root, or a `ga:` value out of range
/// (see retarget.yaml) or naming a joint the robot lacks.
RetargetConfig LoadRetargetConfig(const std::string& path, const RobotModel& model);

/// Which human skeleton joint stands for each key point, plus "left_hip" and "right_hip",
/// which give the body's heading.
struct JointMap {
  std::string name;
  /// key point (or hip) name → skeleton joint name.
  std::map<std::string, std::string> joints;
  /// key point name → the rotation (robot world frame) that takes that body part from the
  /// neutral pose (see OrientationKey) to the skeleton's rest pose (all joint rotations zero):
  /// identity for a part the map does not list. A T-pose skeleton's left hand, arm out along +y
  /// and palm down, is R_x(+90°) from hanging at the side; the CMU skeleton's rest pose is the
  /// neutral pose (arms hanging, fingers down, thumbs forward), so its map lists none.
  std::map<std::string, Eigen::Matrix3d> rest_poses;

  /// rest_poses[key_point], or the identity when absent.
  Eigen::Matrix3d RestPose(const std::string& key_point) const;
};

/// The world orientation the link of `key` takes with the skeleton at its rest pose:
/// map.RestPose(key point) · key.R_world_link_neutral. A joint rotation R_joint(t) from the
/// rest pose (robot frame) then makes the target R_joint(t) · RestPoseLinkOrientation(...).
Eigen::Matrix3d RestPoseLinkOrientation(const OrientationKey& key, const RetargetConfig& config,
                                        const JointMap& map);

/// The built-in maps: "humanml3d" (the SMPL-like 22-joint skeleton of HumanML3D and the
/// text-to-motion models trained on it) and "cmu" (the 31-joint CMU motion-capture BVH
/// skeleton). Throws std::invalid_argument for another name.
JointMap BuiltInJointMap(const std::string& name);

/// The built-in map whose joints all exist in `skeleton`, or std::runtime_error naming the
/// joints each map lacks.
JointMap DetectJointMap(const HumanSkeleton& skeleton);

/// Reads a YAML map `{name: ..., joints: {key_point: skeleton_joint, ...}, rest_pose_rpy:
/// {key_point: [roll, pitch, yaw], ...}}` (rest_pose_rpy optional, radians, fixed-axis
/// roll-pitch-yaw: R = R_z(yaw) R_y(pitch) R_x(roll); see JointMap::rest_poses); throws
/// std::runtime_error "FILE:LINE: ..." when malformed or when rest_pose_rpy names a key point
/// that `joints` does not map.
JointMap LoadJointMap(const std::string& path);

/// Key point positions (3 × K, the order of config.key_points) at every frame. Throws
/// std::runtime_error naming the motion, the key point and the joint the skeleton lacks.
std::vector<Eigen::Matrix3Xd> HumanKeyPoints(const HumanMotion& motion, const JointMap& map,
                                             const RetargetConfig& config);

/// The robot's segment length to each key point from its parent (m), measured at the default
/// pose with the model's FK; 0 for the root.
std::vector<double> RobotSegmentLengths(const RobotModel& model, const RetargetConfig& config);

/// Moves the key points of config.keep_out_segments out of config.keep_out_boxes, the boxes
/// placed by the link poses X_world_link (FK of the robot): a segment's first point inside a
/// box moves both points; a point along it, or along its extension past the second point,
/// inside a box moves the second point. The extension goes along the segment, or along
/// `extension_directions[s]` (world unit vectors, one per segment; a zero vector: along the
/// segment) when given: the hand's direction when its orientation is a target, so a hand bent
/// at the wrist is kept out as well as one continuing the forearm.
void KeepOutOfBoxes(const RetargetConfig& config,
                    const std::vector<Eigen::Isometry3d>& X_world_link,
                    Eigen::Matrix3Xd* key_points,
                    const std::vector<Eigen::Vector3d>* extension_directions = nullptr);

/// Shape adaptation (the paper's Eq. 2–3): walks the key points parents first and sets
/// p_r[i] = p_r[parent] + (p_h[i] − p_h[parent]) / ‖p_h[i] − p_h[parent]‖ · L[i], starting from
/// p_r[root] = `root_world`. A zero-length human segment keeps its parent's position.
Eigen::Matrix3Xd AdaptShape(const Eigen::Matrix3Xd& human_key_points, const RetargetConfig& config,
                            const std::vector<double>& robot_lengths,
                            const Eigen::Vector3d& root_world);

}  // namespace rehearse::core
