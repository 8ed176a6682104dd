#include "hardware/maestro/maestro_backend.h"

#include <cstdio>
#include <exception>
#include <stdexcept>
#include <utility>

#include "hardware/face_board/serial_face_backend.h"
#include "hardware/maestro/maestro_uri.h"

namespace rehearse::hardware {

MaestroBackend::MaestroBackend(const std::string& uri, std::vector<FaceServo> servos,
                               int handshake_timeout_ms)
    : core::Backend(ServoJointNames(servos)),
      uri_(uri),
      servos_(std::move(servos)),
      handshake_timeout_ms_(handshake_timeout_ms) {
  if (servos_.empty()) throw std::invalid_argument(uri_ + ": an empty servo table");
  // Both throw with the reason.
  boards_ = MaestroBoardsFor(ParseMaestroUri(uri_), uri_, servos_.size());
  last_command_.resize(static_cast<Eigen::Index>(servos_.size()));
  for (size_t i = 0; i < servos_.size(); ++i)
    last_command_[static_cast<Eigen::Index>(i)] = servos_[i].neutral;
}

MaestroBackend::~MaestroBackend() = default;

core::BackendStatus MaestroBackend::OnConfigure() {
  try {
    const MaestroUri parsed = ParseMaestroUri(uri_);
    driver_ = std::make_unique<MaestroDriver>(SerialPort::Open(parsed.path, parsed.baud), servos_,
                                              boards_);
  } catch (const std::exception& e) {
    SetError(e.what());
    return core::BackendStatus::kIoError;
  }
  for (size_t k = 0; k < boards_.size(); ++k) {
    const int device = boards_[k].device;
    const std::string which = device < 0 ? "the Maestro" : "device " + std::to_string(device);
    uint16_t errors = 0;
    const IoStatus status = driver_->GetErrors(&errors, handshake_timeout_ms_, k);
    if (status != IoStatus::kOk) {
      SetError(uri_ + ": no answer to Get Errors from " + which + " within " +
               std::to_string(handshake_timeout_ms_) + " ms (" + IoStatusName(status) +
               (device < 0 ? "): is a Maestro on its command port, in USB Dual Port mode?"
                           : "): is a Maestro with this device number on the line, the first in "
                             "USB Chained mode?"));
      driver_.reset();
      return status == IoStatus::kTimeout ? core::BackendStatus::kTimeout
                                          : core::BackendStatus::kIoError;
    }
    if (errors != 0) {
      char hex[16];
      std::snprintf(hex, sizeof(hex), "0x%04x", errors);
      SetError(uri_ + ": " + which + " reports errors " + hex);
      driver_.reset();
      return core::BackendStatus::kDeviceFault;
    }
  }
  return core::BackendStatus::kOk;
}

core::BackendStatus MaestroBackend::OnActivate(double /*time_s*/) {
  for (size_t i = 0; i < servos_.size(); ++i)
    last_command_[static_cast<Eigen::Index>(i)] = servos_[i].neutral;
  return core::BackendStatus::kOk;
}

core::BackendStatus MaestroBackend::OnDeactivate() { return core::BackendStatus::kOk; }

core::BackendStatus MaestroBackend::OnRead(double /*time_s*/, double /*period_s*/,
                                           core::JointState* state) {
  if (!driver_) return core::BackendStatus::kNotConfigured;
  if (driver_->port().disconnected()) {
    SetError(uri_ + ": the port hung up (" + driver_->port().last_error() + ")");
    return core::BackendStatus::kDeviceFault;
  }
  state->position = last_command_;
  state->fresh = true;
  return core::BackendStatus::kOk;
}

core::BackendStatus MaestroBackend::OnWrite(double /*time_s*/, double /*period_s*/,
                                            const core::GovernedCommand& command) {
  if (!driver_) return core::BackendStatus::kNotConfigured;
  if (driver_->port().disconnected()) {
    SetError(uri_ + ": the port hung up (" + driver_->port().last_error() + ")");
    return core::BackendStatus::kDeviceFault;
  }
  const Eigen::VectorXd& q = command.position();
  const IoStatus status =
      driver_->SetTargets(std::span<const double>(q.data(), static_cast<size_t>(q.size())));
  switch (status) {
    case IoStatus::kOk:
      last_command_ = q;
      return core::BackendStatus::kOk;
    case IoStatus::kTimeout:
      SetError(uri_ + ": the port took no data within the write timeout");
      return core::BackendStatus::kTimeout;
    case IoStatus::kDisconnected:
      SetError(uri_ + ": the port hung up (" + driver_->last_error() + ")");
      return core::BackendStatus::kDeviceFault;
    case IoStatus::kError:
      break;
  }
  SetError(driver_->last_error());
  return core::BackendStatus::kIoError;
}

}  // namespace rehearse::hardware
