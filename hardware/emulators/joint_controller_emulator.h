#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

#include "core/backend/joint_device_model.h"
#include "hardware/joint_controller/protocol.h"
#include "hardware/udp/udp_socket.h"

namespace rehearse::hardware {

/// Settings and fault injection of a JointControllerEmulator. Injected faults hit replies to
/// COMMANDs only (heartbeat replies, and so the handshake, stay clean) and are drawn from a
/// generator seeded with `seed`, so a run is repeatable up to the timing of the datagrams.
struct JointEmulatorOptions {
  /// Where to listen (port 0: an ephemeral port, see port()).
  UdpEndpoint listen{"127.0.0.1", 0};
  /// With no host message for this long (s) the device holds its current position and flags
  /// joint_protocol::kFaultHostTimeout until the next message.
  double host_timeout_s = 0.2;
  uint64_t seed = 1;
  /// Probability that a reply is not sent (its device sequence number is used up, so the host
  /// sees a gap).
  double drop_probability = 0.0;
  /// Probability that a reply is held back and sent after the next one.
  double reorder_probability = 0.0;
  /// Stop answering this long (s) after the first host message (negative: never).
  double silent_after_s = -1.0;
  /// Report joint_protocol::kFaultModel this long (s) after the first host message (negative:
  /// never).
  double fault_after_s = -1.0;
  /// Most model steps taken between two looks at the socket (replies wait at most this long).
  int max_steps_per_wake = 2;
  /// A model slower than real time that falls further behind the wall clock than this (s)
  /// skips ahead (counted as overruns).
  double max_lag_s = 0.05;
};

/// What the emulator saw and did.
struct JointEmulatorStats {
  int64_t commands = 0;
  int64_t heartbeats = 0;
  int64_t replies_sent = 0;
  int64_t replies_dropped = 0;
  int64_t replies_reordered = 0;
  int64_t bad_packets = 0;
  int64_t host_timeouts = 0;
  int64_t overruns = 0;
  int64_t model_steps = 0;
};

/// A joint controller on UDP for tests and users: answers the protocol of PROTOCOL.md
/// (COMMAND and HEARTBEAT each get a STATE reply to their sender) with a JointDeviceModel
/// behind it, advanced in fixed steps on the wall clock (std::chrono::steady_clock). Runs on
/// its own thread (Start/Stop) or in the caller's (Run).
class JointControllerEmulator {
 public:
  /// Takes ownership of the model.
  JointControllerEmulator(std::unique_ptr<core::JointDeviceModel> model,
                          JointEmulatorOptions options = {});
  /// Stops the thread if it runs.
  ~JointControllerEmulator();
  JointControllerEmulator(const JointControllerEmulator&) = delete;
  JointControllerEmulator& operator=(const JointControllerEmulator&) = delete;

  /// Binds the socket. Throws std::runtime_error naming the address when it cannot.
  void Bind();
  /// Binds (if needed) and serves on a thread until Stop().
  void Start();
  /// Stops and joins the thread (no-op when not running).
  void Stop();
  /// Binds (if needed) and serves in this thread while `keep_running()` is true (checked at
  /// least every millisecond).
  void Run(const std::function<bool()>& keep_running);

  /// The bound port (after Bind).
  uint16_t port() const { return port_; }
  int num_joints() const { return model_->num_joints(); }
  JointEmulatorStats stats() const;

 private:
  void Serve(const std::function<bool()>& keep_running);

  std::unique_ptr<core::JointDeviceModel> model_;
  JointEmulatorOptions options_;
  UdpSocket socket_;
  uint16_t port_ = 0;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  mutable std::mutex stats_mutex_;
  JointEmulatorStats stats_;
};

}  // namespace rehearse::hardware
