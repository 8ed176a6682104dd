#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/backend/backend.h"
#include "hardware/maestro/maestro_driver.h"

namespace rehearse::hardware {

/// A Pololu Maestro servo controller (`maestro:PATH[?baud=N]`) as a backend: its joints are the
/// servo table's joints (servo id = channel, at most 24). Several Maestros daisy-chained on
/// the line: `maestro:PATH?devices=12,13[&channels=13,12]` (see MaestroBoardsFor); the table's
/// servos are spread over them in order.
///
/// The Maestro cannot report positions (its "get position" is the target it was sent, and a
/// hobby servo has no feedback), so:
/// - Activate() latches the servos' neutral positions: the host assumes the head rests there
///   (the Maestro's own startup setting should be neutral); the governor ramps in from them.
/// - Read() reports the last command sent (neutral before the first), and is fresh as long as
///   the port is up; the governor's watchdog therefore catches an unplugged Maestro, not a
///   hung one (the Maestro's own serial timeout covers a silent host).
/// - Configure() asks Get Errors once per board, so a port with no Maestro (or a missing
///   device number) behind it fails there; a non-zero error register also fails it
///   (kDeviceFault, the device and its register in last_error()).
/// A hang-up of the port (HUP/EIO) returns kDeviceFault; nothing is written after it.
class MaestroBackend : public core::Backend {
 public:
  /// Throws std::invalid_argument on a malformed URI or a table the Maestros cannot drive
  /// (empty, more than 24 servos on a board, channel counts that do not add up), naming the
  /// URI.
  MaestroBackend(const std::string& uri, std::vector<FaceServo> servos,
                 int handshake_timeout_ms = 200);
  ~MaestroBackend() override;

  std::string description() const override { return uri_; }
  /// The driver (null before Configure()).
  const MaestroDriver* driver() const { return driver_.get(); }

 protected:
  core::BackendStatus OnConfigure() override;
  core::BackendStatus OnActivate(double time_s) override;
  core::BackendStatus OnDeactivate() override;
  core::BackendStatus OnRead(double time_s, double period_s, core::JointState* state) override;
  core::BackendStatus OnWrite(double time_s, double period_s,
                              const core::GovernedCommand& command) override;

 private:
  std::string uri_;
  std::vector<FaceServo> servos_;
  std::vector<MaestroBoard> boards_;
  int handshake_timeout_ms_;
  std::unique_ptr<MaestroDriver> driver_;
  Eigen::VectorXd last_command_;
};

}  // namespace rehearse::hardware
