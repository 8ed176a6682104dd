#pragma once

#include "core/safety/check.h"
#include "core/safety/safety_config.h"

namespace rehearse::core {

/// `joint_position`: every coordinate stays within [lower + margin, upper − margin].
class JointPositionCheck final : public Check {
 public:
  explicit JointPositionCheck(SafetyConfig::JointPosition params) : params_(params) {}
  std::string_view name() const override { return "joint_position"; }
  int cost() const override { return 1; }
  CheckOutcome Run(const MotionInput& input) const override;

 private:
  SafetyConfig::JointPosition params_;
};

/// `joint_velocity`: |q[i] − q[i−1]| / (t[i] − t[i−1]) within the (scaled or overridden) URDF
/// velocity limit, at the motion's own frame times.
class JointVelocityCheck final : public Check {
 public:
  explicit JointVelocityCheck(SafetyConfig::JointVelocity params) : params_(std::move(params)) {}
  std::string_view name() const override { return "joint_velocity"; }
  int cost() const override { return 1; }
  CheckOutcome Run(const MotionInput& input) const override;

 private:
  SafetyConfig::JointVelocity params_;
};

/// `joint_acceleration`: the second finite difference at interior frames (non-uniform times
/// allowed) within the configured limit.
class JointAccelerationCheck final : public Check {
 public:
  explicit JointAccelerationCheck(SafetyConfig::JointAcceleration params)
      : params_(std::move(params)) {}
  std::string_view name() const override { return "joint_acceleration"; }
  int cost() const override { return 1; }
  CheckOutcome Run(const MotionInput& input) const override;

 private:
  SafetyConfig::JointAcceleration params_;
};

/// The joint_acceleration check's limit for every coordinate of q (rad/s² or m/s²): the
/// default for its joint type, or the joint's override.
Eigen::VectorXd JointAccelerationLimits(const SafetyConfig::JointAcceleration& params,
                                        const RobotModel& model);

/// Throws std::invalid_argument naming the first override key that is not a joint of `model`.
void ValidateJointOverrides(const std::map<std::string, double>& overrides, const RobotModel& model,
                            const std::string& key);

}  // namespace rehearse::core
