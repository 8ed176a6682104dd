#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/backend/backend.h"
#include "core/robot/robot_model.h"
#include "sim/sim_joint_device.h"

namespace rehearse::sim {

/// The Bullet simulation as a backend: a SimJointDevice stepped in lock-step with the control
/// loop. Each Write() sets the PD targets and advances the world by the control period (as
/// many physics steps as fit, at least one), so the simulation runs as fast as the loop calls
/// it (faster than real time unless the caller sleeps). Reports the same state interfaces as
/// hardware: measured positions, velocities and applied efforts.
class SimBackend : public core::Backend {
 public:
  /// Plays `joint_names` of `model` (copied). The world is built at Configure(), starting at
  /// `initial_positions` (model default when empty).
  SimBackend(const core::RobotModel& model, std::vector<std::string> joint_names,
             SimJointDeviceOptions options = {}, Eigen::VectorXd initial_positions = {});
  ~SimBackend() override;

  std::string description() const override { return "sim"; }
  /// Physics steps taken so far.
  int64_t steps() const { return steps_; }
  /// Simulated time (s).
  double sim_time_s() const { return device_ ? device_->time_s() : 0.0; }

 protected:
  core::BackendStatus OnConfigure() override;
  core::BackendStatus OnActivate(double time_s) override;
  core::BackendStatus OnDeactivate() override;
  core::BackendStatus OnRead(double time_s, double period_s, core::JointState* state) override;
  core::BackendStatus OnWrite(double time_s, double period_s,
                              const core::GovernedCommand& command) override;

 private:
  core::RobotModel model_;
  SimJointDeviceOptions options_;
  Eigen::VectorXd initial_positions_;
  std::unique_ptr<SimJointDevice> device_;
  core::JointDeviceTargets targets_;
  bool fresh_ = true;
  bool blown_up_ = false;
  int64_t steps_ = 0;
};

}  // namespace rehearse::sim
