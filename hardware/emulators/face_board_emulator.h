#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "hardware/face_board/firmware/face_firmware.h"
#include "hardware/face_board/servo_table.h"
#include "hardware/serial/pseudo_terminal.h"

namespace rehearse::hardware {

/// Faults the emulated wire injects, seeded. Drop and corrupt apply to every byte, in both
/// directions.
struct FaceFaultOptions {
  double drop = 0.0;                ///< probability that a byte is lost (0 .. 1)
  double corrupt = 0.0;             ///< probability that a byte is altered (0 .. 1)
  int delay_ms = 0;                 ///< extra latency each way (ms)
  double disconnect_after_s = 0.0;  ///< close the pty this long after the start; 0 = never
  uint32_t seed = 1;                ///< seed of the fault draws
};

/// How the emulated board is built.
struct FaceEmulatorOptions {
  std::vector<FaceServo> servos = DefaultFaceServos();  ///< its compiled-in servo table
  int watchdog_ms = FACE_DEFAULT_WATCHDOG_MS;
  int telemetry_period_ms = FACE_DEFAULT_TELEMETRY_MS;
  /// Emulated line speed: bytes pass at 10 bits each (8N1) in each direction, and the host's
  /// writes back up in the pty as they would in a UART driver. 0 = as fast as the pty goes.
  int baud = 115200;
  FaceFaultOptions faults;
  size_t target_log_capacity = 100000;  ///< SET_TARGETS kept for received_targets()
};

/// One SET_TARGETS the firmware accepted.
struct ReceivedTargets {
  uint16_t seq = 0;
  uint32_t board_ms = 0;        ///< board clock when it arrived
  std::vector<int16_t> counts;  ///< targets as sent, before the board's clamp
};

/// What the emulated wire and board saw.
struct FaceEmulatorStats {
  uint64_t bytes_from_host = 0;
  uint64_t bytes_to_host = 0;
  uint64_t bytes_dropped = 0;         ///< both directions
  uint64_t bytes_corrupted = 0;       ///< both directions
  uint64_t host_frames = 0;           ///< frames the host put on the wire
  uint64_t host_frames_damaged = 0;   ///< of those, frames with a dropped or altered byte
  uint64_t board_frames = 0;          ///< frames the board put on the wire
  uint64_t board_frames_damaged = 0;  ///< of those, frames with a dropped or altered byte
  face_parser_stats board_parser{};   ///< what the firmware's parser counted
};

/// The face-board firmware core (the same C code an STM32 runs) behind a pseudo-terminal, on
/// its own thread, with a wire model (baud rate, faults). A host opens pty_path() as its serial
/// port. Construction throws std::runtime_error when the pty cannot be made or the servo table
/// is invalid; the destructor stops the thread and closes the pty.
class FaceBoardEmulator {
 public:
  explicit FaceBoardEmulator(FaceEmulatorOptions options = {});
  FaceBoardEmulator(const FaceBoardEmulator&) = delete;
  FaceBoardEmulator& operator=(const FaceBoardEmulator&) = delete;
  ~FaceBoardEmulator();

  /// The path a host opens, e.g. /dev/pts/7.
  const std::string& pty_path() const { return pty_path_; }
  /// Closes the pty now (the host sees a hang-up, as when a cable is pulled); returns once it
  /// is closed.
  void Disconnect();
  /// When the pty was closed (by Disconnect() or --disconnect-after), if it was.
  std::optional<std::chrono::steady_clock::time_point> disconnect_time() const;

  /// The instant the board clock (face_firmware.now_ms, ReceivedTargets::board_ms) counts from.
  std::chrono::steady_clock::time_point start_time() const { return start_; }
  /// A copy of the firmware state (mode, outputs, pulse widths, counters).
  face_firmware firmware() const;
  /// Wire and board counters.
  FaceEmulatorStats stats() const;
  /// The SET_TARGETS the board accepted, in arrival order (at most the log capacity).
  std::vector<ReceivedTargets> received_targets() const;

 private:
  void Run();
  void CloseLocked();
  bool Inject(uint8_t* byte, bool* dropped, uint64_t* rng);
  static void OnBoardWrite(void* ctx, const uint8_t* data, size_t n);
  static void OnHostFrame(void* ctx, const face_frame* frame);
  static void OnCleanHostFrame(void* ctx, const face_frame* frame);
  static void OnCleanBoardFrame(void* ctx, const face_frame* frame);

  FaceEmulatorOptions options_;
  PseudoTerminal pty_;
  std::string pty_path_;
  std::chrono::steady_clock::time_point start_;
  mutable std::mutex mutex_;
  face_firmware fw_{};
  FaceEmulatorStats stats_;
  std::vector<ReceivedTargets> targets_;
  std::vector<uint8_t> board_out_;
  // Parsers on the clean streams, before faults: they find frame boundaries for the damage
  // counts.
  face_parser clean_host_{};
  face_parser clean_board_{};
  bool host_damage_ = false;
  bool board_damage_ = false;
  // One draw stream per direction, so the faults do not depend on how the two interleave.
  uint64_t host_rng_ = 0;
  uint64_t board_rng_ = 0;
  std::optional<std::chrono::steady_clock::time_point> disconnect_time_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> disconnect_requested_{false};
  std::thread thread_;
};

}  // namespace rehearse::hardware
