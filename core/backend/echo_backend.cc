#include "core/backend/echo_backend.h"

#include <utility>

namespace rehearse::core {

EchoBackend::EchoBackend(std::vector<std::string> joint_names, Eigen::VectorXd start)
    : Backend(std::move(joint_names)), position_(std::move(start)) {
  velocity_ = Eigen::VectorXd::Zero(position_.size());
}

BackendStatus EchoBackend::OnConfigure() {
  if (position_.size() != num_joints()) {
    SetError("dry run: " + std::to_string(num_joints()) + " start positions expected");
    return BackendStatus::kBadCommand;
  }
  return BackendStatus::kOk;
}

BackendStatus EchoBackend::OnActivate(double) {
  fresh_ = true;
  return BackendStatus::kOk;
}

BackendStatus EchoBackend::OnDeactivate() { return BackendStatus::kOk; }

BackendStatus EchoBackend::OnRead(double, double, JointState* state) {
  state->position = position_;
  state->velocity = velocity_;
  state->effort.setZero();
  state->fresh = fresh_;
  fresh_ = false;
  return BackendStatus::kOk;
}

BackendStatus EchoBackend::OnWrite(double, double, const GovernedCommand& command) {
  position_ = command.position();
  velocity_ = command.velocity();
  fresh_ = true;
  return BackendStatus::kOk;
}

}  // namespace rehearse::core
