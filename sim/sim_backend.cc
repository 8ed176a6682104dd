#include "sim/sim_backend.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <utility>

namespace rehearse::sim {

SimBackend::SimBackend(const core::RobotModel& model, std::vector<std::string> joint_names,
                       SimJointDeviceOptions options, Eigen::VectorXd initial_positions)
    : core::Backend(std::move(joint_names)),
      model_(model),
      options_(options),
      initial_positions_(std::move(initial_positions)) {}

SimBackend::~SimBackend() = default;

core::BackendStatus SimBackend::OnConfigure() {
  // Building the world may throw on a bad joint name or size; the control path reports it.
  try {
    device_ = std::make_unique<SimJointDevice>(model_, joint_names(), options_, initial_positions_);
  } catch (const std::exception& e) {
    SetError(std::string("sim: ") + e.what());
    return core::BackendStatus::kBadCommand;
  }
  fresh_ = true;
  return core::BackendStatus::kOk;
}

core::BackendStatus SimBackend::OnActivate(double) {
  fresh_ = true;
  return core::BackendStatus::kOk;
}

core::BackendStatus SimBackend::OnDeactivate() {
  // The joints keep tracking the last targets, as a real controller holds when its host stops.
  return core::BackendStatus::kOk;
}

core::BackendStatus SimBackend::OnRead(double, double, core::JointState* state) {
  device_->GetState(&state->position, &state->velocity, &state->effort);
  state->fresh = fresh_ && !blown_up_;
  state->fault_flags = blown_up_ ? 1u : 0u;
  fresh_ = false;
  return blown_up_ ? core::BackendStatus::kDeviceFault : core::BackendStatus::kOk;
}

core::BackendStatus SimBackend::OnWrite(double, double period_s,
                                        const core::GovernedCommand& command) {
  targets_.position = command.position();
  targets_.velocity = command.velocity();
  targets_.effort = command.effort();
  targets_.kp = command.kp();
  targets_.kd = command.kd();
  device_->SetTargets(targets_);
  const double steps_per_period = period_s / device_->step_s();
  const int steps = std::max(1, static_cast<int>(std::lround(steps_per_period)));
  for (int s = 0; s < steps; ++s) {
    if (!device_->Advance()) blown_up_ = true;
    ++steps_;
  }
  fresh_ = true;
  return blown_up_ ? core::BackendStatus::kDeviceFault : core::BackendStatus::kOk;
}

}  // namespace rehearse::sim
