#include "core/face/motion_templates.h"

#include <cmath>
#include <set>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "core/face/blendshapes.h"

namespace rehearse::core {
namespace {

constexpr double kPi = 3.14159265358979323846;

[[noreturn]] void Fail(const std::string& file, const YAML::Node& node, const std::string& key,
                       const std::string& what) {
  const int line = node.IsDefined() ? node.Mark().line + 1 : 0;
  throw std::runtime_error(file + ":" + std::to_string(line) + ": " + key + ": " + what);
}

std::string Found(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  return node.IsSequence() ? "a list" : "a map";
}

double ReadNumber(const std::string& file, const YAML::Node& node, const std::string& key) {
  double v = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, v) || !std::isfinite(v)) {
    Fail(file, node, key, "expected a finite number, found " + Found(node));
  }
  return v;
}

void CheckKeys(const std::string& file, const YAML::Node& node, const std::string& at,
               const std::set<std::string>& keys) {
  if (!node.IsMap()) Fail(file, node, at, "expected a map, found " + Found(node));
  for (const auto& item : node) {
    if (keys.count(item.first.Scalar()) == 0) {
      std::string expected;
      for (const std::string& k : keys) expected += (expected.empty() ? "" : ", ") + k;
      Fail(file, item.first, at + "." + item.first.Scalar(),
           "unknown key (expected " + expected + ")");
    }
  }
}

Eigen::VectorXd ReadWeights(const std::string& file, const YAML::Node& node,
                            const std::string& at) {
  if (!node.IsMap() || node.size() == 0) {
    Fail(file, node, at, "expected a map {blendshape: weight, ...}, found " + Found(node));
  }
  Eigen::VectorXd x = Eigen::VectorXd::Zero(kNumFaceInputs);
  for (const auto& item : node) {
    const std::string name = item.first.Scalar();
    const std::string key = at + "." + name;
    const int input = FindFaceInput(name);
    if (input < 0) {
      Fail(file, item.first, key,
           "unknown blendshape (expected an ARKit name such as 'eyeBlinkLeft' or "
           "headYaw/headPitch/headRoll)");
    }
    const double v = ReadNumber(file, item.second, key);
    if (input < kNumBlendshapes ? (v < 0.0 || v > 1.0) : std::abs(v) > kPi) {
      Fail(file, item.second, key,
           input < kNumBlendshapes
               ? "expected a weight in [0, 1], found " + Found(item.second)
               : "expected an angle within ±pi rad, found " + Found(item.second));
    }
    if (x(input) != 0.0) Fail(file, item.first, key, "given twice");
    x(input) = v;
  }
  return x;
}

int ServoOfJoint(const std::string& file, const YAML::Node& node, const std::string& key,
                 const ServoSpec& spec) {
  if (!node.IsScalar()) Fail(file, node, key, "expected a joint name, found " + Found(node));
  const int servo = spec.FindJoint(node.Scalar());
  if (servo < 0) {
    Fail(file, node, key, "no servo of " + spec.source + " drives joint '" + node.Scalar() + "'");
  }
  return servo;
}

}  // namespace

MotionTemplates LoadMotionTemplates(const std::string& path, const ServoSpec& spec) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(path + ": cannot open");
  } catch (const YAML::ParserException& e) {
    throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) +
                             ": not valid YAML: " + e.msg);
  }
  CheckKeys(path, root, "(top level)", {"templates", "symmetric_pairs", "calibration"});
  MotionTemplates out;
  out.source = path;
  const YAML::Node list = root["templates"];
  if (!list.IsSequence()) Fail(path, root, "templates", "expected a list, found " + Found(list));
  out.templates.resize(static_cast<size_t>(spec.size()));
  std::vector<bool> have(static_cast<size_t>(spec.size()), false);
  for (size_t k = 0; k < list.size(); ++k) {
    const YAML::Node node = list[k];
    const std::string at = "templates[" + std::to_string(k) + "]";
    CheckKeys(path, node, at, {"servo", "joint", "action", "at", "blendshapes", "opposite"});
    for (const char* key : {"servo", "joint", "at", "blendshapes"}) {
      if (!node[key].IsDefined()) Fail(path, node, at, std::string("missing key '") + key + "'");
    }
    MotionTemplate t;
    const double id = ReadNumber(path, node["servo"], at + ".servo");
    if (id != std::floor(id) || id < 0 || id >= spec.size()) {
      Fail(path, node["servo"], at + ".servo",
           "expected a servo id 0.." + std::to_string(spec.size() - 1) + ", found " +
               Found(node["servo"]));
    }
    t.servo = static_cast<int>(id);
    const Servo& servo = spec.servos[static_cast<size_t>(t.servo)];
    if (have[static_cast<size_t>(t.servo)]) {
      Fail(path, node["servo"], at + ".servo",
           "servo " + std::to_string(t.servo) + " has a template already");
    }
    have[static_cast<size_t>(t.servo)] = true;
    t.joint = node["joint"].IsScalar() ? node["joint"].Scalar() : "";
    if (t.joint != servo.joint) {
      Fail(path, node["joint"], at + ".joint",
           "servo " + std::to_string(t.servo) + " drives '" + servo.joint + "', found " +
               Found(node["joint"]));
    }
    const std::string end = node["at"].IsScalar() ? node["at"].Scalar() : "";
    if (end != "lower" && end != "upper") {
      Fail(path, node["at"], at + ".at", "expected lower or upper, found " + Found(node["at"]));
    }
    t.at_upper = end == "upper";
    const double end_position = t.at_upper ? servo.upper : servo.lower;
    const double other_position = t.at_upper ? servo.lower : servo.upper;
    if (end_position == servo.neutral) {
      Fail(path, node["at"], at + ".at",
           "the " + end + " end of servo " + std::to_string(t.servo) +
               " is its neutral position: the template would not move it");
    }
    t.pose.action = node["action"].IsDefined() ? node["action"].Scalar() : "";
    t.pose.x = ReadWeights(path, node["blendshapes"], at + ".blendshapes");
    if (node["opposite"].IsDefined()) {
      const YAML::Node opposite = node["opposite"];
      CheckKeys(path, opposite, at + ".opposite", {"action", "blendshapes"});
      if (other_position == servo.neutral) {
        Fail(path, opposite, at + ".opposite",
             "the other end of servo " + std::to_string(t.servo) +
                 " is its neutral position: nothing to show there");
      }
      TemplatePose pose;
      pose.action = opposite["action"].IsDefined() ? opposite["action"].Scalar() : "";
      pose.x = ReadWeights(path, opposite["blendshapes"], at + ".opposite.blendshapes");
      t.opposite = pose;
    }
    out.templates[static_cast<size_t>(t.servo)] = std::move(t);
  }
  for (int s = 0; s < spec.size(); ++s) {
    if (!have[static_cast<size_t>(s)]) {
      Fail(path, list, "templates",
           "servo " + std::to_string(s) + " ('" + spec.servos[static_cast<size_t>(s)].joint +
               "') has no template");
    }
  }
  std::vector<bool> paired(static_cast<size_t>(spec.size()), false);
  if (const YAML::Node pairs = root["symmetric_pairs"]; pairs.IsDefined()) {
    if (!pairs.IsSequence()) Fail(path, pairs, "symmetric_pairs", "expected a list of pairs");
    for (size_t k = 0; k < pairs.size(); ++k) {
      const std::string at = "symmetric_pairs[" + std::to_string(k) + "]";
      if (!pairs[k].IsSequence() || pairs[k].size() != 2) {
        Fail(path, pairs[k], at, "expected [joint, joint], found " + Found(pairs[k]));
      }
      const int a = ServoOfJoint(path, pairs[k][0], at + "[0]", spec);
      const int b = ServoOfJoint(path, pairs[k][1], at + "[1]", spec);
      if (a == b) Fail(path, pairs[k], at, "expected two different servos");
      for (int s : {a, b}) {
        if (paired[static_cast<size_t>(s)]) {
          Fail(path, pairs[k], at,
               "servo '" + spec.servos[static_cast<size_t>(s)].joint + "' is in a pair already");
        }
        paired[static_cast<size_t>(s)] = true;
      }
      out.symmetric_pairs.emplace_back(a, b);
    }
  }
  if (const YAML::Node calibration = root["calibration"]; calibration.IsDefined()) {
    if (!calibration.IsSequence()) Fail(path, calibration, "calibration", "expected a list");
    for (size_t k = 0; k < calibration.size(); ++k) {
      const std::string at = "calibration[" + std::to_string(k) + "]";
      const YAML::Node node = calibration[k];
      CheckKeys(path, node, at, {"blendshapes", "servos"});
      CalibrationPair pair;
      pair.x = ReadWeights(path, node["blendshapes"], at + ".blendshapes");
      const std::vector<double> neutral = spec.neutral_positions();
      pair.servo_positions = Eigen::Map<const Eigen::VectorXd>(neutral.data(), spec.size());
      const YAML::Node servos = node["servos"];
      if (!servos.IsMap() || servos.size() == 0) {
        Fail(path, servos.IsDefined() ? servos : node, at + ".servos",
             "expected a map {joint: position, ...}, found " + Found(servos));
      }
      for (const auto& item : servos) {
        const std::string key = at + ".servos." + item.first.Scalar();
        const int s = ServoOfJoint(path, item.first, key, spec);
        const Servo& servo = spec.servos[static_cast<size_t>(s)];
        const double v = ReadNumber(path, item.second, key);
        if (v < servo.lower || v > servo.upper) {
          Fail(path, item.second, key,
               "expected a position inside the servo range [" + std::to_string(servo.lower) + ", " +
                   std::to_string(servo.upper) + "], found " + Found(item.second));
        }
        pair.servo_positions(s) = v;
      }
      out.calibration.push_back(std::move(pair));
    }
  }
  return out;
}

}  // namespace rehearse::core
