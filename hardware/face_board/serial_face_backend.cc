#include "hardware/face_board/serial_face_backend.h"

#include <chrono>
#include <exception>
#include <stdexcept>
#include <utility>

#include "hardware/serial/serial_uri.h"

namespace rehearse::hardware {
namespace {

constexpr uint32_t kStateFaults =
    FACE_FAULT_WATCHDOG | FACE_FAULT_ESTOP | FACE_FAULT_DEFAULT_CONFIG;

}  // namespace

std::vector<std::string> ServoJointNames(const std::vector<FaceServo>& servos) {
  std::vector<std::string> names;
  names.reserve(servos.size());
  for (const FaceServo& s : servos) names.push_back(s.joint);
  return names;
}

SerialFaceBackend::SerialFaceBackend(const std::string& uri, std::vector<FaceServo> servos,
                                     SerialFaceBackendOptions options)
    : core::Backend(ServoJointNames(servos)),
      uri_(uri),
      servos_(std::move(servos)),
      options_(options) {
  (void)ParseSerialUri(uri_, "serial");  // throws with the reason
  if (servos_.empty()) throw std::invalid_argument(uri_ + ": an empty servo table");
}

SerialFaceBackend::~SerialFaceBackend() = default;

FaceLinkCounters SerialFaceBackend::counters() const {
  return client_ ? client_->counters() : FaceLinkCounters{};
}

core::BackendStatus SerialFaceBackend::LinkFailure(FaceLinkStatus status, const std::string& what) {
  std::string message = uri_ + ": " + what + ": " + FaceLinkStatusName(status);
  if (client_ && !client_->port().last_error().empty())
    message += " (" + client_->port().last_error() + ")";
  SetError(message);
  switch (status) {
    case FaceLinkStatus::kDisconnected:
      return core::BackendStatus::kDeviceFault;
    case FaceLinkStatus::kNoAck:
    case FaceLinkStatus::kStale:
      return core::BackendStatus::kTimeout;
    case FaceLinkStatus::kRefused:
      return core::BackendStatus::kProtocolMismatch;
    case FaceLinkStatus::kBadArgument:
      return core::BackendStatus::kBadCommand;
    case FaceLinkStatus::kOk:
    case FaceLinkStatus::kIoError:
      break;
  }
  return core::BackendStatus::kIoError;
}

core::BackendStatus SerialFaceBackend::OnConfigure() {
  try {
    const SerialUri parsed = ParseSerialUri(uri_, "serial");
    client_ = std::make_unique<FaceBoardClient>(SerialPort::Open(parsed.path, parsed.baud),
                                                options_.client);
  } catch (const std::exception& e) {
    SetError(e.what());
    return core::BackendStatus::kIoError;
  }
  FaceBoardConfig config;
  config.servos = servos_;
  config.watchdog_ms = options_.watchdog_ms;
  config.telemetry_period_ms = options_.telemetry_period_ms;
  FaceLinkStatus status = FaceLinkStatus::kOk;
  try {
    status = client_->Configure(config);
  } catch (const std::invalid_argument& e) {
    SetError(uri_ + ": " + e.what());
    client_.reset();
    return core::BackendStatus::kBadCommand;
  }
  if (status != FaceLinkStatus::kOk) {
    const core::BackendStatus result = LinkFailure(status, "CONFIG");
    client_.reset();
    return result;
  }
  telemetry_seen_ = client_->counters().telemetry_received;
  return core::BackendStatus::kOk;
}

core::BackendStatus SerialFaceBackend::OnActivate(double /*time_s*/) {
  // Feed the watchdog and wait for a telemetry newer than the ones read so far; the base class
  // then reads it and latches its positions.
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::milliseconds(options_.handshake_timeout_ms);
  FaceLinkStatus sent = client_->SendHeartbeat();
  if (sent != FaceLinkStatus::kOk) return LinkFailure(sent, "HEARTBEAT");
  auto next_heartbeat = std::chrono::steady_clock::now() + std::chrono::milliseconds(50);
  while (client_->counters().telemetry_received == telemetry_seen_) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) {
      SetError(uri_ + ": no TELEMETRY within " + std::to_string(options_.handshake_timeout_ms) +
               " ms of activation");
      return core::BackendStatus::kTimeout;
    }
    const FaceLinkStatus polled = client_->Poll(5);
    if (polled == FaceLinkStatus::kDisconnected || polled == FaceLinkStatus::kIoError)
      return LinkFailure(polled, "activation");
    if (now >= next_heartbeat) {
      next_heartbeat = now + std::chrono::milliseconds(50);
      sent = client_->SendHeartbeat();
      if (sent != FaceLinkStatus::kOk) return LinkFailure(sent, "HEARTBEAT");
    }
  }
  return core::BackendStatus::kOk;
}

core::BackendStatus SerialFaceBackend::OnDeactivate() { return core::BackendStatus::kOk; }

core::BackendStatus SerialFaceBackend::OnRead(double /*time_s*/, double /*period_s*/,
                                              core::JointState* state) {
  if (!client_) return core::BackendStatus::kNotConfigured;
  const FaceLinkStatus polled = client_->Poll(0);
  if (polled == FaceLinkStatus::kDisconnected || polled == FaceLinkStatus::kIoError) {
    state->fault_flags = 0;
    return LinkFailure(polled, "read");
  }
  // kStale is no failure here: the state is simply not fresh, and the governor's watchdog
  // decides.
  const uint64_t received = client_->counters().telemetry_received;
  state->fresh = received != telemetry_seen_;
  telemetry_seen_ = received;
  const std::vector<double> q = client_->TelemetryPositions();
  if (q.size() == servos_.size()) {
    for (size_t i = 0; i < q.size(); ++i) state->position[static_cast<Eigen::Index>(i)] = q[i];
  } else if (state->fresh) {
    SetError(uri_ + ": TELEMETRY with " + std::to_string(q.size()) + " positions, expected " +
             std::to_string(servos_.size()));
    return core::BackendStatus::kProtocolMismatch;
  }
  const auto& telemetry = client_->telemetry();
  state->fault_flags = telemetry ? (telemetry->faults & kStateFaults) : 0u;
  if (state->fresh && telemetry && (telemetry->faults & FACE_FAULT_CLAMPED) != 0)
    ++clamped_reports_;
  return core::BackendStatus::kOk;
}

core::BackendStatus SerialFaceBackend::OnWrite(double /*time_s*/, double /*period_s*/,
                                               const core::GovernedCommand& command) {
  if (!client_) return core::BackendStatus::kNotConfigured;
  if (client_->port().disconnected()) {
    return LinkFailure(FaceLinkStatus::kDisconnected, "write");
  }
  const Eigen::VectorXd& q = command.position();
  const FaceLinkStatus sent =
      client_->SendTargets(std::span<const double>(q.data(), static_cast<size_t>(q.size())));
  if (sent != FaceLinkStatus::kOk) return LinkFailure(sent, "SET_TARGETS");
  return core::BackendStatus::kOk;
}

core::BackendStatus SerialFaceBackend::EStop(uint8_t action) {
  if (!client_) return core::BackendStatus::kNotConfigured;
  const FaceLinkStatus status = client_->EStop(action);
  if (status != FaceLinkStatus::kOk) return LinkFailure(status, "ESTOP");
  return core::BackendStatus::kOk;
}

}  // namespace rehearse::hardware
