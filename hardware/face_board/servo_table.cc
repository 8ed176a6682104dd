#include "hardware/face_board/servo_table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace rehearse::hardware {
namespace {

std::string Num(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%g", v);
  return buffer;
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

std::vector<FaceServo> FaceServosFromSpec(const core::ServoSpec& spec,
                                          const core::RobotModel* model, FaceServoOptions options) {
  const std::string source = spec.source.empty() ? std::string("servo spec") : spec.source;
  if (spec.servos.empty() || spec.servos.size() > FACE_MAX_SERVOS) {
    throw std::runtime_error(source + ": the face board has 1 .. 25 channels, found " +
                             std::to_string(spec.servos.size()) + " servos");
  }
  std::vector<FaceServo> servos;
  for (size_t i = 0; i < spec.servos.size(); ++i) {
    const core::Servo& in = spec.servos[i];
    FaceServo s;
    s.id = in.id;
    s.joint = in.joint;
    s.lower = in.lower;
    s.upper = in.upper;
    s.neutral = in.neutral;
    s.direction = in.direction;
    s.pwm_at_lower_us = in.pwm_lower_us;
    s.pwm_at_upper_us = in.pwm_upper_us;
    s.slew_limit = options.slew_rad_s;
    if (model != nullptr) {
      const int j = model->FindJoint(in.joint);
      if (j >= 0 && model->joint(j).type == core::JointType::kPrismatic) {
        s.counts_per_unit = FACE_COUNTS_PER_M;
        s.slew_limit = options.slew_m_s;
      }
    }
    const std::string where = source + ": servos[" + std::to_string(i) + "] (" + in.joint + ")";
    if (s.id != static_cast<int>(i)) {
      throw std::runtime_error(where + ": expected id " + std::to_string(i) + ", found " +
                               std::to_string(s.id));
    }
    try {
      (void)ToFirmwareServo(s, where);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(e.what());
    }
    servos.push_back(s);
  }
  return servos;
}

}  // namespace rehearse::hardware
