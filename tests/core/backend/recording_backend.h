#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/backend/backend.h"
#include "core/backend/governor.h"

namespace rehearse::core::testing {

/// The same limits for each of `n` joints: positions [lo, hi], speed v, acceleration a, effort
/// `effort`.
inline JointLimits UniformLimits(int n, double lo, double hi, double v, double a,
                                 double effort = 10.0) {
  JointLimits limits;
  limits.lower = Eigen::VectorXd::Constant(n, lo);
  limits.upper = Eigen::VectorXd::Constant(n, hi);
  limits.velocity = Eigen::VectorXd::Constant(n, v);
  limits.acceleration = Eigen::VectorXd::Constant(n, a);
  limits.effort = Eigen::VectorXd::Constant(n, effort);
  return limits;
}

/// An ideal device for governor tests: it measures exactly what it was last commanded (or
/// `start` before the first command), and keeps every command it accepted. Freshness and fault
/// flags are set by the test.
class RecordingBackend : public Backend {
 public:
  RecordingBackend(int n, Eigen::VectorXd start) : Backend(Names(n)), measured_(std::move(start)) {}

  static std::vector<std::string> Names(int n) {
    std::vector<std::string> names;
    for (int i = 0; i < n; ++i) names.push_back("j" + std::to_string(i));
    return names;
  }

  std::string description() const override { return "recording"; }

  /// Every accepted command's positions and velocities.
  std::vector<Eigen::VectorXd> positions;
  std::vector<Eigen::VectorXd> velocities;
  /// Whether reads bring fresh state, and the fault flags they report.
  bool fresh = true;
  uint32_t fault_flags = 0;
  int activations = 0;

 protected:
  BackendStatus OnConfigure() override { return BackendStatus::kOk; }
  BackendStatus OnActivate(double) override {
    ++activations;
    return BackendStatus::kOk;
  }
  BackendStatus OnDeactivate() override { return BackendStatus::kOk; }
  BackendStatus OnRead(double, double, JointState* state) override {
    state->position = measured_;
    state->velocity.setZero();
    state->effort.setZero();
    state->fresh = fresh || lifecycle() != Lifecycle::kActive;
    state->fault_flags = fault_flags;
    return BackendStatus::kOk;
  }
  BackendStatus OnWrite(double, double, const GovernedCommand& command) override {
    positions.push_back(command.position());
    velocities.push_back(command.velocity());
    measured_ = command.position();
    return BackendStatus::kOk;
  }

 private:
  Eigen::VectorXd measured_;
};

}  // namespace rehearse::core::testing
