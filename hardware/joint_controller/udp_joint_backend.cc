#include "hardware/joint_controller/udp_joint_backend.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <utility>

namespace rehearse::hardware {
namespace {

uint64_t Microseconds(double time_s) {
  return time_s > 0.0 && std::isfinite(time_s) ? static_cast<uint64_t>(std::llround(time_s * 1e6))
                                               : 0;
}

// Sequence comparison with wrap-around (RFC 1982 style).
int32_t SequenceDelta(uint32_t a, uint32_t b) { return static_cast<int32_t>(a - b); }

}  // namespace

UdpJointBackend::UdpJointBackend(const std::string& url, std::vector<std::string> joint_names,
                                 UdpJointBackendOptions options)
    : core::Backend(std::move(joint_names)),
      url_(url),
      endpoint_(ParseUdpUrl(url)),
      options_(options) {
  options_.missing_window = std::max(2, options_.missing_window);
  sent_.resize(static_cast<size_t>(options_.missing_window));
  rx_.resize(65536);
}

UdpJointBackend::~UdpJointBackend() = default;

core::BackendStatus UdpJointBackend::OnConfigure() {
  std::string error;
  if (!socket_.Open({"0.0.0.0", 0}, &error) || !socket_.Connect(endpoint_, &error)) {
    SetError(url_ + ": " + error);
    socket_.Close();
    return core::BackendStatus::kIoError;
  }
  stats_ = UdpLinkStats{};
  const core::BackendStatus status = Handshake(0.0);
  if (status != core::BackendStatus::kOk) socket_.Close();
  return status;
}

core::BackendStatus UdpJointBackend::OnActivate(double time_s) {
  if (!socket_.is_open()) return core::BackendStatus::kNotConfigured;
  return Handshake(time_s);
}

core::BackendStatus UdpJointBackend::OnDeactivate() {
  CountOutstanding();
  return core::BackendStatus::kOk;
}

void UdpJointBackend::SendHeartbeat(double time_s) {
  JointHeartbeatMessage heartbeat;
  heartbeat.sequence = next_sequence_++;
  heartbeat.timestamp_us = Microseconds(time_s);
  heartbeat.num_joints = static_cast<uint16_t>(num_joints());
  if (!EncodeHeartbeat(heartbeat, &tx_)) return;
  if (socket_.Send(tx_) != 0) {
    ++stats_.send_errors;
    return;
  }
  ++stats_.heartbeats_sent;
  last_sent_sequence_ = heartbeat.sequence;
}

core::BackendStatus UdpJointBackend::Handshake(double time_s) {
  // Poll in slices, re-sending the heartbeat, until a valid reply of our joint count comes.
  constexpr int kSliceMs = 20;
  const int slices = std::max(1, static_cast<int>(options_.handshake_timeout_s * 1000) / kSliceMs);
  for (int s = 0; s < slices; ++s) {
    SendHeartbeat(time_s);
    if (!socket_.WaitReadable(kSliceMs)) continue;
    for (;;) {
      int error_number = 0;
      const long n = socket_.Receive(rx_, nullptr, &error_number);
      if (n == -1) break;
      if (n == -2) {
        if (error_number == ECONNREFUSED) break;  // nothing listening yet; keep trying
        SetError(url_ + ": receive failed: " + std::strerror(error_number));
        return core::BackendStatus::kIoError;
      }
      const auto size = static_cast<size_t>(n);
      if (size > rx_.size()) {
        ++stats_.bad_packets;
        continue;
      }
      const std::span<const uint8_t> datagram(rx_.data(), size);
      JointStateMessage reply;
      if (DecodeState(datagram, &reply) == DecodeStatus::kOk &&
          reply.position.size() != static_cast<size_t>(num_joints())) {
        SetError(url_ + ": the device has " + std::to_string(reply.position.size()) +
                 " joints, the robot " + std::to_string(num_joints()));
        return core::BackendStatus::kProtocolMismatch;
      }
      if (Handle(datagram, time_s)) new_state_ = true;
    }
    if (new_state_) return core::BackendStatus::kOk;
  }
  SetError(url_ + ": no reply within " + std::to_string(options_.handshake_timeout_s) +
           " s (is the joint controller, or `rehearse emulate joints`, listening there?)");
  return core::BackendStatus::kTimeout;
}

void UdpJointBackend::Track(uint32_t sequence, double time_s) {
  Sent& slot = sent_[sequence % sent_.size()];
  if (slot.in_use && !slot.answered) ++stats_.missing_replies;
  slot = {sequence, time_s, true, false};
}

void UdpJointBackend::CountOutstanding() {
  const int slices = std::max(1, static_cast<int>(std::ceil(options_.drain_s * 1000.0)));
  for (int s = 0; s < slices && socket_.WaitReadable(1); ++s) {
    for (;;) {
      const long n = socket_.Receive(rx_);
      if (n < 0) break;
      if (static_cast<size_t>(n) > rx_.size()) continue;
      if (Handle({rx_.data(), static_cast<size_t>(n)}, 0.0)) new_state_ = true;
    }
  }
  for (Sent& slot : sent_) {
    if (slot.in_use && !slot.answered) ++stats_.missing_replies;
    slot = Sent{};
  }
}

bool UdpJointBackend::Handle(std::span<const uint8_t> datagram, double time_s) {
  if (DecodeState(datagram, &reply_) != DecodeStatus::kOk ||
      reply_.position.size() != static_cast<size_t>(num_joints())) {
    ++stats_.bad_packets;
    return false;
  }
  ++stats_.replies;
  Sent& slot = sent_[reply_.ack_sequence % sent_.size()];
  if (slot.in_use && slot.sequence == reply_.ack_sequence) {
    if (slot.answered) {
      ++stats_.duplicate_replies;
    } else {
      slot.answered = true;
      if (reply_.ack_sequence == last_sent_sequence_) {
        const double rtt = std::max(0.0, time_s - slot.time_s);
        ++stats_.round_trips;
        stats_.max_round_trip_s = std::max(stats_.max_round_trip_s, rtt);
        stats_.mean_round_trip_s +=
            (rtt - stats_.mean_round_trip_s) / static_cast<double>(stats_.round_trips);
      }
    }
  }
  if (SequenceDelta(reply_.ack_sequence, last_sent_sequence_) < 0) ++stats_.late_replies;
  if (have_device_sequence_) {
    const int32_t delta = SequenceDelta(reply_.sequence, device_sequence_);
    if (delta <= 0) {
      // Out of order: it fills a gap counted as lost when a later reply came first.
      if (delta < 0) {
        ++stats_.reordered_replies;
        if (stats_.lost_replies > 0) --stats_.lost_replies;
      }
      return false;
    }
    stats_.lost_replies += delta - 1;
  }
  have_device_sequence_ = true;
  device_sequence_ = reply_.sequence;
  std::swap(latest_, reply_);
  have_state_ = true;
  return true;
}

core::BackendStatus UdpJointBackend::OnRead(double time_s, double, core::JointState* state) {
  core::BackendStatus status = core::BackendStatus::kOk;
  for (;;) {
    int error_number = 0;
    const long n = socket_.Receive(rx_, nullptr, &error_number);
    if (n == -1) break;
    if (n == -2) {
      // ECONNREFUSED: the port answered "unreachable" to a command; the device is gone.
      SetError(url_ + ": receive failed: " + std::strerror(error_number));
      status = core::BackendStatus::kIoError;
      break;
    }
    if (static_cast<size_t>(n) > rx_.size()) {
      ++stats_.bad_packets;
      continue;
    }
    if (Handle({rx_.data(), static_cast<size_t>(n)}, time_s)) new_state_ = true;
  }
  if (have_state_) {
    const auto n = static_cast<Eigen::Index>(latest_.position.size());
    for (Eigen::Index j = 0; j < n; ++j) {
      state->position[j] = latest_.position[static_cast<size_t>(j)];
      state->velocity[j] = latest_.velocity[static_cast<size_t>(j)];
      state->effort[j] = latest_.effort[static_cast<size_t>(j)];
    }
    state->fault_flags = latest_.fault_flags;
  }
  state->fresh = new_state_;
  new_state_ = false;
  return status;
}

core::BackendStatus UdpJointBackend::OnWrite(double time_s, double,
                                             const core::GovernedCommand& command) {
  const auto n = static_cast<size_t>(command.num_joints());
  command_.sequence = next_sequence_++;
  command_.timestamp_us = Microseconds(time_s);
  command_.position.assign(command.position().data(), command.position().data() + n);
  command_.velocity.assign(command.velocity().data(), command.velocity().data() + n);
  command_.effort.assign(command.effort().data(), command.effort().data() + n);
  if (command.has_gains()) {
    command_.kp.assign(command.kp().data(), command.kp().data() + n);
    command_.kd.assign(command.kd().data(), command.kd().data() + n);
  } else {
    command_.kp.clear();
    command_.kd.clear();
  }
  if (!EncodeCommand(command_, &tx_)) return core::BackendStatus::kBadCommand;
  const int error_number = socket_.Send(tx_);
  if (error_number != 0) {
    ++stats_.send_errors;
    SetError(url_ + ": send failed: " + std::strerror(error_number));
    return core::BackendStatus::kIoError;
  }
  ++stats_.commands_sent;
  last_sent_sequence_ = command_.sequence;
  Track(command_.sequence, time_s);
  return core::BackendStatus::kOk;
}

}  // namespace rehearse::hardware
