#include "core/behaviour/clip.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <stdexcept>

#include "core/behaviour/ramp.h"
#include "core/behaviour/yaml_input.h"

namespace rehearse::core {
namespace {

std::string Location(const YamlAt& at, const YAML::Node& node) {
  return at.file + ":" + std::to_string(node.Mark().line + 1) + ": key '" + at.key + "'";
}

}  // namespace

Clip LoadClip(const std::string& path) {
  const YAML::Node root = LoadYamlFile(path, "clip");
  const YamlAt top{path, ""};
  if (!root.IsMap()) {
    throw std::runtime_error(path +
                             ": expected a map with keys description, robot, duration_s, "
                             "keyframes; found " +
                             YamlFound(root));
  }
  YamlCheckMap(top, root, {"description", "robot", "duration_s", "keyframes"});
  for (const char* required : {"robot", "duration_s", "keyframes"}) {
    if (!root[required]) YamlFail(top.Child(required), root, "missing (required)");
  }
  Clip clip;
  clip.source = path;
  clip.name = std::filesystem::path(path).stem().string();
  if (root["description"]) {
    clip.description = YamlString(top.Child("description"), root["description"]);
  }
  clip.robot = YamlString(top.Child("robot"), root["robot"]);
  clip.duration_s = YamlPositiveNumber(top.Child("duration_s"), root["duration_s"]);

  const YamlAt frames_at = top.Child("keyframes");
  const YAML::Node frames = root["keyframes"];
  if (!frames.IsSequence() || frames.size() == 0) {
    YamlFail(frames_at, frames,
             "expected a non-empty list of keyframes, found " + YamlFound(frames));
  }
  double previous_s = 0.0;
  for (size_t i = 0; i < frames.size(); ++i) {
    const YamlAt at = frames_at.Item(i);
    const YAML::Node frame = frames[i];
    YamlCheckMap(at, frame, {"time_s", "joints"});
    if (!frame["time_s"]) YamlFail(at.Child("time_s"), frame, "missing (required)");
    ClipKeyframe key;
    key.location = Location(at, frame);
    key.time_s = YamlNumber(at.Child("time_s"), frame["time_s"]);
    if (!(key.time_s > previous_s) || !(key.time_s < clip.duration_s)) {
      YamlFail(at.Child("time_s"), frame["time_s"],
               "expected a time after the previous keyframe (" + std::to_string(previous_s) +
                   " s) and before duration_s (" + std::to_string(clip.duration_s) + " s), found " +
                   YamlFound(frame["time_s"]) + " (the clip starts and ends standing by itself)");
    }
    previous_s = key.time_s;
    if (frame["joints"]) {
      const YamlAt joints_at = at.Child("joints");
      const YAML::Node joints = frame["joints"];
      if (!joints.IsMap()) {
        YamlFail(joints_at, joints,
                 "expected a map of joint: position, found " + YamlFound(joints));
      }
      std::set<std::string> seen;
      for (const auto& kv : joints) {
        const std::string name = YamlString(joints_at, kv.first);
        const YamlAt joint_at = joints_at.Child(name);
        if (!seen.insert(name).second) YamlFail(joint_at, kv.first, "joint given twice");
        key.joints.push_back({name, YamlNumber(joint_at, kv.second), Location(joint_at, kv.first)});
      }
    }
    clip.keyframes.push_back(std::move(key));
  }
  return clip;
}

void CheckClip(const Clip& clip, const RobotModel& model) {
  if (clip.robot != model.name()) {
    throw std::runtime_error(clip.source + ": key 'robot': the clip is written for '" + clip.robot +
                             "', not for robot '" + model.name() + "'");
  }
  const Eigen::VectorXd lower = model.lower_limits();
  const Eigen::VectorXd upper = model.upper_limits();
  for (const ClipKeyframe& key : clip.keyframes) {
    for (const ClipJointValue& v : key.joints) {
      const int k = model.FindPosition(v.joint);
      if (k < 0) {
        throw std::runtime_error(v.location + ": robot '" + model.name() +
                                 "' has no movable joint '" + v.joint + "'");
      }
      if (v.value < lower[k] || v.value > upper[k]) {
        throw std::runtime_error(v.location + ": " + std::to_string(v.value) +
                                 " is outside the joint's limits [" + std::to_string(lower[k]) +
                                 ", " + std::to_string(upper[k]) + "]");
      }
    }
  }
}

ClipCurve::ClipCurve(const Clip& clip, const RobotModel& model) {
  CheckClip(clip, model);
  const Eigen::VectorXd standing = model.default_positions();
  times_s_.push_back(0.0);
  poses_.push_back(standing);
  for (const ClipKeyframe& key : clip.keyframes) {
    Eigen::VectorXd pose = poses_.back();
    for (const ClipJointValue& v : key.joints) pose[model.FindPosition(v.joint)] = v.value;
    model.EnforceMimic(&pose);
    times_s_.push_back(key.time_s);
    poses_.push_back(std::move(pose));
  }
  times_s_.push_back(clip.duration_s);
  poses_.push_back(standing);
}

Eigen::VectorXd ClipCurve::Pose(double t_s) const {
  if (t_s <= 0.0) return poses_.front();
  if (t_s >= times_s_.back()) return poses_.back();
  const size_t i = static_cast<size_t>(std::upper_bound(times_s_.begin(), times_s_.end(), t_s) -
                                       times_s_.begin());
  const double t0 = times_s_[i - 1];
  const double t1 = times_s_[i];
  const double s = MinimumJerk((t_s - t0) / (t1 - t0));
  return poses_[i - 1] + s * (poses_[i] - poses_[i - 1]);
}

JointTrajectory SampleClip(const Clip& clip, const RobotModel& model, double fps) {
  if (!(fps > 0.0) || !std::isfinite(fps)) {
    throw std::invalid_argument("SampleClip: fps must be positive, got " + std::to_string(fps));
  }
  const ClipCurve curve(clip, model);
  const int last = static_cast<int>(std::ceil(clip.duration_s * fps - 1e-9));
  JointTrajectory out;
  out.joint_names = model.position_names();
  out.source = clip.source;
  out.positions.resize(last + 1, model.num_positions());
  for (int f = 0; f <= last; ++f) {
    const double t = f / fps;
    out.times_s.push_back(t);
    out.positions.row(f) = curve.Pose(t).transpose();
  }
  return out;
}

std::string DefaultClipDir() { return std::string(REHEARSE_ASSET_DIR) + "/motions/clips"; }

ClipLibrary::ClipLibrary(const std::string& dir) : dir_(dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw std::runtime_error(dir + ": not a folder of clips (*.yaml)");
  }
  std::vector<std::string> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    if (entry.is_regular_file() && entry.path().extension() == ".yaml") {
      files.push_back(entry.path().string());
    }
  }
  std::sort(files.begin(), files.end());
  for (const std::string& file : files) clips_.push_back(LoadClip(file));
}

const Clip* ClipLibrary::Find(std::string_view name) const {
  for (const Clip& clip : clips_) {
    if (clip.name == name) return &clip;
  }
  return nullptr;
}

const Clip& ClipLibrary::Get(std::string_view name) const {
  const Clip* clip = Find(name);
  if (clip == nullptr) {
    throw std::runtime_error("unknown clip '" + std::string(name) +
                             "' (built-in clips: " + NameList() + ")");
  }
  return *clip;
}

std::string ClipLibrary::NameList() const {
  std::string names;
  for (const Clip& clip : clips_) names += (names.empty() ? "" : ", ") + clip.name;
  return names;
}

}  // namespace rehearse::core
