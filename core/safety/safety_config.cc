#include "core/safety/safety_config.h"

#include <cmath>
#include <functional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <variant>

#include <yaml-cpp/yaml.h>

namespace rehearse::core {
namespace {

using Field =
    std::variant<double*, int*, bool*, std::vector<std::string>*, std::map<std::string, double>*>;

// Every key of the file, section by section, with where its value lives. One table serves
// reading, writing and the list of known keys, so they cannot drift apart.
std::vector<std::pair<std::string, std::vector<std::pair<std::string, Field>>>> Fields(
    SafetyConfig& c) {
  auto& pr = c.physics_replay;
  return {
      {"joint_position", {{"margin_rad", &c.joint_position.margin_rad}}},
      {"joint_velocity",
       {{"limit_scale", &c.joint_velocity.limit_scale},
        {"overrides", &c.joint_velocity.overrides}}},
      {"joint_acceleration",
       {{"default_limit_rad_s2", &c.joint_acceleration.default_limit_rad_s2},
        {"default_limit_m_s2", &c.joint_acceleration.default_limit_m_s2},
        {"overrides", &c.joint_acceleration.overrides}}},
      {"self_collision",
       {{"penetration_tolerance_m", &c.self_collision.penetration_tolerance_m},
        {"allowed_pairs", &c.self_collision.allowed_pairs}}},
      {"ground",
       {{"foot_links", &c.ground.foot_links},
        {"penetration_tolerance_m", &c.ground.penetration_tolerance_m},
        {"contact_distance_m", &c.ground.contact_distance_m}}},
      {"balance",
       {{"contact_distance_m", &c.balance.contact_distance_m},
        {"margin_m", &c.balance.margin_m},
        {"zmp_window_s", &c.balance.zmp_window_s}}},
      {"physics_replay",
       {{"rate_hz", &pr.rate_hz},
        {"release_rate_hz", &pr.release_rate_hz},
        {"hold_stance", &pr.hold_stance},
        {"solver_iterations", &pr.solver_iterations},
        {"assisted_solver_iterations", &pr.assisted_solver_iterations},
        {"stiffness_per_effort", &pr.stiffness_per_effort},
        {"damping_s", &pr.damping_s},
        {"settle_s", &pr.settle_s},
        {"max_pelvis_drop_m", &pr.max_pelvis_drop_m},
        {"max_tilt_rad", &pr.max_tilt_rad},
        {"fail_on_non_foot_contact", &pr.fail_on_non_foot_contact},
        {"max_tracking_error_rad", &pr.max_tracking_error_rad},
        {"lock_fingers", &pr.lock_fingers},
        {"assist_linear_stiffness", &pr.assist_linear_stiffness},
        {"assist_linear_damping", &pr.assist_linear_damping},
        {"assist_angular_stiffness", &pr.assist_angular_stiffness},
        {"assist_angular_damping", &pr.assist_angular_damping}}},
  };
}

[[noreturn]] void Fail(const std::string& file, const YAML::Node& node, const std::string& key,
                       const std::string& message) {
  throw std::runtime_error(file + ":" + std::to_string(node.Mark().line + 1) + ": key '" + key +
                           "': " + message);
}

std::string Found(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  return "nothing";
}

double ReadNumber(const std::string& file, const YAML::Node& node, const std::string& key) {
  double v = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, v) || !std::isfinite(v)) {
    Fail(file, node, key, "expected a finite number, found " + Found(node));
  }
  return v;
}

void Read(const std::string& file, const YAML::Node& node, const std::string& key, Field field) {
  std::visit(
      [&](auto* target) {
        using T = std::remove_pointer_t<decltype(target)>;
        if constexpr (std::is_same_v<T, double>) {
          *target = ReadNumber(file, node, key);
        } else if constexpr (std::is_same_v<T, int>) {
          int v = 0;
          if (!node.IsScalar() || !YAML::convert<int>::decode(node, v)) {
            Fail(file, node, key, "expected an integer, found " + Found(node));
          }
          *target = v;
        } else if constexpr (std::is_same_v<T, bool>) {
          bool v = false;
          if (!node.IsScalar() || !YAML::convert<bool>::decode(node, v)) {
            Fail(file, node, key, "expected true or false, found " + Found(node));
          }
          *target = v;
        } else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
          if (!node.IsSequence()) Fail(file, node, key, "expected a list, found " + Found(node));
          target->clear();
          for (const YAML::Node& item : node) {
            if (!item.IsScalar()) Fail(file, item, key, "expected a name, found " + Found(item));
            target->push_back(item.Scalar());
          }
        } else {
          if (!node.IsMap()) {
            Fail(file, node, key, "expected a map of joint: limit, found " + Found(node));
          }
          target->clear();
          for (const auto& kv : node) {
            (*target)[kv.first.Scalar()] =
                ReadNumber(file, kv.second, key + "." + kv.first.Scalar());
          }
        }
      },
      field);
}

std::string FormatDouble(double v) {
  std::ostringstream out;
  out.precision(12);
  out << v;
  std::string s = out.str();
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

}  // namespace

SafetyConfig LoadSafetyConfig(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(path + ": cannot open safety config");
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  SafetyConfig config;
  if (root.IsNull()) return config;
  if (!root.IsMap()) {
    throw std::runtime_error(path + ": expected a map of check sections, found " + Found(root));
  }
  auto fields = Fields(config);
  for (const auto& section_kv : root) {
    const std::string section = section_kv.first.Scalar();
    auto it = std::find_if(fields.begin(), fields.end(),
                           [&](const auto& s) { return s.first == section; });
    if (it == fields.end()) {
      std::string known;
      for (const auto& s : fields) known += (known.empty() ? "" : ", ") + s.first;
      Fail(path, section_kv.first, section, "unknown section (expected one of " + known + ")");
    }
    const YAML::Node& body = section_kv.second;
    if (body.IsNull()) continue;
    if (!body.IsMap()) Fail(path, body, section, "expected a map, found " + Found(body));
    for (const auto& kv : body) {
      const std::string key = kv.first.Scalar();
      auto field = std::find_if(it->second.begin(), it->second.end(),
                                [&](const auto& f) { return f.first == key; });
      if (field == it->second.end()) {
        std::string known;
        for (const auto& f : it->second) known += (known.empty() ? "" : ", ") + f.first;
        Fail(path, kv.first, section + "." + key, "unknown key (expected one of " + known + ")");
      }
      Read(path, kv.second, section + "." + key, field->second);
    }
  }
  return config;
}

std::string SafetyConfigToYaml(const SafetyConfig& config_in) {
  SafetyConfig config = config_in;
  std::ostringstream out;
  for (const auto& [section, fields] : Fields(config)) {
    out << section << ":\n";
    for (const auto& [key, field] : fields) {
      out << "  " << key << ":";
      std::visit(
          [&](auto* value) {
            using T = std::remove_pointer_t<decltype(value)>;
            if constexpr (std::is_same_v<T, double>) {
              out << " " << FormatDouble(*value) << "\n";
            } else if constexpr (std::is_same_v<T, int>) {
              out << " " << *value << "\n";
            } else if constexpr (std::is_same_v<T, bool>) {
              out << (*value ? " true" : " false") << "\n";
            } else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
              out << " [";
              for (size_t i = 0; i < value->size(); ++i) out << (i ? ", " : "") << (*value)[i];
              out << "]\n";
            } else {
              if (value->empty()) out << " {}";
              out << "\n";
              for (const auto& [name, limit] : *value) {
                out << "    " << name << ": " << FormatDouble(limit) << "\n";
              }
            }
          },
          field);
    }
  }
  return out.str();
}

}  // namespace rehearse::core
