#include "core/face/servo_spec.h"

#include <cmath>
#include <fstream>
#include <set>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace rehearse::core {
namespace {

constexpr double kMinPulseUs = 400.0;
constexpr double kMaxPulseUs = 2600.0;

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

std::string Number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.6g", v);
  return buffer;
}

double ReadNumber(const std::string& file, const YAML::Node& node, const std::string& key) {
  double v = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, v) || !std::isfinite(v)) {
    Fail(file, node, key, "expected a finite number, found " + Found(node));
  }
  return v;
}

std::pair<double, double> ReadPair(const std::string& file, const YAML::Node& node,
                                   const std::string& key) {
  if (!node.IsSequence() || node.size() != 2) {
    Fail(file, node, key, "expected a list of two numbers [lower, upper], found " + Found(node));
  }
  return {ReadNumber(file, node[0], key + "[0]"), ReadNumber(file, node[1], key + "[1]")};
}

}  // namespace

int ServoSpec::FindJoint(const std::string& joint) const {
  for (const Servo& servo : servos) {
    if (servo.joint == joint) return servo.id;
  }
  return -1;
}

std::vector<double> ServoSpec::neutral_positions() const {
  std::vector<double> neutral;
  for (const Servo& servo : servos) neutral.push_back(servo.neutral);
  return neutral;
}

double PulseWidthUs(const Servo& servo, double position) {
  const double fraction = (position - servo.lower) / (servo.upper - servo.lower);
  const double at_lower = servo.direction > 0 ? servo.pwm_lower_us : servo.pwm_upper_us;
  const double at_upper = servo.direction > 0 ? servo.pwm_upper_us : servo.pwm_lower_us;
  return at_lower + fraction * (at_upper - at_lower);
}

ServoSpec LoadServoSpec(const std::string& path, const RobotModel* model) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(path + ": cannot open");
  } catch (const YAML::ParserException& e) {
    throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) +
                             ": not valid YAML: " + e.msg);
  }
  if (!root.IsMap()) Fail(path, root, "(top level)", "expected a map with key 'servos'");
  for (const auto& item : root) {
    if (item.first.Scalar() != "servos") {
      Fail(path, item.first, item.first.Scalar(), "unknown key (expected 'servos')");
    }
  }
  const YAML::Node list = root["servos"];
  if (!list.IsSequence() || list.size() == 0) {
    Fail(path, list.IsDefined() ? list : root, "servos",
         "expected a non-empty list of servos, found " + Found(list));
  }
  ServoSpec spec;
  spec.source = path;
  spec.servos.resize(list.size());
  std::vector<bool> have(list.size(), false);
  std::set<std::string> joints;
  for (size_t k = 0; k < list.size(); ++k) {
    const YAML::Node node = list[k];
    const std::string at = "servos[" + std::to_string(k) + "]";
    if (!node.IsMap()) Fail(path, node, at, "expected a map, found " + Found(node));
    static const std::set<std::string> kKeys = {"id",        "joint",  "range",      "neutral",
                                                "direction", "pwm_us", "description"};
    for (const auto& item : node) {
      if (kKeys.count(item.first.Scalar()) == 0) {
        Fail(path, item.first, at + "." + item.first.Scalar(),
             "unknown key (expected id, joint, range, neutral, direction, pwm_us, description)");
      }
    }
    for (const char* key : {"id", "joint", "range", "neutral", "direction", "pwm_us"}) {
      if (!node[key].IsDefined()) Fail(path, node, at, std::string("missing key '") + key + "'");
    }
    Servo servo;
    const double id = ReadNumber(path, node["id"], at + ".id");
    if (id != std::floor(id) || id < 0 || id >= static_cast<double>(list.size())) {
      Fail(path, node["id"], at + ".id",
           "expected a whole channel number 0.." + std::to_string(list.size() - 1) + ", found " +
               Found(node["id"]));
    }
    servo.id = static_cast<int>(id);
    if (have[static_cast<size_t>(servo.id)]) {
      Fail(path, node["id"], at + ".id", "channel " + std::to_string(servo.id) + " given twice");
    }
    have[static_cast<size_t>(servo.id)] = true;
    if (!node["joint"].IsScalar() || node["joint"].Scalar().empty()) {
      Fail(path, node["joint"], at + ".joint",
           "expected a joint name, found " + Found(node["joint"]));
    }
    servo.joint = node["joint"].Scalar();
    if (!joints.insert(servo.joint).second) {
      Fail(path, node["joint"], at + ".joint",
           "joint '" + servo.joint + "' is driven by another servo already");
    }
    std::tie(servo.lower, servo.upper) = ReadPair(path, node["range"], at + ".range");
    if (!(servo.lower < servo.upper)) {
      Fail(path, node["range"], at + ".range",
           "expected lower < upper, found [" + Number(servo.lower) + ", " + Number(servo.upper) +
               "]");
    }
    servo.neutral = ReadNumber(path, node["neutral"], at + ".neutral");
    if (servo.neutral < servo.lower || servo.neutral > servo.upper) {
      Fail(path, node["neutral"], at + ".neutral",
           "expected a rest position inside the range [" + Number(servo.lower) + ", " +
               Number(servo.upper) + "], found " + Number(servo.neutral));
    }
    const double direction = ReadNumber(path, node["direction"], at + ".direction");
    if (direction != 1.0 && direction != -1.0) {
      Fail(path, node["direction"], at + ".direction",
           "expected 1 or -1, found " + Found(node["direction"]));
    }
    servo.direction = static_cast<int>(direction);
    std::tie(servo.pwm_lower_us, servo.pwm_upper_us) =
        ReadPair(path, node["pwm_us"], at + ".pwm_us");
    for (double us : {servo.pwm_lower_us, servo.pwm_upper_us}) {
      if (us < kMinPulseUs || us > kMaxPulseUs) {
        Fail(path, node["pwm_us"], at + ".pwm_us",
             "expected pulse widths within 400..2600 us, found " + Number(us));
      }
    }
    if (servo.pwm_lower_us == servo.pwm_upper_us) {
      Fail(path, node["pwm_us"], at + ".pwm_us", "expected two different pulse widths");
    }
    if (node["description"].IsDefined()) {
      if (!node["description"].IsScalar()) {
        Fail(path, node["description"], at + ".description", "expected text");
      }
      servo.description = node["description"].Scalar();
    }
    if (model != nullptr) {
      const int j = model->FindJoint(servo.joint);
      if (j < 0) {
        Fail(path, node["joint"], at + ".joint",
             "robot '" + model->name() + "' has no joint '" + servo.joint + "'");
      }
      const Joint& joint = model->joint(j);
      if (joint.type != JointType::kRevolute && joint.type != JointType::kPrismatic) {
        Fail(path, node["joint"], at + ".joint",
             "expected a revolute or prismatic joint, found a " +
                 std::string(JointTypeName(joint.type)) + " joint");
      }
      if (servo.lower < joint.lower || servo.upper > joint.upper) {
        Fail(path, node["range"], at + ".range",
             "range [" + Number(servo.lower) + ", " + Number(servo.upper) +
                 "] leaves the URDF limits of '" + servo.joint + "' [" + Number(joint.lower) +
                 ", " + Number(joint.upper) + "]");
      }
    }
    spec.servos[static_cast<size_t>(servo.id)] = servo;
  }
  if (model != nullptr) {
    std::string unserved;
    for (const Joint& joint : model->joints()) {
      if (joint.type == JointType::kFixed || joint.mimic) continue;
      if (joints.count(joint.name) == 0) unserved += (unserved.empty() ? "" : ", ") + joint.name;
    }
    if (!unserved.empty()) {
      Fail(path, list, "servos",
           "robot '" + model->name() + "' has joints no servo drives: " + unserved);
    }
  }
  return spec;
}

}  // namespace rehearse::core
