#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "hardware/face_board/servo_table.h"
#include "hardware/maestro/maestro_uri.h"
#include "hardware/serial/serial_port.h"

namespace rehearse::hardware {

/// A Pololu Maestro (Micro 6 / Mini 12, 18, 24) servo controller on its USB command port,
/// driven with the compact protocol: Set Multiple Targets (0x9F) for the stream, Get Errors
/// (0xA1) as a health check. Several Maestros daisy-chained on one line (the first in "USB
/// chained" mode, the others on its TX) are addressed with the Pololu protocol instead: 0xAA,
/// device number, the command with its top bit cleared, the same data; one Set Multiple Targets
/// per board, all of a cycle in one write. Targets are pulse widths in 0.25 µs. The Maestro's own
/// speed/acceleration limits and its serial timeout are set in its configuration (Maestro
/// Control Center), not here. Not thread-safe.
class MaestroDriver {
 public:
  /// Channels of the largest Maestro (Mini Maestro 24).
  static constexpr int kMaxChannels = 24;

  /// Takes the open port, the servo table (ids 0 .. N-1 in table order) and the boards that
  /// drive it (MaestroBoardsFor; empty: one board, compact protocol, servo id = channel).
  /// Throws std::invalid_argument for an empty table, ids that are not 0 .. N-1 in order, more
  /// than 24 servos on a board, boards that do not cover the table in order, or a record the
  /// face firmware would refuse.
  MaestroDriver(std::unique_ptr<SerialPort> port, std::vector<FaceServo> servos,
                std::vector<MaestroBoard> boards = {});

  /// Opens `maestro:PATH[?baud=N][&devices=...][&channels=...]`; throws std::invalid_argument
  /// / std::runtime_error naming the URI or the path.
  static std::unique_ptr<MaestroDriver> Open(const std::string& uri, std::vector<FaceServo> servos);

  /// One Set Multiple Targets per board for every servo: positions (SI units, table order) clamped
  /// to each servo's range and mapped to pulse widths as the face firmware maps them
  /// (face_fw_pulse_for, at 0.25 µs). kError without sending anything when the count is wrong
  /// or a position is NaN (see last_error()).
  [[nodiscard]] IoStatus SetTargets(std::span<const double> positions);

  /// Get Errors: the error register of board `board` (index into boards()) (and clears it).
  /// kTimeout when no answer came.
  [[nodiscard]] IoStatus GetErrors(uint16_t* errors, int timeout_ms = 100, size_t board = 0);

  /// Pulse width in 0.25 µs for `position` of `servo`, clamped to the range.
  static uint16_t QuarterMicros(const FaceServo& servo, double position);
  /// Set Multiple Targets: 0x9F, count, first channel, then each target as low 7 bits, high 7
  /// bits (compact protocol, `device` -1); with a device number (0 .. 127) the Pololu protocol:
  /// 0xAA, device, 0x1F, then the same data.
  static std::vector<uint8_t> EncodeSetMultipleTargets(uint8_t first_channel,
                                                       std::span<const uint16_t> quarter_us,
                                                       int device = -1);

  /// The boards, in table order.
  const std::vector<MaestroBoard>& boards() const { return boards_; }

  /// Cycles sent so far (one Set Multiple Targets per board each).
  uint64_t commands_sent() const { return commands_sent_; }
  /// Targets that were clamped into their servo's range.
  uint64_t targets_clamped() const { return targets_clamped_; }
  /// The reason of the last kError.
  const std::string& last_error() const { return last_error_; }
  /// The port.
  const SerialPort& port() const { return *port_; }

 private:
  std::unique_ptr<SerialPort> port_;
  std::vector<FaceServo> servos_;
  std::vector<MaestroBoard> boards_;
  uint64_t commands_sent_ = 0;
  uint64_t targets_clamped_ = 0;
  std::string last_error_;
};

}  // namespace rehearse::hardware
