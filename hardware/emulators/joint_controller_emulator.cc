#include "hardware/emulators/joint_controller_emulator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

namespace rehearse::hardware {

JointControllerEmulator::JointControllerEmulator(std::unique_ptr<core::JointDeviceModel> model,
                                                 JointEmulatorOptions options)
    : model_(std::move(model)), options_(std::move(options)) {}

JointControllerEmulator::~JointControllerEmulator() { Stop(); }

void JointControllerEmulator::Bind() {
  if (socket_.is_open()) return;
  std::string error;
  if (!socket_.Open(options_.listen, &error)) {
    throw std::runtime_error("joint emulator: " + error);
  }
  port_ = socket_.local_port();
}

void JointControllerEmulator::Start() {
  Bind();
  if (thread_.joinable()) return;
  stop_ = false;
  thread_ = std::thread([this] { Serve([this] { return !stop_.load(); }); });
}

void JointControllerEmulator::Stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void JointControllerEmulator::Run(const std::function<bool()>& keep_running) {
  Bind();
  Serve(keep_running);
}

JointEmulatorStats JointControllerEmulator::stats() const {
  std::lock_guard<std::mutex> lock(stats_mutex_);
  return stats_;
}

void JointControllerEmulator::Serve(const std::function<bool()>& keep_running) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  const auto elapsed_s = [&] {
    return std::chrono::duration<double>(Clock::now() - start).count();
  };
  std::mt19937_64 rng(options_.seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const int n = model_->num_joints();
  const double step_s = model_->step_s();
  int64_t steps_done = 0;
  double last_host_s = 0.0;
  std::optional<double> first_host_s;
  bool host_timed_out = false;
  uint32_t device_sequence = 0;
  std::vector<uint8_t> rx(65536), tx;
  std::optional<std::vector<uint8_t>> held;
  sockaddr_in held_to{};
  JointCommandMessage command;
  JointHeartbeatMessage heartbeat;
  JointStateMessage state;
  core::JointDeviceTargets targets;
  Eigen::VectorXd q, v, effort;
  uint32_t model_fault = 0;

  // Steps the model toward the wall clock, a few steps at a time so that datagrams are
  // answered between them; a model that falls further behind than max_lag_s skips ahead.
  const auto advance = [&] {
    const auto due = static_cast<int64_t>(std::floor(elapsed_s() / step_s));
    int64_t behind = due - steps_done;
    const auto max_lag = static_cast<int64_t>(std::ceil(options_.max_lag_s / step_s));
    if (behind > max_lag) {
      std::lock_guard<std::mutex> lock(stats_mutex_);
      ++stats_.overruns;
      steps_done += behind - max_lag;
      behind = max_lag;
    }
    const int64_t todo = std::min<int64_t>(behind, options_.max_steps_per_wake);
    for (int64_t s = 0; s < todo; ++s) {
      if (!model_->Advance()) model_fault = joint_protocol::kFaultModel;
    }
    steps_done += todo;
    if (todo > 0) {
      std::lock_guard<std::mutex> lock(stats_mutex_);
      stats_.model_steps += todo;
    }
    return behind > todo;  // still behind
  };

  bool behind = false;
  while (keep_running()) {
    const bool readable = socket_.WaitReadable(behind ? 0 : 1);
    behind = advance();
    const double now_s = elapsed_s();
    if (first_host_s && !host_timed_out && now_s - last_host_s > options_.host_timeout_s) {
      // Host silent: hold where the joints are.
      host_timed_out = true;
      model_->GetState(&q, &v, &effort);
      targets.position = q;
      targets.velocity = Eigen::VectorXd::Zero(n);
      targets.effort = Eigen::VectorXd::Zero(n);
      targets.kp.resize(0);
      targets.kd.resize(0);
      model_->SetTargets(targets);
      std::lock_guard<std::mutex> lock(stats_mutex_);
      ++stats_.host_timeouts;
    }
    if (!readable) continue;
    for (;;) {
      sockaddr_in from{};
      const long size = socket_.Receive(rx, &from);
      if (size < 0) break;
      const std::span<const uint8_t> datagram(rx.data(),
                                              std::min(static_cast<size_t>(size), rx.size()));
      JointMessageType type{};
      uint32_t ack = 0;
      uint64_t echo = 0;
      if (static_cast<size_t>(size) > rx.size() ||
          PeekMessage(datagram, &type) != DecodeStatus::kOk || type == JointMessageType::kState) {
        std::lock_guard<std::mutex> lock(stats_mutex_);
        ++stats_.bad_packets;
        continue;
      }
      if (type == JointMessageType::kCommand) {
        if (DecodeCommand(datagram, &command) != DecodeStatus::kOk) {
          std::lock_guard<std::mutex> lock(stats_mutex_);
          ++stats_.bad_packets;
          continue;
        }
        ack = command.sequence;
        echo = command.timestamp_us;
        // A command for another joint count is answered (the host sees the mismatch) but not
        // applied.
        if (command.position.size() == static_cast<size_t>(n)) {
          targets.position = Eigen::Map<const Eigen::VectorXd>(command.position.data(), n);
          targets.velocity = Eigen::Map<const Eigen::VectorXd>(command.velocity.data(), n);
          targets.effort = Eigen::Map<const Eigen::VectorXd>(command.effort.data(), n);
          if (command.kp.size() == static_cast<size_t>(n)) {
            targets.kp = Eigen::Map<const Eigen::VectorXd>(command.kp.data(), n);
            targets.kd = Eigen::Map<const Eigen::VectorXd>(command.kd.data(), n);
          } else {
            targets.kp.resize(0);
            targets.kd.resize(0);
          }
          model_->SetTargets(targets);
        }
        std::lock_guard<std::mutex> lock(stats_mutex_);
        ++stats_.commands;
      } else {
        if (DecodeHeartbeat(datagram, &heartbeat) != DecodeStatus::kOk) continue;
        ack = heartbeat.sequence;
        echo = heartbeat.timestamp_us;
        std::lock_guard<std::mutex> lock(stats_mutex_);
        ++stats_.heartbeats;
      }
      if (!first_host_s) first_host_s = now_s;
      last_host_s = now_s;
      host_timed_out = false;
      const double since_first_s = now_s - *first_host_s;
      if (options_.silent_after_s >= 0.0 && since_first_s >= options_.silent_after_s) continue;

      model_->GetState(&q, &v, &effort);
      state.sequence = ++device_sequence;
      state.timestamp_us = static_cast<uint64_t>(now_s * 1e6);
      state.ack_sequence = ack;
      state.echo_timestamp_us = echo;
      state.fault_flags = model_fault;
      if (options_.fault_after_s >= 0.0 && since_first_s >= options_.fault_after_s) {
        state.fault_flags |= joint_protocol::kFaultModel;
      }
      state.position.assign(q.data(), q.data() + q.size());
      state.velocity.assign(v.data(), v.data() + v.size());
      state.effort.assign(effort.data(), effort.data() + effort.size());
      if (!EncodeState(state, &tx)) continue;
      // Faults are injected on replies to commands only: the handshake stays clean.
      const double draw = type == JointMessageType::kCommand ? uniform(rng) : 1.0;
      std::lock_guard<std::mutex> lock(stats_mutex_);
      if (draw < options_.drop_probability) {
        ++stats_.replies_dropped;
        continue;
      }
      if (!held && draw < options_.drop_probability + options_.reorder_probability) {
        held = tx;
        held_to = from;
        ++stats_.replies_reordered;
        continue;
      }
      if (socket_.SendTo(tx, from) == 0) ++stats_.replies_sent;
      if (held) {
        if (socket_.SendTo(*held, held_to) == 0) ++stats_.replies_sent;
        held.reset();
      }
    }
  }
}

}  // namespace rehearse::hardware
