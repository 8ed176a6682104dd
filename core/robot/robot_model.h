#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

namespace rehearse::core {

/// The kind of a joint. URDF `floating` and `planar` joints are refused by the loader; a
/// floating base is a property of how a model is simulated, not a joint of the model.
enum class JointType { kRevolute, kContinuous, kPrismatic, kFixed };

/// "revolute", "continuous", "prismatic" or "fixed".
std::string_view JointTypeName(JointType type);

/// The kind of a collision or visual shape.
enum class ShapeType { kBox, kCylinder, kSphere, kMesh };

/// "box", "cylinder", "sphere" or "mesh". (URDF has no capsule; urdfdom refuses one.)
std::string_view ShapeTypeName(ShapeType type);

/// One collision or visual shape attached to a link.
struct Geometry {
  ShapeType type = ShapeType::kBox;
  /// Pose of the shape frame in the link frame. Cylinders lie along the shape's z axis and are
  /// centred on the shape origin (URDF convention).
  Eigen::Isometry3d X_link_shape = Eigen::Isometry3d::Identity();
  /// Full edge lengths of a box (m).
  Eigen::Vector3d box_size_m = Eigen::Vector3d::Zero();
  /// Radius of a sphere or cylinder (m).
  double radius_m = 0.0;
  /// Length of a cylinder along z (m).
  double length_m = 0.0;
  /// Mesh file as written in the URDF.
  std::string mesh_filename;
  /// Mesh file resolved to an absolute path on this machine (empty for primitives).
  std::string mesh_path;
  /// Per-axis scale applied to mesh vertices.
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();
  /// Colour of a visual shape, RGBA in [0, 1].
  Eigen::Vector4d rgba{0.7, 0.7, 0.7, 1.0};
};

/// Mass properties of a link.
struct Inertial {
  double mass_kg = 0.0;
  /// Centre of mass in the link frame (m).
  Eigen::Vector3d p_link_com = Eigen::Vector3d::Zero();
  /// Rotational inertia about the centre of mass, expressed in the link frame's axes (kg·m²).
  /// The URDF inertial frame rotation has already been applied.
  Eigen::Matrix3d I_com_link = Eigen::Matrix3d::Zero();
};

/// A rigid body of the robot.
struct Link {
  std::string name;
  /// Index of the joint whose child this link is; -1 for the root link.
  int parent_joint = -1;
  /// Indices of the joints whose parent this link is.
  std::vector<int> child_joints;
  /// False when the URDF gave no `<inertial>` (a massless frame link).
  bool has_inertial = false;
  Inertial inertial;
  std::vector<Geometry> collisions;
  std::vector<Geometry> visuals;
};

/// A mimic relation: q_this = multiplier · q_source + offset.
struct Mimic {
  int source_joint = -1;
  double multiplier = 1.0;
  double offset = 0.0;
};

/// A joint between two links.
struct Joint {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = -1;
  int child_link = -1;
  /// Pose of the joint frame (= child link frame at q = 0) in the parent link frame.
  Eigen::Isometry3d X_parent_joint = Eigen::Isometry3d::Identity();
  /// Unit axis in the joint frame (rotation axis or sliding direction).
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  /// Position limits (rad or m). Continuous joints have -inf / +inf.
  double lower = 0.0;
  double upper = 0.0;
  /// Speed limit (rad/s or m/s) and effort limit (N·m or N).
  double velocity_limit = 0.0;
  double effort_limit = 0.0;
  /// True when the URDF gave no usable velocity (absent or 0) and the default was applied.
  bool velocity_defaulted = false;
  /// True when the URDF gave no usable effort (absent or 0) and the default was applied.
  bool effort_defaulted = false;
  /// Index of this joint's coordinate in q; -1 for fixed joints.
  int q_index = -1;
  std::optional<Mimic> mimic;
};

/// A named robot-side point, used by retargeting and by reports.
struct Marker {
  std::string name;
  int link = -1;
  /// Position of the marker in the link frame (m).
  Eigen::Vector3d p_link_marker = Eigen::Vector3d::Zero();
};

/// Defaults applied where a URDF leaves a limit unset (written as 0 or absent). Documented in
/// README.md; the load report lists every joint that received one.
struct LimitDefaults {
  double revolute_velocity_rad_s = 5.0;
  double prismatic_velocity_m_s = 0.5;
  double revolute_effort_nm = 10.0;
  double prismatic_effort_n = 100.0;
};

/// An immutable description of a robot: a tree of links connected by joints. links[0] is the
/// root; every link comes after its parent; joints[j] is the joint whose child is links[j+1]
/// (so there is exactly one joint per non-root link, and a joint's parent link always comes
/// before its child). The configuration vector q holds one coordinate per non-fixed
/// joint, in joint order; mimic joints keep their own coordinate (see EnforceMimic).
class RobotModel {
 public:
  /// Builds a model from already ordered and validated parts. Used by the loader; aborts on
  /// broken invariants (not a user-input error path).
  RobotModel(std::string name, std::string source_path, std::vector<Link> links,
             std::vector<Joint> joints, std::vector<Marker> markers);

  const std::string& name() const { return name_; }
  /// The file the model was loaded from (for messages).
  const std::string& source_path() const { return source_path_; }
  const std::vector<Link>& links() const { return links_; }
  const std::vector<Joint>& joints() const { return joints_; }
  const std::vector<Marker>& markers() const { return markers_; }
  const Link& link(int i) const { return links_.at(static_cast<size_t>(i)); }
  const Joint& joint(int i) const { return joints_.at(static_cast<size_t>(i)); }

  /// Number of coordinates in q (non-fixed joints, mimic joints included).
  int num_positions() const { return static_cast<int>(q_joints_.size()); }
  /// Joint index of coordinate k of q.
  int joint_of_q(int k) const { return q_joints_.at(static_cast<size_t>(k)); }
  /// Names of the coordinates of q, in order.
  std::vector<std::string> position_names() const;

  /// Index of the link or joint with this name, or -1.
  int FindLink(std::string_view name) const;
  int FindJoint(std::string_view name) const;
  int FindMarker(std::string_view name) const;
  /// Coordinate index in q of the named joint, or -1 when absent or fixed.
  int FindPosition(std::string_view joint_name) const;

  /// Total mass (kg).
  double total_mass_kg() const;
  /// Lower / upper position limits and velocity / effort limits per coordinate of q.
  Eigen::VectorXd lower_limits() const;
  Eigen::VectorXd upper_limits() const;
  Eigen::VectorXd velocity_limits() const;
  Eigen::VectorXd effort_limits() const;

  /// The default configuration: 0 clamped into the limits of each coordinate.
  Eigen::VectorXd default_positions() const;

  /// Sets every mimic coordinate of q from its source coordinate.
  void EnforceMimic(Eigen::VectorXd* q) const;

  /// True when link `ancestor` is `link` or lies on its path to the root.
  bool IsAncestor(int ancestor, int link) const;

 private:
  std::string name_;
  std::string source_path_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::vector<Marker> markers_;
  std::vector<int> q_joints_;
};

}  // namespace rehearse::core
