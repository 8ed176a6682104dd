#include "hardware/face_board/servo_table.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <tuple>

namespace rehearse::hardware {
namespace {

std::string Num(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%g", v);
  return buffer;
}

std::string Where(const std::string& path, const YAML::Node& node, const std::string& key) {
  const YAML::Mark mark = node.Mark();
  return path + ":" + (mark.line >= 0 ? std::to_string(mark.line + 1) : std::string("?")) + ": " +
         key;
}

double Number(const std::string& path, const YAML::Node& node, const std::string& key) {
  double v = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, v) || !std::isfinite(v)) {
    throw std::runtime_error(Where(path, node, key) + ": expected a finite number, found '" +
                             (node.IsScalar() ? node.Scalar() : std::string("a list or map")) +
                             "'");
  }
  return v;
}

std::pair<double, double> Pair(const std::string& path, const YAML::Node& node,
                               const std::string& key) {
  if (!node.IsSequence() || node.size() != 2) {
    throw std::runtime_error(Where(path, node, key) + ": expected a list of two numbers");
  }
  return {Number(path, node[0], key + "[0]"), Number(path, node[1], key + "[1]")};
}

}  // namespace

int16_t ToCounts(double value, double counts_per_unit) {
  const double counts = std::round(value * counts_per_unit);
  if (!(counts > -32768.0)) return std::numeric_limits<int16_t>::min();  // also NaN
  if (counts > 32767.0) return std::numeric_limits<int16_t>::max();
  return static_cast<int16_t>(counts);
}

face_servo_config ToFirmwareServo(const FaceServo& s, const std::string& where) {
  const auto refuse = [&](const std::string& what) {
    throw std::invalid_argument(where + ": " + what);
  };
  const double max_value = 32767.0 / s.counts_per_unit;
  for (double v : {s.lower, s.upper, s.neutral}) {
    if (!std::isfinite(v) || std::fabs(v) > max_value) {
      refuse("range and neutral must lie within ±" + Num(max_value) + " (int16 counts), found " +
             Num(v));
    }
  }
  if (!(s.lower < s.upper)) {
    refuse("range: expected lo < hi, found [" + Num(s.lower) + ", " + Num(s.upper) + "]");
  }
  if (s.neutral < s.lower || s.neutral > s.upper) {
    refuse("neutral: expected a value within the range [" + Num(s.lower) + ", " + Num(s.upper) +
           "], found " + Num(s.neutral));
  }
  if (s.direction != 1 && s.direction != -1) {
    refuse("direction: expected 1 or -1, found " + std::to_string(s.direction));
  }
  for (double us : {s.pwm_at_lower_us, s.pwm_at_upper_us}) {
    if (!(us >= 100.0 && us <= 3000.0)) {
      refuse("pwm_us: expected pulse widths within 100 .. 3000 µs, found " + Num(us));
    }
  }
  const double slew_field = std::round(s.slew_limit * s.counts_per_unit / 10.0);
  if (!(slew_field >= 0.0 && slew_field <= 65535.0)) {
    refuse("slew_rad_s: expected 0 (no limit) .. " + Num(65535.0 * 10.0 / s.counts_per_unit) +
           ", found " + Num(s.slew_limit));
  }
  face_servo_config c{};
  c.lower = ToCounts(s.lower, s.counts_per_unit);
  c.upper = ToCounts(s.upper, s.counts_per_unit);
  c.neutral = ToCounts(s.neutral, s.counts_per_unit);
  if (c.lower >= c.upper) refuse("range: narrower than one count");
  c.pwm_at_lower_us = static_cast<uint16_t>(std::lround(s.pwm_at_lower_us));
  c.pwm_at_upper_us = static_cast<uint16_t>(std::lround(s.pwm_at_upper_us));
  c.slew_limit = static_cast<uint16_t>(slew_field);
  c.direction = static_cast<int8_t>(s.direction);
  c.flags = 0;
  return c;
}

face_board_settings ToFirmwareSettings(const FaceBoardConfig& config) {
  if (config.servos.empty() || config.servos.size() > FACE_MAX_SERVOS) {
    throw std::invalid_argument("face board: expected 1 .. 25 servos, found " +
                                std::to_string(config.servos.size()));
  }
  if (config.watchdog_ms < 20 || config.watchdog_ms > 60000) {
    throw std::invalid_argument("face board: watchdog timeout must be 20 .. 60000 ms, found " +
                                std::to_string(config.watchdog_ms));
  }
  if (config.telemetry_period_ms < 5 || config.telemetry_period_ms > 1000) {
    throw std::invalid_argument("face board: telemetry period must be 5 .. 1000 ms, found " +
                                std::to_string(config.telemetry_period_ms));
  }
  face_board_settings b{};
  b.watchdog_ms = static_cast<uint16_t>(config.watchdog_ms);
  b.telemetry_period_ms = static_cast<uint16_t>(config.telemetry_period_ms);
  b.servo_count = static_cast<uint8_t>(config.servos.size());
  return b;
}

std::vector<FaceServo> DefaultFaceServos() {
  std::vector<FaceServo> servos(FACE_MAX_SERVOS);
  for (size_t i = 0; i < servos.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "servo_%02zu", i);
    servos[i].id = static_cast<int>(i);
    servos[i].joint = name;
    servos[i].lower = -0.785;
    servos[i].upper = 0.785;
  }
  return servos;
}

std::vector<FaceServo> LoadFaceServos(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(path + ": cannot read the servo table");
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  const YAML::Node list = root.IsMap() ? root["servos"] : YAML::Node();
  if (!list || !list.IsSequence() || list.size() == 0) {
    throw std::runtime_error(path + ": expected a top-level 'servos:' list of servo maps");
  }
  if (list.size() > FACE_MAX_SERVOS) {
    throw std::runtime_error(Where(path, list, "servos") + ": the board has 25 channels, found " +
                             std::to_string(list.size()) + " servos");
  }
  std::vector<FaceServo> servos;
  std::vector<bool> seen(list.size(), false);
  for (size_t i = 0; i < list.size(); ++i) {
    const YAML::Node item = list[i];
    const std::string key = "servos[" + std::to_string(i) + "]";
    if (!item.IsMap()) throw std::runtime_error(Where(path, item, key) + ": expected a map");
    for (const auto& entry : item) {
      const std::string name = entry.first.as<std::string>();
      static const char* kKnown[] = {"id",        "joint",  "range",     "neutral",
                                     "direction", "pwm_us", "slew_rad_s"};
      if (std::find_if(std::begin(kKnown), std::end(kKnown),
                       [&](const char* k) { return name == k; }) == std::end(kKnown)) {
        throw std::runtime_error(Where(path, entry.first, key + "." + name) +
                                 ": unknown key (known: id, joint, range, neutral, direction, "
                                 "pwm_us, slew_rad_s)");
      }
    }
    for (const char* required : {"id", "joint", "range", "neutral", "direction", "pwm_us"}) {
      if (!item[required]) {
        throw std::runtime_error(Where(path, item, key) + ": missing key '" + required + "'");
      }
    }
    FaceServo s;
    const double id = Number(path, item["id"], key + ".id");
    if (id != std::floor(id) || id < 0 || id >= static_cast<double>(list.size())) {
      throw std::runtime_error(Where(path, item["id"], key + ".id") +
                               ": expected an integer 0 .. " + std::to_string(list.size() - 1) +
                               " (ids number the channels), found " + Num(id));
    }
    s.id = static_cast<int>(id);
    if (seen[static_cast<size_t>(s.id)]) {
      throw std::runtime_error(Where(path, item["id"], key + ".id") + ": id " +
                               std::to_string(s.id) + " appears twice");
    }
    seen[static_cast<size_t>(s.id)] = true;
    if (!item["joint"].IsScalar() || item["joint"].Scalar().empty()) {
      throw std::runtime_error(Where(path, item["joint"], key + ".joint") +
                               ": expected a joint name");
    }
    s.joint = item["joint"].Scalar();
    std::tie(s.lower, s.upper) = Pair(path, item["range"], key + ".range");
    s.neutral = Number(path, item["neutral"], key + ".neutral");
    const double direction = Number(path, item["direction"], key + ".direction");
    s.direction = direction == 1.0 ? 1 : direction == -1.0 ? -1 : 0;
    if (s.direction == 0) {
      throw std::runtime_error(Where(path, item["direction"], key + ".direction") +
                               ": expected 1 or -1, found " + Num(direction));
    }
    std::tie(s.pwm_at_lower_us, s.pwm_at_upper_us) = Pair(path, item["pwm_us"], key + ".pwm_us");
    if (item["slew_rad_s"]) s.slew_limit = Number(path, item["slew_rad_s"], key + ".slew_rad_s");
    try {
      (void)ToFirmwareServo(s, key);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(Where(path, item, "") + e.what());
    }
    servos.push_back(s);
  }
  std::sort(servos.begin(), servos.end(),
            [](const FaceServo& a, const FaceServo& b) { return a.id < b.id; });
  return servos;
}

}  // namespace rehearse::hardware
