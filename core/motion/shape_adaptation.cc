#include "core/motion/shape_adaptation.h"

#include <cmath>
#include <stdexcept>
#include <utility>

#include <yaml-cpp/yaml.h>

#include "core/robot/kinematics.h"

namespace rehearse::core {
namespace {

[[noreturn]] void FailAt(const std::string& file, const YAML::Node& node,
                         const std::string& message) {
  throw std::runtime_error(file + ":" + std::to_string(node.Mark().line + 1) + ": " + message);
}

YAML::Node LoadYaml(const std::string& path, const std::string& what) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(path + ": cannot open " + what);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

void RequireKeys(const std::string& file, const YAML::Node& map,
                 const std::vector<std::string>& allowed, const std::string& where) {
  for (const auto& kv : map) {
    const std::string key = kv.first.Scalar();
    bool known = false;
    for (const std::string& a : allowed) known = known || a == key;
    if (!known) {
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      FailAt(file, kv.first, where + ": unknown key '" + key + "' (expected " + list + ")");
    }
  }
}

std::string Scalar(const std::string& file, const YAML::Node& node, const std::string& key) {
  if (!node[key] || !node[key].IsScalar()) {
    FailAt(file, node, "key '" + key + "': expected a name");
  }
  return node[key].Scalar();
}

double Number(const std::string& file, const YAML::Node& node, const std::string& key, double min,
              bool min_exclusive) {
  double value = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, value) || !std::isfinite(value) ||
      (min_exclusive ? !(value > min) : !(value >= min))) {
    FailAt(file, node,
           "key '" + key + "': expected a number " + (min_exclusive ? "> " : ">= ") +
               std::to_string(min) + ", found '" + (node.IsScalar() ? node.Scalar() : "?") + "'");
  }
  return value;
}

int Integer(const std::string& file, const YAML::Node& node, const std::string& key, int min) {
  int value = 0;
  if (!node.IsScalar() || !YAML::convert<int>::decode(node, value) || value < min) {
    FailAt(file, node,
           "key '" + key + "': expected an integer >= " + std::to_string(min) + ", found '" +
               (node.IsScalar() ? node.Scalar() : "?") + "'");
  }
  return value;
}

// The `ga:` block: every key optional, defaults from GaOptions.
GaOptions LoadGaOptions(const std::string& file, const YAML::Node& node, const RobotModel& model) {
  GaOptions ga;
  if (!node.IsMap()) FailAt(file, node, "key 'ga': expected a map");
  RequireKeys(
      file, node,
      {"enabled", "population", "generations", "max_rounds", "mutation_rad", "search_radius_rad",
       "speed_fraction", "smoothness_weight", "orientation_m_per_rad", "stages"},
      "ga");
  if (node["enabled"]) {
    if (!YAML::convert<bool>::decode(node["enabled"], ga.enabled)) {
      FailAt(file, node["enabled"], "key 'ga.enabled': expected true or false");
    }
  }
  if (node["population"]) ga.population = Integer(file, node["population"], "ga.population", 4);
  if (node["generations"]) {
    ga.generations = Integer(file, node["generations"], "ga.generations", 1);
  }
  if (node["max_rounds"]) ga.max_rounds = Integer(file, node["max_rounds"], "ga.max_rounds", 1);
  if (node["mutation_rad"]) {
    ga.mutation_rad = Number(file, node["mutation_rad"], "ga.mutation_rad", 0.0, true);
  }
  if (node["search_radius_rad"]) {
    ga.search_radius_rad =
        Number(file, node["search_radius_rad"], "ga.search_radius_rad", 0.0, true);
  }
  if (node["speed_fraction"]) {
    ga.speed_fraction = Number(file, node["speed_fraction"], "ga.speed_fraction", 0.0, true);
  }
  if (node["smoothness_weight"]) {
    ga.smoothness_weight =
        Number(file, node["smoothness_weight"], "ga.smoothness_weight", 0.0, false);
  }
  if (node["orientation_m_per_rad"]) {
    ga.orientation_m_per_rad =
        Number(file, node["orientation_m_per_rad"], "ga.orientation_m_per_rad", 0.0, false);
  }
  if (node["stages"]) {
    const YAML::Node stages = node["stages"];
    if (!stages.IsSequence() || stages.size() == 0) {
      FailAt(file, stages,
             "key 'ga.stages': expected a non-empty list of {name, joints, threshold}");
    }
    for (const YAML::Node& entry : stages) {
      if (!entry.IsMap()) FailAt(file, entry, "ga.stages: expected {name, joints, threshold}");
      RequireKeys(file, entry, {"name", "joints", "threshold"}, "ga stage");
      GaStage stage;
      stage.name = Scalar(file, entry, "name");
      const YAML::Node joints = entry["joints"];
      if (!joints || !joints.IsSequence() || joints.size() == 0) {
        FailAt(file, entry,
               "ga stage '" + stage.name + "': key 'joints': expected a list of names");
      }
      for (const YAML::Node& joint : joints) {
        if (model.FindPosition(joint.Scalar()) < 0) {
          FailAt(file, joint,
                 "ga stage '" + stage.name + "': '" + joint.Scalar() +
                     "' is not a moving joint of robot '" + model.name() + "'");
        }
        stage.joints.push_back(joint.Scalar());
      }
      if (entry["threshold"]) {
        stage.threshold = Number(file, entry["threshold"], "threshold", 0.0, false);
      }
      ga.stages.push_back(std::move(stage));
    }
  } else {
    ga.stages = DefaultGaStages();
  }
  return ga;
}

Eigen::Vector3d Vector3(const std::string& file, const YAML::Node& node, const std::string& key,
                        double min) {
  if (!node.IsSequence() || node.size() != 3)
    FailAt(file, node, "key '" + key + "': expected [x, y, z]");
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    v[i] = Number(file, node[static_cast<size_t>(i)], key, min, false);
  }
  return v;
}

void LoadKeepOut(const std::string& file, const YAML::Node& node, const RobotModel& model,
                 RetargetConfig* config) {
  if (!node.IsMap()) FailAt(file, node, "key 'keep_out': expected {boxes, segments}");
  RequireKeys(file, node, {"boxes", "segments"}, "keep_out");
  const YAML::Node boxes = node["boxes"];
  if (!boxes || !boxes.IsSequence()) FailAt(file, node, "keep_out: key 'boxes': expected a list");
  for (const YAML::Node& entry : boxes) {
    if (!entry.IsMap())
      FailAt(file, entry, "keep_out.boxes: expected {link, center, half_extents, clearance_m}");
    RequireKeys(file, entry, {"link", "center", "half_extents", "clearance_m"}, "keep_out box");
    KeepOutBox box;
    const std::string link = Scalar(file, entry, "link");
    box.link = model.FindLink(link);
    if (box.link < 0) {
      FailAt(file, entry, "keep_out box: robot '" + model.name() + "' has no link '" + link + "'");
    }
    if (entry["center"]) box.center_link = Vector3(file, entry["center"], "center", -1e9);
    if (!entry["half_extents"]) FailAt(file, entry, "keep_out box: key 'half_extents' missing");
    box.half_extents = Vector3(file, entry["half_extents"], "half_extents", 0.0);
    if (entry["clearance_m"]) {
      box.half_extents.array() += Number(file, entry["clearance_m"], "clearance_m", 0.0, false);
    }
    config->keep_out_boxes.push_back(box);
  }
  const YAML::Node segments = node["segments"];
  if (!segments || !segments.IsSequence()) {
    FailAt(file, node,
           "keep_out: key 'segments': expected a list of [key_point, key_point(, extension_m)]");
  }
  for (const YAML::Node& entry : segments) {
    if (!entry.IsSequence() || (entry.size() != 2 && entry.size() != 3)) {
      FailAt(file, entry, "keep_out.segments: expected [key_point, key_point(, extension_m)]");
    }
    double extension_m = 0.0;
    if (entry.size() == 3) {
      try {
        extension_m = entry[2].as<double>();
      } catch (const YAML::Exception&) {
        FailAt(file, entry[2],
               "keep_out.segments: expected an extension in metres, found '" + entry[2].Scalar() +
                   "'");
      }
      if (!(extension_m >= 0.0) || !std::isfinite(extension_m)) {
        FailAt(
            file, entry[2],
            "keep_out.segments: expected an extension >= 0 m, found '" + entry[2].Scalar() + "'");
      }
    }
    const int a = config->Find(entry[0].Scalar());
    const int b = config->Find(entry[1].Scalar());
    if (a < 0 || b < 0) {
      FailAt(
          file, entry,
          "keep_out.segments: '" + (a < 0 ? entry[0] : entry[1]).Scalar() + "' is not a key point");
    }
    config->keep_out_segments.emplace_back(a, b);
    config->keep_out_extensions_m.push_back(extension_m);
  }
}

// Fixed-axis roll-pitch-yaw (rad): R_z(yaw) R_y(pitch) R_x(roll), as URDF's rpy.
Eigen::Matrix3d RollPitchYaw(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d Rpy(const std::string& file, const YAML::Node& node, const std::string& key) {
  if (!node.IsSequence() || node.size() != 3) {
    FailAt(file, node, "key '" + key + "': expected [roll, pitch, yaw] in radians");
  }
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    const YAML::Node value = node[static_cast<size_t>(i)];
    if (!value.IsScalar() || !YAML::convert<double>::decode(value, v[i]) || !std::isfinite(v[i]) ||
        std::abs(v[i]) > 2.0 * M_PI) {
      FailAt(file, value,
             "key '" + key + "': expected an angle in radians within [-2 pi, 2 pi], found '" +
                 (value.IsScalar() ? value.Scalar() : "?") + "'");
    }
  }
  return v;
}

void LoadOrientationKeys(const std::string& file, const YAML::Node& node, const RobotModel& model,
                         RetargetConfig* config) {
  if (!node.IsSequence()) {
    FailAt(file, node, "key 'orientations': expected a list of {key_point, link, weight}");
  }
  // The neutral pose of a robot that gives no neutral_rpy: q = 0.
  const std::vector<Eigen::Isometry3d> X_world_link_zero = ForwardKinematics(
      model, Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(model.num_positions()));
  for (const YAML::Node& entry : node) {
    if (!entry.IsMap()) FailAt(file, entry, "orientations: expected {key_point, link, weight}");
    if (entry["rest_offset_rpy"]) {
      FailAt(file, entry["rest_offset_rpy"],
             "orientation: 'rest_offset_rpy' is no longer read: give the link's orientation in "
             "the neutral pose as 'neutral_rpy' (default: by FK at q = 0) and the skeleton's rest "
             "pose as 'rest_pose_rpy' in its joint map");
    }
    RequireKeys(file, entry, {"key_point", "link", "weight", "neutral_rpy"}, "orientation");
    OrientationKey key;
    const std::string point = Scalar(file, entry, "key_point");
    key.key_point = config->Find(point);
    if (key.key_point < 0) FailAt(file, entry, "orientations: '" + point + "' is not a key point");
    const std::string link = Scalar(file, entry, "link");
    key.link = model.FindLink(link);
    if (key.link < 0) {
      FailAt(file, entry, "orientations: robot '" + model.name() + "' has no link '" + link + "'");
    }
    if (entry["weight"]) key.weight = Number(file, entry["weight"], "weight", 0.0, false);
    key.R_world_link_neutral =
        entry["neutral_rpy"]
            ? RollPitchYaw(Rpy(file, entry["neutral_rpy"], "neutral_rpy"))
            : Eigen::Matrix3d(X_world_link_zero[static_cast<size_t>(key.link)].linear());
    config->orientation_keys.push_back(key);
  }
}

}  // namespace

int RetargetConfig::Find(const std::string& name) const {
  for (size_t i = 0; i < key_points.size(); ++i) {
    if (key_points[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

RetargetConfig LoadRetargetConfig(const std::string& path, const RobotModel& model) {
  const YAML::Node root = LoadYaml(path, "retarget config");
  if (!root.IsMap()) throw std::runtime_error(path + ": expected a map with key_points, ik_joints");
  RequireKeys(path, root,
              {"key_points", "ik_joints", "ga", "seed", "keep_out", "orientations", "gait"},
              "top level");
  RetargetConfig config;
  config.source = path;
  const YAML::Node points = root["key_points"];
  if (!points || !points.IsSequence() || points.size() == 0) {
    throw std::runtime_error(path + ": key 'key_points': expected a non-empty list");
  }
  for (const YAML::Node& entry : points) {
    if (!entry.IsMap()) FailAt(path, entry, "key_points: expected {name, parent, robot_marker}");
    RequireKeys(path, entry, {"name", "parent", "robot_marker", "weight"}, "key point");
    KeyPoint point;
    point.name = Scalar(path, entry, "name");
    if (config.Find(point.name) >= 0)
      FailAt(path, entry, "duplicate key point '" + point.name + "'");
    const std::string parent = entry["parent"] ? entry["parent"].Scalar() : "";
    if (parent.empty()) {
      if (!config.key_points.empty()) {
        FailAt(path, entry, "key point '" + point.name + "': only the first key point is the root");
      }
    } else {
      point.parent = config.Find(parent);
      if (point.parent < 0) {
        FailAt(
            path, entry,
            "key point '" + point.name + "': parent '" + parent + "' is not an earlier key point");
      }
    }
    if (config.key_points.empty() && !parent.empty()) {
      FailAt(path, entry, "the first key point must be the root (parent \"\")");
    }
    const std::string marker = Scalar(path, entry, "robot_marker");
    point.robot_marker = model.FindMarker(marker);
    if (point.robot_marker < 0) {
      FailAt(path, entry,
             "key point '" + point.name + "': robot '" + model.name() + "' has no marker '" +
                 marker + "'");
    }
    if (entry["weight"]) {
      double w = -1.0;
      if (!YAML::convert<double>::decode(entry["weight"], w) || !(w >= 0.0)) {
        FailAt(path, entry["weight"], "key point '" + point.name + "': weight must be >= 0");
      }
      point.weight = w;
    }
    config.key_points.push_back(point);
  }
  const YAML::Node joints = root["ik_joints"];
  if (!joints || !joints.IsSequence()) {
    throw std::runtime_error(path + ": key 'ik_joints': expected a list of joint names");
  }
  for (const YAML::Node& joint : joints) {
    const std::string name = joint.Scalar();
    if (model.FindPosition(name) < 0) {
      FailAt(path, joint,
             "ik_joints: '" + name + "' is not a moving joint of robot '" + model.name() + "'");
    }
    config.ik_joints.push_back(name);
  }
  if (root["ga"]) {
    config.ga = LoadGaOptions(path, root["ga"], model);
  } else {
    config.ga.stages = DefaultGaStages();
  }
  if (root["gait"]) config.gait = LoadGaitParameters(path, root["gait"], model);
  if (root["keep_out"]) LoadKeepOut(path, root["keep_out"], model, &config);
  if (root["orientations"]) LoadOrientationKeys(path, root["orientations"], model, &config);
  if (root["seed"]) {
    unsigned long long seed = 0;
    if (!root["seed"].IsScalar() ||
        !YAML::convert<unsigned long long>::decode(root["seed"], seed)) {
      FailAt(path, root["seed"], "key 'seed': expected a non-negative integer");
    }
    config.seed = seed;
  }
  return config;
}

JointMap BuiltInJointMap(const std::string& name) {
  JointMap map;
  map.name = name;
  if (name == "humanml3d") {
    map.joints = {{"pelvis", "pelvis"},
                  {"torso", "spine3"},
                  {"neck", "neck"},
                  {"head", "head"},
                  {"left_shoulder", "left_shoulder"},
                  {"left_elbow", "left_elbow"},
                  {"left_wrist", "left_wrist"},
                  {"right_shoulder", "right_shoulder"},
                  {"right_elbow", "right_elbow"},
                  {"right_wrist", "right_wrist"},
                  {"left_hip", "left_hip"},
                  {"right_hip", "right_hip"}};
  } else if (name == "cmu") {
    // No rest_poses: at zero channels the CMU skeleton stands in the neutral pose (arms hanging,
    // fingers down, thumbs forward; see retarget.yaml), and LeftWrist / RightWrist carry the
    // hand's rotation (CMU's lhand / rhand channels stay zero).
    map.joints = {{"pelvis", "Hips"},
                  {"torso", "Chest2"},
                  {"neck", "Neck"},
                  {"head", "Head"},
                  {"left_shoulder", "LeftShoulder"},
                  {"left_elbow", "LeftElbow"},
                  {"left_wrist", "LeftWrist"},
                  {"right_shoulder", "RightShoulder"},
                  {"right_elbow", "RightElbow"},
                  {"right_wrist", "RightWrist"},
                  {"left_hip", "LeftHip"},
                  {"right_hip", "RightHip"}};
  } else {
    throw std::invalid_argument("unknown joint map '" + name + "' (built in: humanml3d, cmu)");
  }
  return map;
}

JointMap DetectJointMap(const HumanSkeleton& skeleton) {
  std::string why;
  for (const std::string name : {"humanml3d", "cmu"}) {
    const JointMap map = BuiltInJointMap(name);
    std::string missing;
    for (const auto& [key, joint] : map.joints) {
      if (skeleton.Find(joint) < 0) missing += (missing.empty() ? "" : ", ") + joint;
    }
    if (missing.empty()) return map;
    why += "; " + name + " lacks " + missing;
  }
  throw std::runtime_error("no built-in joint map fits this skeleton" + why +
                           " (give one with --joint-map)");
}

JointMap LoadJointMap(const std::string& path) {
  const YAML::Node root = LoadYaml(path, "joint map");
  if (!root.IsMap()) throw std::runtime_error(path + ": expected {name, joints: {...}}");
  RequireKeys(path, root, {"name", "joints", "rest_pose_rpy"}, "top level");
  JointMap map;
  map.name = root["name"] ? root["name"].Scalar() : path;
  const YAML::Node joints = root["joints"];
  if (!joints || !joints.IsMap()) {
    throw std::runtime_error(path + ": key 'joints': expected a map key_point: skeleton_joint");
  }
  for (const auto& kv : joints) {
    if (!kv.second.IsScalar()) FailAt(path, kv.second, "joints: expected a joint name");
    map.joints[kv.first.Scalar()] = kv.second.Scalar();
  }
  if (const YAML::Node rest = root["rest_pose_rpy"]) {
    if (!rest.IsMap()) {
      FailAt(path, rest, "key 'rest_pose_rpy': expected a map key_point: [roll, pitch, yaw]");
    }
    for (const auto& kv : rest) {
      const std::string point = kv.first.Scalar();
      if (map.joints.count(point) == 0) {
        FailAt(path, kv.first,
               "rest_pose_rpy: '" + point + "' is not a key point that 'joints' maps");
      }
      map.rest_poses[point] = RollPitchYaw(Rpy(path, kv.second, "rest_pose_rpy." + point));
    }
  }
  return map;
}

Eigen::Matrix3d JointMap::RestPose(const std::string& key_point) const {
  auto it = rest_poses.find(key_point);
  return it == rest_poses.end() ? Eigen::Matrix3d::Identity() : it->second;
}

Eigen::Matrix3d RestPoseLinkOrientation(const OrientationKey& key, const RetargetConfig& config,
                                        const JointMap& map) {
  return map.RestPose(config.key_points[static_cast<size_t>(key.key_point)].name) *
         key.R_world_link_neutral;
}

std::vector<Eigen::Matrix3Xd> HumanKeyPoints(const HumanMotion& motion, const JointMap& map,
                                             const RetargetConfig& config) {
  std::vector<int> joint_of_key;
  for (const KeyPoint& point : config.key_points) {
    auto it = map.joints.find(point.name);
    if (it == map.joints.end()) {
      throw std::runtime_error(motion.source + ": joint map '" + map.name +
                               "' has no joint for key point '" + point.name + "'");
    }
    const int joint = motion.skeleton.Find(it->second);
    if (joint < 0) {
      throw std::runtime_error(motion.source + ": key point '" + point.name +
                               "': the skeleton has "
                               "no joint '" +
                               it->second + "' (joint map '" + map.name + "')");
    }
    joint_of_key.push_back(joint);
  }
  std::vector<Eigen::Matrix3Xd> out;
  out.reserve(static_cast<size_t>(motion.num_frames()));
  const auto count = static_cast<Eigen::Index>(joint_of_key.size());
  for (const Eigen::Matrix3Xd& frame : motion.positions_m) {
    Eigen::Matrix3Xd points(3, count);
    for (Eigen::Index k = 0; k < count; ++k)
      points.col(k) = frame.col(joint_of_key[static_cast<size_t>(k)]);
    out.push_back(std::move(points));
  }
  return out;
}

std::vector<double> RobotSegmentLengths(const RobotModel& model, const RetargetConfig& config) {
  const std::vector<Eigen::Isometry3d> poses =
      ForwardKinematics(model, Eigen::Isometry3d::Identity(), model.default_positions());
  std::vector<double> lengths;
  for (const KeyPoint& point : config.key_points) {
    if (point.parent < 0) {
      lengths.push_back(0.0);
      continue;
    }
    const int parent_marker = config.key_points[static_cast<size_t>(point.parent)].robot_marker;
    lengths.push_back((MarkerPosition(model, poses, point.robot_marker) -
                       MarkerPosition(model, poses, parent_marker))
                          .norm());
  }
  return lengths;
}

void KeepOutOfBoxes(const RetargetConfig& config,
                    const std::vector<Eigen::Isometry3d>& X_world_link,
                    Eigen::Matrix3Xd* key_points,
                    const std::vector<Eigen::Vector3d>* extension_directions) {
  for (const KeepOutBox& box : config.keep_out_boxes) {
    const Eigen::Isometry3d& X = X_world_link[static_cast<size_t>(box.link)];
    const Eigen::Vector3d center = X * box.center_link;
    // World displacement that takes p out of the box sideways, or zero when p is outside.
    auto push = [&](const Eigen::Vector3d& p) -> Eigen::Vector3d {
      const Eigen::Vector3d u = X.linear().transpose() * (p - center);
      if ((u.array().abs() >= box.half_extents.array()).any()) return Eigen::Vector3d::Zero();
      const double dx = box.half_extents.x() - std::abs(u.x());
      const double dy = box.half_extents.y() - std::abs(u.y());
      Eigen::Vector3d d_local = Eigen::Vector3d::Zero();
      if (dx < dy) {
        d_local.x() = (u.x() >= 0.0 ? 1.0 : -1.0) * (dx + 1e-6);
      } else {
        d_local.y() = (u.y() >= 0.0 ? 1.0 : -1.0) * (dy + 1e-6);
      }
      return X.linear() * d_local;
    };
    for (size_t s = 0; s < config.keep_out_segments.size(); ++s) {
      const auto [a, b] = config.keep_out_segments[s];
      auto p_a = key_points->col(a);
      auto p_b = key_points->col(b);
      const Eigen::Vector3d d = push(p_a);
      p_a += d;
      p_b += d;
      // Points along the segment, then past its end by the extension (the hand beyond the
      // wrist): moving the end by along / t moves the point at t by along.
      const double length = (p_b - p_a).norm();
      const double extension = s < config.keep_out_extensions_m.size() && length > 1e-9
                                   ? config.keep_out_extensions_m[s] / length
                                   : 0.0;
      const bool directed = extension_directions != nullptr && s < extension_directions->size() &&
                            (*extension_directions)[s].squaredNorm() > 0.0;
      if (directed) {
        for (const double t : {0.25, 0.5, 0.75, 1.0}) p_b += push(p_a + t * (p_b - p_a)) / t;
        // Past the end along a fixed direction: moving the end moves the point as much.
        const double extension_m =
            s < config.keep_out_extensions_m.size() ? config.keep_out_extensions_m[s] : 0.0;
        for (const double past : {0.25, 0.5, 0.75, 1.0}) {
          p_b += push(p_b + past * extension_m * (*extension_directions)[s]);
        }
        continue;
      }
      for (const double t : {0.25, 0.5, 0.75, 1.0, 1.0 + 0.5 * extension, 1.0 + extension}) {
        const Eigen::Vector3d along = push(p_a + t * (p_b - p_a));
        p_b += along / t;
      }
    }
  }
}

Eigen::Matrix3Xd AdaptShape(const Eigen::Matrix3Xd& human_key_points, const RetargetConfig& config,
                            const std::vector<double>& robot_lengths,
                            const Eigen::Vector3d& root_world) {
  const auto count = static_cast<Eigen::Index>(config.key_points.size());
  Eigen::Matrix3Xd robot(3, count);
  for (Eigen::Index i = 0; i < count; ++i) {
    const KeyPoint& point = config.key_points[static_cast<size_t>(i)];
    if (point.parent < 0) {
      robot.col(i) = root_world;
      continue;
    }
    const Eigen::Vector3d segment = human_key_points.col(i) - human_key_points.col(point.parent);
    const double length = segment.norm();
    robot.col(i) = robot.col(point.parent);
    if (length > 1e-9) robot.col(i) += segment / length * robot_lengths[static_cast<size_t>(i)];
  }
  return robot;
}

}  // namespace rehearse::core
