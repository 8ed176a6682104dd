#include "core/backend/backend.h"

#include <utility>

namespace rehearse::core {

std::string_view BackendStatusName(BackendStatus status) {
  switch (status) {
    case BackendStatus::kOk:
      return "ok";
    case BackendStatus::kNotConfigured:
      return "not configured";
    case BackendStatus::kNotActive:
      return "not active";
    case BackendStatus::kWrongState:
      return "wrong lifecycle state";
    case BackendStatus::kBadCommand:
      return "bad command";
    case BackendStatus::kIoError:
      return "I/O error";
    case BackendStatus::kTimeout:
      return "timeout";
    case BackendStatus::kDeviceFault:
      return "device fault";
    case BackendStatus::kProtocolMismatch:
      return "protocol mismatch";
    case BackendStatus::kRefused:
      return "refused";
    case BackendStatus::kOutOfLimits:
      return "out of limits";
  }
  return "unknown";
}

std::string_view InterfaceKindName(InterfaceKind kind) {
  switch (kind) {
    case InterfaceKind::kPosition:
      return "position";
    case InterfaceKind::kVelocity:
      return "velocity";
    case InterfaceKind::kEffort:
      return "effort";
  }
  return "unknown";
}

std::vector<std::string> InterfaceNames(const std::vector<std::string>& joint_names) {
  std::vector<std::string> names;
  names.reserve(joint_names.size() * 3);
  for (const std::string& joint : joint_names) {
    for (InterfaceKind kind :
         {InterfaceKind::kPosition, InterfaceKind::kVelocity, InterfaceKind::kEffort}) {
      names.push_back(joint + "/" + std::string(InterfaceKindName(kind)));
    }
  }
  return names;
}

void JointState::Resize(int n) {
  if (position.size() != n) position = Eigen::VectorXd::Zero(n);
  if (velocity.size() != n) velocity = Eigen::VectorXd::Zero(n);
  if (effort.size() != n) effort = Eigen::VectorXd::Zero(n);
}

bool JointState::Lookup(const std::vector<std::string>& joint_names, std::string_view interface,
                        double* value) const {
  const size_t slash = interface.rfind('/');
  if (slash == std::string_view::npos) return false;
  const std::string_view joint = interface.substr(0, slash);
  const std::string_view kind = interface.substr(slash + 1);
  for (size_t j = 0; j < joint_names.size(); ++j) {
    if (joint_names[j] != joint) continue;
    const Eigen::Index i = static_cast<Eigen::Index>(j);
    const Eigen::VectorXd* source = nullptr;
    if (kind == "position") source = &position;
    if (kind == "velocity") source = &velocity;
    if (kind == "effort") source = &effort;
    if (source == nullptr || i >= source->size()) return false;
    *value = (*source)[i];
    return true;
  }
  return false;
}

Backend::Backend(std::vector<std::string> joint_names) : joint_names_(std::move(joint_names)) {}

Backend::~Backend() = default;

BackendStatus Backend::Configure() {
  if (lifecycle_ != Lifecycle::kUnconfigured) return BackendStatus::kWrongState;
  const BackendStatus status = OnConfigure();
  if (status == BackendStatus::kOk) lifecycle_ = Lifecycle::kInactive;
  return status;
}

BackendStatus Backend::Activate(double time_s) {
  if (lifecycle_ == Lifecycle::kUnconfigured) return BackendStatus::kNotConfigured;
  if (lifecycle_ != Lifecycle::kInactive) return BackendStatus::kWrongState;
  BackendStatus status = OnActivate(time_s);
  if (status != BackendStatus::kOk) return status;
  JointState state;
  state.Resize(num_joints());
  status = OnRead(time_s, 0.0, &state);
  if (status == BackendStatus::kOk && !state.fresh) {
    SetError(description() + ": no state from the device at activation");
    status = BackendStatus::kTimeout;
  }
  if (status == BackendStatus::kOk && state.fault_flags != 0) {
    SetError(description() + ": the device reports faults at activation");
    status = BackendStatus::kDeviceFault;
  }
  if (status == BackendStatus::kOk && !state.position.allFinite()) {
    SetError(description() + ": the device reports non-finite positions at activation");
    status = BackendStatus::kBadCommand;
  }
  if (status != BackendStatus::kOk) {
    (void)OnDeactivate();
    return status;
  }
  latched_positions_ = state.position;
  lifecycle_ = Lifecycle::kActive;
  return BackendStatus::kOk;
}

BackendStatus Backend::Deactivate() {
  if (lifecycle_ != Lifecycle::kActive) return BackendStatus::kWrongState;
  lifecycle_ = Lifecycle::kInactive;
  return OnDeactivate();
}

BackendStatus Backend::Read(double time_s, double period_s, JointState* state) {
  if (lifecycle_ == Lifecycle::kUnconfigured) return BackendStatus::kNotConfigured;
  state->Resize(num_joints());
  state->fresh = false;
  return OnRead(time_s, period_s, state);
}

BackendStatus Backend::Write(double time_s, double period_s, const GovernedCommand& command) {
  if (lifecycle_ != Lifecycle::kActive) return BackendStatus::kNotActive;
  if (command.num_joints() != num_joints()) return BackendStatus::kBadCommand;
  return OnWrite(time_s, period_s, command);
}

}  // namespace rehearse::core
