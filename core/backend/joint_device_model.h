#pragma once

#include <cstdint>

#include <Eigen/Core>

namespace rehearse::core {

/// What a joint device is told each cycle: position targets with optional gains and
/// feed-forward, in the device's joint order (SI units).
struct JointDeviceTargets {
  Eigen::VectorXd position;
  Eigen::VectorXd velocity;
  Eigen::VectorXd effort;
  /// Empty: the device keeps its own gains.
  Eigen::VectorXd kp;
  Eigen::VectorXd kd;
};

/// The dynamics behind an emulated joint controller: a first-order servo model, or a Bullet
/// world (sim/). Advanced in fixed steps by whoever owns it; the model reads no clock.
class JointDeviceModel {
 public:
  virtual ~JointDeviceModel() = default;
  /// Number of joints.
  virtual int num_joints() const = 0;
  /// The fixed step Advance() takes (s).
  virtual double step_s() const = 0;
  /// Sets the targets tracked from the next Advance() on (sizes: num_joints(); gains may be
  /// empty).
  virtual void SetTargets(const JointDeviceTargets& targets) = 0;
  /// Advances the dynamics by one step_s(). Returns false when the model blew up (state no
  /// longer finite).
  [[nodiscard]] virtual bool Advance() = 0;
  /// Measured positions (rad or m), velocities and efforts.
  virtual void GetState(Eigen::VectorXd* position, Eigen::VectorXd* velocity,
                        Eigen::VectorXd* effort) const = 0;
};

}  // namespace rehearse::core
