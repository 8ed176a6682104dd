#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/backend/backend.h"
#include "hardware/joint_controller/protocol.h"
#include "hardware/udp/udp_socket.h"

namespace rehearse::hardware {

/// Settings of a UdpJointBackend.
struct UdpJointBackendOptions {
  /// How long Configure() and Activate() wait for the device's first reply (s). These two
  /// calls block; Read() and Write() never do.
  double handshake_timeout_s = 0.5;
  /// A command whose reply has not come within this many later commands counts as missing.
  int missing_window = 50;
  /// How long Deactivate() waits for outstanding replies before counting them missing (s).
  double drain_s = 0.02;
};

/// What the host saw on the link since Configure().
struct UdpLinkStats {
  int64_t commands_sent = 0;
  int64_t heartbeats_sent = 0;
  int64_t send_errors = 0;
  /// Valid state replies received (including late and reordered ones).
  int64_t replies = 0;
  /// Replies that answered an older command than the last one sent before the read.
  int64_t late_replies = 0;
  /// Commands that never got a reply (within UdpJointBackendOptions::missing_window).
  int64_t missing_replies = 0;
  /// Replies whose device sequence stepped back (arrived out of order; their state is not used).
  int64_t reordered_replies = 0;
  /// Gaps in the device's reply sequence not filled by a reordered reply later (replies lost on
  /// the way back, or never sent).
  int64_t lost_replies = 0;
  /// Replies answering a sequence already answered.
  int64_t duplicate_replies = 0;
  /// Datagrams refused by the codec (CRC, length, ...) or of another joint count.
  int64_t bad_packets = 0;
  /// Round trip of on-time replies, measured on the times passed to Write() / Read() (s).
  double max_round_trip_s = 0.0;
  double mean_round_trip_s = 0.0;
  int64_t round_trips = 0;
};

/// The humanoid's joint controller over UDP (`udp://HOST:PORT`), speaking the protocol of
/// PROTOCOL.md: every Write() sends a COMMAND (position targets, feed-forward velocity and
/// effort, the governor's gains when it has some), every Read() drains the replies that came
/// and keeps the newest state. Lost, late, reordered and duplicate replies are counted
/// (link_stats()); a read without a new reply is not fresh, so the governor's watchdog trips
/// when the device falls silent. Timestamps in messages are the times passed in (µs).
class UdpJointBackend : public core::Backend {
 public:
  /// `url` is udp://HOST:PORT; throws std::invalid_argument on a malformed one (user input).
  UdpJointBackend(const std::string& url, std::vector<std::string> joint_names,
                  UdpJointBackendOptions options = {});
  ~UdpJointBackend() override;

  std::string description() const override { return url_; }
  const UdpLinkStats& link_stats() const { return stats_; }

 protected:
  core::BackendStatus OnConfigure() override;
  core::BackendStatus OnActivate(double time_s) override;
  core::BackendStatus OnDeactivate() override;
  core::BackendStatus OnRead(double time_s, double period_s, core::JointState* state) override;
  core::BackendStatus OnWrite(double time_s, double period_s,
                              const core::GovernedCommand& command) override;

 private:
  struct Sent {
    uint32_t sequence = 0;
    double time_s = 0.0;
    bool in_use = false;
    bool answered = false;
  };
  // Sends a heartbeat and waits (blocking) up to the handshake timeout for a valid reply.
  core::BackendStatus Handshake(double time_s);
  void SendHeartbeat(double time_s);
  // Handles one datagram; true when it carried newer state.
  bool Handle(std::span<const uint8_t> datagram, double time_s);
  void Track(uint32_t sequence, double time_s);
  void CountOutstanding();

  std::string url_;
  UdpEndpoint endpoint_;
  UdpJointBackendOptions options_;
  UdpSocket socket_;
  UdpLinkStats stats_;
  uint32_t next_sequence_ = 1;
  uint32_t last_sent_sequence_ = 0;
  bool have_device_sequence_ = false;
  uint32_t device_sequence_ = 0;
  std::vector<Sent> sent_;
  std::vector<uint8_t> tx_, rx_;
  JointCommandMessage command_;
  JointStateMessage reply_;
  // Newest state received.
  JointStateMessage latest_;
  bool have_state_ = false;
  bool new_state_ = false;
};

}  // namespace rehearse::hardware
