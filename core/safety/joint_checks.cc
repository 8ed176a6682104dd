#include "core/safety/joint_checks.h"

#include <cmath>
#include <stdexcept>

namespace rehearse::core {
namespace {

bool IsPrismatic(const RobotModel& model, int k) {
  return model.joint(model.joint_of_q(k)).type == JointType::kPrismatic;
}

double OverrideOr(const std::map<std::string, double>& overrides, const std::string& name,
                  double fallback) {
  auto it = overrides.find(name);
  return it == overrides.end() ? fallback : it->second;
}

}  // namespace

void ValidateJointOverrides(const std::map<std::string, double>& overrides, const RobotModel& model,
                            const std::string& key) {
  for (const auto& [name, limit] : overrides) {
    if (model.FindPosition(name) < 0) {
      throw std::invalid_argument(key + ": '" + name + "' is not a moving joint of robot '" +
                                  model.name() + "'");
    }
    if (!(limit > 0.0)) {
      throw std::invalid_argument(key + "." + name + ": expected a limit > 0");
    }
  }
}

CheckOutcome JointPositionCheck::Run(const MotionInput& input) const {
  const RobotModel& model = input.model;
  const BoundTrajectory& motion = input.motion;
  ViolationCollector collector(std::string(name()), "rad");
  const Eigen::VectorXd lower = model.lower_limits().array() + params_.margin_rad;
  const Eigen::VectorXd upper = model.upper_limits().array() - params_.margin_rad;
  for (int k = 0; k < model.num_positions(); ++k) {
    const std::string& joint = model.joint(model.joint_of_q(k)).name;
    const std::string unit = IsPrismatic(model, k) ? "m" : "rad";
    for (int f = 0; f < motion.num_frames(); ++f) {
      const double q = motion.q(f, k);
      const double t = motion.times_s[static_cast<size_t>(f)];
      if (q < lower[k]) collector.Add(joint, f, t, q, lower[k], lower[k] - q, unit);
      if (q > upper[k]) collector.Add(joint, f, t, q, upper[k], q - upper[k], unit);
    }
  }
  CheckOutcome outcome;
  outcome.check = std::string(name());
  outcome.violations = collector.Finish();
  outcome.passed = outcome.violations.empty();
  return outcome;
}

CheckOutcome JointVelocityCheck::Run(const MotionInput& input) const {
  const RobotModel& model = input.model;
  const BoundTrajectory& motion = input.motion;
  ViolationCollector collector(std::string(name()), "rad/s");
  double max_ratio = 0.0;
  for (int k = 0; k < model.num_positions(); ++k) {
    const Joint& joint = model.joint(model.joint_of_q(k));
    const double limit =
        OverrideOr(params_.overrides, joint.name, params_.limit_scale * joint.velocity_limit);
    const std::string unit = IsPrismatic(model, k) ? "m/s" : "rad/s";
    for (int f = 1; f < motion.num_frames(); ++f) {
      const double dt =
          motion.times_s[static_cast<size_t>(f)] - motion.times_s[static_cast<size_t>(f - 1)];
      const double v = (motion.q(f, k) - motion.q(f - 1, k)) / dt;
      max_ratio = std::max(max_ratio, std::abs(v) / limit);
      if (std::abs(v) > limit) {
        collector.Add(joint.name, f, motion.times_s[static_cast<size_t>(f)], v, limit,
                      std::abs(v) - limit, unit);
      }
    }
  }
  CheckOutcome outcome;
  outcome.check = std::string(name());
  outcome.violations = collector.Finish();
  outcome.passed = outcome.violations.empty();
  outcome.figures["max_fraction_of_limit"] = max_ratio;
  return outcome;
}

Eigen::VectorXd JointAccelerationLimits(const SafetyConfig::JointAcceleration& params,
                                        const RobotModel& model) {
  Eigen::VectorXd limits(model.num_positions());
  for (int k = 0; k < model.num_positions(); ++k) {
    const Joint& joint = model.joint(model.joint_of_q(k));
    limits[k] =
        OverrideOr(params.overrides, joint.name,
                   IsPrismatic(model, k) ? params.default_limit_m_s2 : params.default_limit_rad_s2);
  }
  return limits;
}

CheckOutcome JointAccelerationCheck::Run(const MotionInput& input) const {
  const RobotModel& model = input.model;
  const BoundTrajectory& motion = input.motion;
  ViolationCollector collector(std::string(name()), "rad/s^2");
  const Eigen::VectorXd limits = JointAccelerationLimits(params_, model);
  double max_ratio = 0.0;
  for (int k = 0; k < model.num_positions(); ++k) {
    const Joint& joint = model.joint(model.joint_of_q(k));
    const double limit = limits[k];
    const std::string unit = IsPrismatic(model, k) ? "m/s^2" : "rad/s^2";
    for (int f = 1; f + 1 < motion.num_frames(); ++f) {
      const double t0 = motion.times_s[static_cast<size_t>(f - 1)];
      const double t1 = motion.times_s[static_cast<size_t>(f)];
      const double t2 = motion.times_s[static_cast<size_t>(f + 1)];
      const double v01 = (motion.q(f, k) - motion.q(f - 1, k)) / (t1 - t0);
      const double v12 = (motion.q(f + 1, k) - motion.q(f, k)) / (t2 - t1);
      const double a = 2.0 * (v12 - v01) / (t2 - t0);
      max_ratio = std::max(max_ratio, std::abs(a) / limit);
      if (std::abs(a) > limit)
        collector.Add(joint.name, f, t1, a, limit, std::abs(a) - limit, unit);
    }
  }
  CheckOutcome outcome;
  outcome.check = std::string(name());
  outcome.violations = collector.Finish();
  outcome.passed = outcome.violations.empty();
  outcome.figures["max_fraction_of_limit"] = max_ratio;
  return outcome;
}

}  // namespace rehearse::core
