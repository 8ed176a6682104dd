#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/backend/joint_device_model.h"
#include "core/robot/robot_model.h"

namespace rehearse::sim {

class World;
class SimRobot;

/// Settings of the Bullet world behind a simulated joint device.
struct SimJointDeviceOptions {
  /// Physics step (s); Advance() takes exactly one.
  double dt_s = 1.0 / 1000.0;
  /// Constraint-solver iterations (PD rows and joint limits).
  int solver_iterations = 20;
  /// Default PD gains, as the physics replay: kp = stiffness_per_effort · effort limit
  /// (N·m/rad), kd = damping_s · kp. Gains sent with a command replace them.
  double stiffness_per_effort = 20.0;
  double damping_s = 0.05;
  /// Gravity on (the robot hangs bolted at its root, as on a test stand; no floor).
  bool gravity = true;
};

/// A robot in a Bullet world, bolted at its root link, its joints tracking position targets
/// with implicit PD (stable at real actuator gains) within their effort limits: the dynamics
/// behind SimBackend and behind the Bullet-backed joint-controller emulator. Joints the
/// device does not drive hold their default positions.
class SimJointDevice : public core::JointDeviceModel {
 public:
  /// Drives `joint_names` (moving joints of `model`, in this order). Starts at
  /// `initial_positions` (one per driven joint; the model's default when empty), at rest.
  /// Throws std::invalid_argument naming an unknown joint, wrong sizes or bad options.
  SimJointDevice(const core::RobotModel& model, std::vector<std::string> joint_names,
                 const SimJointDeviceOptions& options = {},
                 const Eigen::VectorXd& initial_positions = {});
  ~SimJointDevice() override;

  int num_joints() const override { return static_cast<int>(q_index_.size()); }
  double step_s() const override;
  void SetTargets(const core::JointDeviceTargets& targets) override;
  [[nodiscard]] bool Advance() override;
  void GetState(Eigen::VectorXd* position, Eigen::VectorXd* velocity,
                Eigen::VectorXd* effort) const override;

  /// Simulated time since construction (s).
  double time_s() const;

 private:
  std::unique_ptr<World> world_;
  SimRobot* robot_ = nullptr;
  std::vector<int> q_index_;
  Eigen::VectorXd default_kp_, default_kd_, effort_limits_;
  Eigen::VectorXd q_ref_, v_ref_, tau_ff_, kp_, kd_;
};

}  // namespace rehearse::sim
