#pragma once

#include <vector>

#include <Eigen/Core>

#include "core/backend/joint_device_model.h"
#include "core/robot/robot_model.h"

namespace rehearse::hardware {

/// A first-order servo per joint: q̇ = (q_target − q) / τ (plus the target's feed-forward
/// velocity), clamped to the joint's speed limit and kept within its position limits; the
/// effort reported is kp (q_target − q) − kd q̇ + effort_ff, clamped to the effort limit. What a
/// stiff position-controlled joint looks like from its host, without any dynamics of the body.
class JointFirstOrderModel : public core::JointDeviceModel {
 public:
  /// Models `joint_names` of `model` starting at `initial_positions` (model default when
  /// empty). Throws std::invalid_argument on an unknown joint, wrong sizes, or a time
  /// constant or step that is not positive.
  JointFirstOrderModel(const core::RobotModel& model, const std::vector<std::string>& joint_names,
                       double time_constant_s = 0.02, double step_s = 0.001,
                       const Eigen::VectorXd& initial_positions = {});

  int num_joints() const override { return static_cast<int>(q_.size()); }
  double step_s() const override { return step_s_; }
  void SetTargets(const core::JointDeviceTargets& targets) override;
  [[nodiscard]] bool Advance() override;
  void GetState(Eigen::VectorXd* position, Eigen::VectorXd* velocity,
                Eigen::VectorXd* effort) const override;

 private:
  double time_constant_s_;
  double step_s_;
  Eigen::VectorXd lower_, upper_, velocity_limit_, effort_limit_, kp_default_;
  Eigen::VectorXd q_, v_, effort_;
  Eigen::VectorXd q_ref_, v_ref_, effort_ff_, kp_, kd_;
};

}  // namespace rehearse::hardware
