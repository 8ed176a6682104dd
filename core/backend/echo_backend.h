#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/backend/backend.h"

namespace rehearse::core {

/// An ideal device that opens nothing: it measures exactly the last command it accepted (at
/// rest at `start` before the first). What `rehearse play --dry-run` plays on, so the gate,
/// governor and player run as they would without any device being touched.
class EchoBackend : public Backend {
 public:
  /// `start`: one position per joint.
  EchoBackend(std::vector<std::string> joint_names, Eigen::VectorXd start);

  std::string description() const override { return "dry run"; }

 protected:
  BackendStatus OnConfigure() override;
  BackendStatus OnActivate(double time_s) override;
  BackendStatus OnDeactivate() override;
  BackendStatus OnRead(double time_s, double period_s, JointState* state) override;
  BackendStatus OnWrite(double time_s, double period_s, const GovernedCommand& command) override;

 private:
  Eigen::VectorXd position_, velocity_;
  bool fresh_ = true;
};

}  // namespace rehearse::core
