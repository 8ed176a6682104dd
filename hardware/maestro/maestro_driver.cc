#include "hardware/maestro/maestro_driver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "hardware/serial/serial_uri.h"

namespace rehearse::hardware {

MaestroDriver::MaestroDriver(std::unique_ptr<SerialPort> port, std::vector<FaceServo> servos,
                             std::vector<MaestroBoard> boards)
    : port_(std::move(port)), servos_(std::move(servos)), boards_(std::move(boards)) {
  if (boards_.empty()) {
    if (servos_.empty() || servos_.size() > static_cast<size_t>(kMaxChannels)) {
      throw std::invalid_argument("maestro: a Maestro drives 1 .. 24 servos, the table has " +
                                  std::to_string(servos_.size()));
    }
    boards_.push_back({-1, 0, static_cast<int>(servos_.size())});
  }
  int next = 0;
  for (const MaestroBoard& b : boards_) {
    if (b.first_servo != next || b.count < 1 || b.count > kMaxChannels || b.device < -1 ||
        b.device > 127 || (b.device < 0 && boards_.size() > 1)) {
      throw std::invalid_argument("maestro: board of device " + std::to_string(b.device) +
                                  " (servos " + std::to_string(b.first_servo) + " + " +
                                  std::to_string(b.count) +
                                  ") does not continue the table in order with 1 .. 24 servos");
    }
    next += b.count;
  }
  if (static_cast<size_t>(next) != servos_.size()) {
    throw std::invalid_argument("maestro: the boards drive " + std::to_string(next) +
                                " servos, the table has " + std::to_string(servos_.size()));
  }
  for (size_t i = 0; i < servos_.size(); ++i) {
    if (servos_[i].id != static_cast<int>(i)) {
      throw std::invalid_argument("maestro: servo ids are channels 0 .. N-1 in order; entry " +
                                  std::to_string(i) + " has id " + std::to_string(servos_[i].id));
    }
    (void)ToFirmwareServo(servos_[i], "maestro: servo " + servos_[i].joint);
  }
}

std::unique_ptr<MaestroDriver> MaestroDriver::Open(const std::string& uri,
                                                   std::vector<FaceServo> servos) {
  const MaestroUri parsed = ParseMaestroUri(uri);
  std::vector<MaestroBoard> boards = MaestroBoardsFor(parsed, uri, servos.size());
  return std::make_unique<MaestroDriver>(SerialPort::Open(parsed.path, parsed.baud),
                                         std::move(servos), std::move(boards));
}

uint16_t MaestroDriver::QuarterMicros(const FaceServo& s, double position) {
  const double q = std::clamp(position, s.lower, s.upper);
  double a = s.pwm_at_lower_us;
  double b = s.pwm_at_upper_us;
  if (s.direction < 0) std::swap(a, b);
  const double us = a + (q - s.lower) / (s.upper - s.lower) * (b - a);
  return static_cast<uint16_t>(std::lround(us * 4.0));
}

std::vector<uint8_t> MaestroDriver::EncodeSetMultipleTargets(uint8_t first_channel,
                                                             std::span<const uint16_t> quarter_us,
                                                             int device) {
  std::vector<uint8_t> out;
  out.reserve(5 + 2 * quarter_us.size());
  if (device >= 0) {
    out.push_back(0xAA);
    out.push_back(static_cast<uint8_t>(device & 0x7F));
    out.push_back(0x1F);  // 0x9F with its top bit cleared
  } else {
    out.push_back(0x9F);
  }
  out.push_back(static_cast<uint8_t>(quarter_us.size()));
  out.push_back(first_channel);
  for (const uint16_t target : quarter_us) {
    out.push_back(static_cast<uint8_t>(target & 0x7F));
    out.push_back(static_cast<uint8_t>((target >> 7) & 0x7F));
  }
  return out;
}

IoStatus MaestroDriver::SetTargets(std::span<const double> positions) {
  if (positions.size() != servos_.size()) {
    last_error_ = "maestro: expected " + std::to_string(servos_.size()) + " targets, got " +
                  std::to_string(positions.size());
    return IoStatus::kError;
  }
  std::vector<uint16_t> targets(positions.size());
  for (size_t i = 0; i < positions.size(); ++i) {
    if (std::isnan(positions[i])) {
      last_error_ = "maestro: target of " + servos_[i].joint + " is NaN";
      return IoStatus::kError;
    }
    if (positions[i] < servos_[i].lower || positions[i] > servos_[i].upper) ++targets_clamped_;
    targets[i] = QuarterMicros(servos_[i], positions[i]);
  }
  std::vector<uint8_t> command;
  for (const MaestroBoard& b : boards_) {
    const std::vector<uint8_t> one = EncodeSetMultipleTargets(
        0, std::span<const uint16_t>(targets.data() + b.first_servo, static_cast<size_t>(b.count)),
        b.device);
    command.insert(command.end(), one.begin(), one.end());
  }
  const IoStatus status = port_->Write(command, 50);
  if (status == IoStatus::kOk) ++commands_sent_;
  if (status == IoStatus::kError || status == IoStatus::kDisconnected)
    last_error_ = port_->last_error();
  return status;
}

IoStatus MaestroDriver::GetErrors(uint16_t* errors, int timeout_ms, size_t board) {
  if (board >= boards_.size()) {
    last_error_ = "maestro: no board " + std::to_string(board);
    return IoStatus::kError;
  }
  const int device = boards_[board].device;
  std::vector<uint8_t> command;
  if (device >= 0) {
    command = {0xAA, static_cast<uint8_t>(device), 0x21};  // 0xA1 with its top bit cleared
  } else {
    command = {0xA1};
  }
  // Whatever an earlier board left unread is not this board's answer.
  uint8_t stale[64];
  while (port_->Read(stale, 0).status == IoStatus::kOk) {
  }
  IoStatus status = port_->Write(command, timeout_ms);
  if (status != IoStatus::kOk) return status;
  uint8_t reply[2];
  size_t got = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (got < 2) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return IoStatus::kTimeout;
    const IoResult r = port_->Read({reply + got, 2 - got}, static_cast<int>(left.count()));
    if (r.status == IoStatus::kDisconnected || r.status == IoStatus::kError) {
      last_error_ = port_->last_error();
      return r.status;
    }
    got += r.bytes;
  }
  *errors = static_cast<uint16_t>(reply[0] | (reply[1] << 8));
  return IoStatus::kOk;
}

}  // namespace rehearse::hardware
