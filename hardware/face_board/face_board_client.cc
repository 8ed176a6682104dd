#include "hardware/face_board/face_board_client.h"

#include <array>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace rehearse::hardware {
namespace {

FaceLinkStatus FromIo(IoStatus status) {
  switch (status) {
    case IoStatus::kOk:
      return FaceLinkStatus::kOk;
    case IoStatus::kTimeout:
      return FaceLinkStatus::kOk;  // counted by the caller
    case IoStatus::kDisconnected:
      return FaceLinkStatus::kDisconnected;
    case IoStatus::kError:
      return FaceLinkStatus::kIoError;
  }
  return FaceLinkStatus::kIoError;
}

}  // namespace

const char* FaceLinkStatusName(FaceLinkStatus status) {
  switch (status) {
    case FaceLinkStatus::kOk:
      return "ok";
    case FaceLinkStatus::kNoAck:
      return "no ACK";
    case FaceLinkStatus::kRefused:
      return "refused by the board";
    case FaceLinkStatus::kStale:
      return "telemetry stale";
    case FaceLinkStatus::kDisconnected:
      return "disconnected";
    case FaceLinkStatus::kIoError:
      return "I/O error";
    case FaceLinkStatus::kBadArgument:
      return "bad argument";
  }
  return "unknown";
}

FaceBoardClient::FaceBoardClient(std::unique_ptr<SerialPort> port, FaceClientOptions options)
    : port_(std::move(port)),
      options_(options),
      last_telemetry_time_(std::chrono::steady_clock::now()) {
  face_parser_init(&parser_);
}

FaceLinkStatus FaceBoardClient::SendFrame(uint8_t type, const uint8_t* payload, size_t length) {
  std::array<uint8_t, FACE_MAX_FRAME> frame{};
  const size_t n = face_encode(type, seq_, payload, length, frame.data(), frame.size());
  if (n == 0) return FaceLinkStatus::kBadArgument;
  ++seq_;
  const IoStatus io =
      port_->Write(std::span<const uint8_t>(frame.data(), n), options_.write_timeout_ms);
  if (io == IoStatus::kTimeout) ++counters_.write_timeouts;
  if (io == IoStatus::kOk) ++counters_.frames_sent;
  return FromIo(io);
}

FaceLinkStatus FaceBoardClient::SendWithAck(uint8_t type, const uint8_t* payload, size_t length) {
  for (int attempt = 0; attempt <= options_.retries; ++attempt) {
    if (attempt > 0) ++counters_.retries;
    const uint16_t seq = seq_;
    last_ack_.reset();
    const FaceLinkStatus sent = SendFrame(type, payload, length);
    if (sent != FaceLinkStatus::kOk) return sent;
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::milliseconds(options_.ack_timeout_ms);
    while (std::chrono::steady_clock::now() < deadline) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      const FaceLinkStatus polled = Poll(static_cast<int>(left.count()) + 1);
      if (polled == FaceLinkStatus::kDisconnected || polled == FaceLinkStatus::kIoError)
        return polled;
      if (last_ack_ && last_ack_->acked_type == type && last_ack_->acked_seq == seq) {
        return last_ack_->status == FACE_ACK_OK ? FaceLinkStatus::kOk : FaceLinkStatus::kRefused;
      }
    }
  }
  return FaceLinkStatus::kNoAck;
}

FaceLinkStatus FaceBoardClient::Configure(const FaceBoardConfig& config) {
  const face_board_settings settings = ToFirmwareSettings(config);
  std::vector<face_servo_config> records;
  for (size_t i = 0; i < config.servos.size(); ++i) {
    if (config.servos[i].id != static_cast<int>(i)) {
      throw std::invalid_argument("face board: servo " + std::to_string(i) + " has id " +
                                  std::to_string(config.servos[i].id) +
                                  " (expected ids 0 .. N-1 in order)");
    }
    records.push_back(ToFirmwareServo(config.servos[i], "servo " + config.servos[i].joint));
  }
  std::array<uint8_t, FACE_MAX_PAYLOAD> payload{};
  // Servo records first, so the board never runs a servo count with a stale record.
  for (size_t i = 0; i < records.size(); ++i) {
    face_config item{};
    item.item = static_cast<uint8_t>(i);
    item.servo = records[i];
    const FaceLinkStatus s =
        SendWithAck(FACE_MSG_CONFIG, payload.data(), face_pack_config(&item, payload.data()));
    if (s != FaceLinkStatus::kOk) return s;
  }
  face_config board{};
  board.item = FACE_CONFIG_BOARD;
  board.board = settings;
  const FaceLinkStatus s =
      SendWithAck(FACE_MSG_CONFIG, payload.data(), face_pack_config(&board, payload.data()));
  if (s != FaceLinkStatus::kOk) return s;
  servos_ = config.servos;
  return FaceLinkStatus::kOk;
}

FaceLinkStatus FaceBoardClient::SendTargets(std::span<const double> positions) {
  if (servos_.empty() || positions.size() != servos_.size()) return FaceLinkStatus::kBadArgument;
  std::array<int16_t, FACE_MAX_SERVOS> counts{};
  for (size_t i = 0; i < positions.size(); ++i) {
    // A NaN would saturate to a limit: refuse the frame instead of moving there.
    if (!std::isfinite(positions[i])) return FaceLinkStatus::kBadArgument;
    counts[i] = ToCounts(positions[i], servos_[i].counts_per_unit);
  }
  return SendTargetCounts(std::span<const int16_t>(counts.data(), positions.size()));
}

FaceLinkStatus FaceBoardClient::SendTargetCounts(std::span<const int16_t> counts) {
  if (counts.empty() || counts.size() > FACE_MAX_SERVOS) return FaceLinkStatus::kBadArgument;
  face_set_targets msg{};
  msg.count = static_cast<uint8_t>(counts.size());
  for (size_t i = 0; i < counts.size(); ++i) msg.targets[i] = counts[i];
  std::array<uint8_t, FACE_MAX_PAYLOAD> payload{};
  const FaceLinkStatus s =
      SendFrame(FACE_MSG_SET_TARGETS, payload.data(), face_pack_set_targets(&msg, payload.data()));
  if (s == FaceLinkStatus::kOk) ++counters_.targets_sent;
  return s;
}

FaceLinkStatus FaceBoardClient::SendHeartbeat() {
  const FaceLinkStatus s = SendFrame(FACE_MSG_HEARTBEAT, nullptr, 0);
  if (s == FaceLinkStatus::kOk) ++counters_.heartbeats_sent;
  return s;
}

FaceLinkStatus FaceBoardClient::EStop(uint8_t action) {
  std::array<uint8_t, FACE_MAX_PAYLOAD> payload{};
  return SendWithAck(FACE_MSG_ESTOP, payload.data(), face_pack_estop(action, payload.data()));
}

void FaceBoardClient::OnFrame(void* ctx, const face_frame* frame) {
  static_cast<FaceBoardClient*>(ctx)->Handle(*frame);
}

void FaceBoardClient::Handle(const face_frame& frame) {
  if (have_board_seq_) {
    const uint16_t gap = static_cast<uint16_t>(frame.seq - static_cast<uint16_t>(board_seq_ + 1));
    if (gap != 0 && gap < 0x8000u) counters_.board_frames_lost += gap;
  }
  have_board_seq_ = true;
  board_seq_ = frame.seq;
  if (frame.type == FACE_MSG_TELEMETRY) {
    face_telemetry t{};
    if (face_unpack_telemetry(frame.payload, frame.length, &t) != 0) {
      ++counters_.framing_errors;
      return;
    }
    telemetry_ = t;
    ++counters_.telemetry_received;
    last_telemetry_time_ = std::chrono::steady_clock::now();
    stale_reported_ = false;
  } else if (frame.type == FACE_MSG_ACK) {
    face_ack a{};
    if (face_unpack_ack(frame.payload, frame.length, &a) != 0) {
      ++counters_.framing_errors;
      return;
    }
    last_ack_ = a;
    ++counters_.acks_received;
  } else {
    ++counters_.framing_errors;
  }
}

void FaceBoardClient::SyncParserCounters() {
  counters_.crc_errors = parser_.stats.crc_errors;
  counters_.resyncs = parser_.stats.resyncs;
  counters_.discarded_bytes = parser_.stats.discarded_bytes;
}

FaceLinkStatus FaceBoardClient::Poll(int timeout_ms) {
  std::array<uint8_t, 512> buffer{};
  const uint64_t header_errors_before = parser_.stats.framing_errors;
  IoResult r = port_->Read(buffer, timeout_ms);
  while (r.status == IoStatus::kOk) {
    face_parser_feed(&parser_, buffer.data(), r.bytes, &FaceBoardClient::OnFrame, this);
    r = port_->Read(buffer, 0);
  }
  counters_.framing_errors += parser_.stats.framing_errors - header_errors_before;
  SyncParserCounters();
  if (r.status == IoStatus::kDisconnected) return FaceLinkStatus::kDisconnected;
  if (r.status == IoStatus::kError) return FaceLinkStatus::kIoError;
  if (telemetry_age_ms() > options_.telemetry_timeout_ms) {
    if (!stale_reported_) ++counters_.telemetry_timeouts;
    stale_reported_ = true;
    return FaceLinkStatus::kStale;
  }
  return FaceLinkStatus::kOk;
}

std::vector<double> FaceBoardClient::TelemetryPositions() const {
  std::vector<double> q;
  if (!telemetry_ || servos_.empty()) return q;
  for (size_t i = 0; i < telemetry_->servo_count && i < servos_.size(); ++i)
    q.push_back(telemetry_->positions[i] / servos_[i].counts_per_unit);
  return q;
}

double FaceBoardClient::telemetry_age_ms() const {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() -
                                                   last_telemetry_time_)
      .count();
}

}  // namespace rehearse::hardware
