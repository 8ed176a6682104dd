#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "hardware/face_board/firmware/face_protocol.h"
#include "hardware/face_board/servo_table.h"
#include "hardware/serial/serial_port.h"

namespace rehearse::hardware {

/// Outcome of a FaceBoardClient call (control path: no exceptions).
enum class FaceLinkStatus {
  kOk,
  kNoAck,         ///< no ACK after every retry
  kRefused,       ///< the board answered with an error status (bad value or length)
  kStale,         ///< no TELEMETRY for longer than the telemetry timeout
  kDisconnected,  ///< the port hung up (unplugged)
  kIoError,       ///< another system error on the port
  kBadArgument,   ///< wrong number of targets, or called before Configure()
};

/// Human-readable name of a status.
const char* FaceLinkStatusName(FaceLinkStatus status);

/// Tuning of the host side of the link.
struct FaceClientOptions {
  int ack_timeout_ms = 60;         ///< wait for each ACK of CONFIG and ESTOP
  int retries = 3;                 ///< further attempts after the first
  int write_timeout_ms = 50;       ///< wait for room in the port's queue
  int telemetry_timeout_ms = 100;  ///< telemetry older than this makes Poll() report kStale
};

/// What the host counted on the link. Never reset.
struct FaceLinkCounters {
  uint64_t frames_sent = 0;
  uint64_t targets_sent = 0;
  uint64_t heartbeats_sent = 0;
  uint64_t telemetry_received = 0;
  uint64_t acks_received = 0;
  uint64_t retries = 0;             ///< CONFIG/ESTOP frames sent again for want of an ACK
  uint64_t crc_errors = 0;          ///< board frames refused by CRC
  uint64_t framing_errors = 0;      ///< bad headers and malformed board payloads
  uint64_t resyncs = 0;             ///< times the parser searched for the next start marker
  uint64_t discarded_bytes = 0;     ///< bytes dropped while resynchronising
  uint64_t board_frames_lost = 0;   ///< gaps in the board's sequence numbers
  uint64_t telemetry_timeouts = 0;  ///< times telemetry went silent past the timeout
  uint64_t write_timeouts = 0;      ///< frames the port could not take in time
};

/// The host end of the face-board link over a serial port: CONFIG with ACK and retry, a stream
/// of SET_TARGETS, HEARTBEAT, TELEMETRY parsing, ESTOP with ACK, fault counting. A
/// SerialFaceBackend drives it from read()/write(); it does not own a thread: Poll() reads
/// what has arrived. Not thread-safe.
class FaceBoardClient {
 public:
  /// Takes the open port.
  explicit FaceBoardClient(std::unique_ptr<SerialPort> port, FaceClientOptions options = {});

  /// Sends the board settings, then every servo record, each waiting for its ACK (retrying).
  /// Throws std::invalid_argument when `config` does not fit the wire format (user input);
  /// link failures are returned.
  [[nodiscard]] FaceLinkStatus Configure(const FaceBoardConfig& config);

  /// One SET_TARGETS with a position per configured servo (SI units, in table order).
  /// Values are rounded to counts and saturated to int16; the board clamps to its limits.
  /// kBadArgument (nothing sent) before Configure(), for a wrong count, or a NaN/inf value.
  [[nodiscard]] FaceLinkStatus SendTargets(std::span<const double> positions);
  /// The same with positions already in counts (any count 1 .. 25, before Configure() too).
  [[nodiscard]] FaceLinkStatus SendTargetCounts(std::span<const int16_t> counts);
  /// A HEARTBEAT: keeps the board's watchdog fed while no targets are streamed.
  [[nodiscard]] FaceLinkStatus SendHeartbeat();
  /// ESTOP with FACE_ESTOP_HOLD, _LIMP or _RELEASE, waiting for its ACK (retrying).
  [[nodiscard]] FaceLinkStatus EStop(uint8_t action = FACE_ESTOP_HOLD);

  /// Reads what has arrived (waiting up to `timeout_ms` for the first byte) and parses it.
  /// kDisconnected once the port hung up, kStale when the last TELEMETRY is older than the
  /// telemetry timeout (or none came within it since the client was made).
  [[nodiscard]] FaceLinkStatus Poll(int timeout_ms);

  /// The last TELEMETRY, if any.
  const std::optional<face_telemetry>& telemetry() const { return telemetry_; }
  /// Output positions of the last TELEMETRY in SI units (needs Configure(); empty otherwise).
  std::vector<double> TelemetryPositions() const;
  /// Milliseconds since the last TELEMETRY (since construction when none came yet).
  double telemetry_age_ms() const;
  /// Link counters.
  const FaceLinkCounters& counters() const { return counters_; }
  /// The port (for its path and last error).
  const SerialPort& port() const { return *port_; }
  /// Sequence number the next frame will carry.
  uint16_t next_seq() const { return seq_; }

 private:
  FaceLinkStatus SendFrame(uint8_t type, const uint8_t* payload, size_t length);
  FaceLinkStatus SendWithAck(uint8_t type, const uint8_t* payload, size_t length);
  static void OnFrame(void* ctx, const face_frame* frame);
  void Handle(const face_frame& frame);
  void SyncParserCounters();

  std::unique_ptr<SerialPort> port_;
  FaceClientOptions options_;
  face_parser parser_;
  FaceLinkCounters counters_;
  std::optional<face_telemetry> telemetry_;
  std::optional<face_ack> last_ack_;
  std::vector<FaceServo> servos_;
  uint16_t seq_ = 0;
  bool have_board_seq_ = false;
  uint16_t board_seq_ = 0;
  bool stale_reported_ = false;
  std::chrono::steady_clock::time_point last_telemetry_time_;
};

}  // namespace rehearse::hardware
