#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/backend/backend.h"
#include "hardware/face_board/face_board_client.h"
#include "hardware/face_board/servo_table.h"

namespace rehearse::hardware {

/// Settings of a SerialFaceBackend.
struct SerialFaceBackendOptions {
  /// The board settings sent in CONFIG.
  int watchdog_ms = FACE_DEFAULT_WATCHDOG_MS;
  int telemetry_period_ms = FACE_DEFAULT_TELEMETRY_MS;
  /// How long Activate() waits for the first TELEMETRY (ms). Configure() and Activate() block;
  /// Read() and Write() never wait for the device.
  int handshake_timeout_ms = 500;
  /// The link tuning (ACK timeout and retries, write timeout, telemetry timeout).
  FaceClientOptions client;
};

/// The STM32 face board on a serial port (`serial:PATH[?baud=N]`), through a FaceBoardClient
/// speaking PROTOCOL.md. Its joints are the servo table's joints, in channel order.
///
/// - Configure() opens the port and sends CONFIG (every servo record and the board settings,
///   each acknowledged).
/// - Activate() feeds the board's watchdog and waits for a TELEMETRY; the positions latched
///   are the board's reported outputs (measured or commanded, as its telemetry says).
/// - Read() parses what arrived: state is fresh when a new TELEMETRY came (so the governor's
///   watchdog trips when the board falls silent); positions are the reported ones, velocities
///   and efforts zero (the board does not report them). The board's state flags
///   (FACE_FAULT_WATCHDOG, _ESTOP, _DEFAULT_CONFIG) become JointState::fault_flags, which stop
///   the governor; its event flags (clamped, CRC, framing, lost) are counted, not faults.
///   A hang-up of the port (an unplugged USB adapter: HUP/EIO) returns kDeviceFault, so the
///   governor stops at once; another I/O error returns kIoError.
/// - Write() sends one SET_TARGETS with the governed positions; nothing is sent once the port
///   hung up.
/// - Deactivate() stops streaming: the board's own watchdog then ramps it to neutral.
class SerialFaceBackend : public core::Backend {
 public:
  /// `uri` is serial:PATH[?baud=N]; `servos` the table (FaceServosFromSpec), ids 0 .. N-1.
  /// Throws std::invalid_argument on a malformed URI or an empty table (user input).
  SerialFaceBackend(const std::string& uri, std::vector<FaceServo> servos,
                    SerialFaceBackendOptions options = {});
  ~SerialFaceBackend() override;

  std::string description() const override { return uri_; }
  /// The link (null before Configure()).
  const FaceBoardClient* client() const { return client_.get(); }
  /// Link counters (zero before Configure()).
  FaceLinkCounters counters() const;
  /// Reads whose telemetry carried the clamped flag (a target outside the board's limits).
  int64_t clamped_reports() const { return clamped_reports_; }
  /// Sends ESTOP (hold, limp or release) and waits for its ACK. Not a control-path call: it
  /// blocks up to the ACK timeout × retries. kNotConfigured before Configure().
  [[nodiscard]] core::BackendStatus EStop(uint8_t action = FACE_ESTOP_HOLD);

 protected:
  core::BackendStatus OnConfigure() override;
  core::BackendStatus OnActivate(double time_s) override;
  core::BackendStatus OnDeactivate() override;
  core::BackendStatus OnRead(double time_s, double period_s, core::JointState* state) override;
  core::BackendStatus OnWrite(double time_s, double period_s,
                              const core::GovernedCommand& command) override;

 private:
  core::BackendStatus LinkFailure(FaceLinkStatus status, const std::string& what);

  std::string uri_;
  std::vector<FaceServo> servos_;
  SerialFaceBackendOptions options_;
  std::unique_ptr<FaceBoardClient> client_;
  uint64_t telemetry_seen_ = 0;
  int64_t clamped_reports_ = 0;
};

/// The joint names of a servo table, in channel order.
std::vector<std::string> ServoJointNames(const std::vector<FaceServo>& servos);

}  // namespace rehearse::hardware
