#include "hardware/joint_controller/protocol.h"

#include <array>
#include <bit>
#include <cmath>
#include <cstring>

namespace rehearse::hardware {
namespace {

using namespace joint_protocol;

constexpr std::array<uint32_t, 256> MakeCrcTable() {
  std::array<uint32_t, 256> table{};
  for (uint32_t i = 0; i < 256; ++i) {
    uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    table[i] = c;
  }
  return table;
}
constexpr std::array<uint32_t, 256> kCrcTable = MakeCrcTable();

// Little-endian writer / reader; floats as IEEE-754 binary32.
class Writer {
 public:
  explicit Writer(std::vector<uint8_t>* out) : out_(out) {}
  void U8(uint8_t v) { out_->push_back(v); }
  void U16(uint16_t v) {
    for (int i = 0; i < 2; ++i) out_->push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  void U32(uint32_t v) {
    for (int i = 0; i < 4; ++i) out_->push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  void U64(uint64_t v) {
    for (int i = 0; i < 8; ++i) out_->push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  void F32(double v) { U32(std::bit_cast<uint32_t>(static_cast<float>(v))); }

 private:
  std::vector<uint8_t>* out_;
};

class Reader {
 public:
  explicit Reader(std::span<const uint8_t> data) : data_(data) {}
  uint8_t U8() { return data_[pos_++]; }
  uint16_t U16() {
    uint16_t v = 0;
    for (int i = 0; i < 2; ++i) v = static_cast<uint16_t>(v | (data_[pos_++] << (8 * i)));
    return v;
  }
  uint32_t U32() {
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(data_[pos_++]) << (8 * i);
    return v;
  }
  uint64_t U64() {
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<uint64_t>(data_[pos_++]) << (8 * i);
    return v;
  }
  // False when the value is not finite.
  bool F32(double* v) {
    const float f = std::bit_cast<float>(U32());
    *v = static_cast<double>(f);
    return std::isfinite(f);
  }

 private:
  std::span<const uint8_t> data_;
  size_t pos_ = 0;
};

void WriteHeader(Writer& w, JointMessageType type, size_t num_joints, uint16_t flags,
                 uint32_t sequence, uint64_t timestamp_us) {
  w.U8(kMagic0);
  w.U8(kMagic1);
  w.U8(kVersion);
  w.U8(static_cast<uint8_t>(type));
  w.U16(static_cast<uint16_t>(num_joints));
  w.U16(flags);
  w.U32(sequence);
  w.U64(timestamp_us);
}

void AppendCrc(std::vector<uint8_t>* out) {
  const uint32_t crc = Crc32(*out);
  Writer(out).U32(crc);
}

struct Header {
  JointMessageType type = JointMessageType::kCommand;
  uint16_t num_joints = 0;
  uint16_t flags = 0;
  uint32_t sequence = 0;
  uint64_t timestamp_us = 0;
};

size_t ExpectedSize(JointMessageType type, size_t n, uint16_t flags) {
  switch (type) {
    case JointMessageType::kCommand:
      return CommandSize(n, (flags & kFlagHasGains) != 0);
    case JointMessageType::kState:
      return StateSize(n);
    case JointMessageType::kHeartbeat:
      return HeartbeatSize();
  }
  return 0;
}

DecodeStatus DecodeHeader(std::span<const uint8_t> data, Header* header) {
  if (data.size() < kHeaderSize + kCrcSize) return DecodeStatus::kTooShort;
  if (data[0] != kMagic0 || data[1] != kMagic1) return DecodeStatus::kBadMagic;
  if (data[2] != kVersion) return DecodeStatus::kBadVersion;
  const uint8_t type = data[3];
  if (type < 1 || type > 3) return DecodeStatus::kBadType;
  Reader r(data.subspan(4));
  header->type = static_cast<JointMessageType>(type);
  header->num_joints = r.U16();
  header->flags = r.U16();
  header->sequence = r.U32();
  header->timestamp_us = r.U64();
  if (header->num_joints > kMaxJoints) return DecodeStatus::kTooManyJoints;
  if (data.size() != ExpectedSize(header->type, header->num_joints, header->flags)) {
    return DecodeStatus::kBadLength;
  }
  const size_t body = data.size() - kCrcSize;
  const uint32_t crc = Reader(data.subspan(body)).U32();
  if (crc != Crc32(data.first(body))) return DecodeStatus::kBadCrc;
  return DecodeStatus::kOk;
}

bool ReadJoints(Reader& r, size_t n, std::vector<double>* a, std::vector<double>* b,
                std::vector<double>* c) {
  a->resize(n);
  b->resize(n);
  c->resize(n);
  bool finite = true;
  for (size_t j = 0; j < n; ++j) {
    finite = r.F32(&(*a)[j]) && finite;
    finite = r.F32(&(*b)[j]) && finite;
    finite = r.F32(&(*c)[j]) && finite;
  }
  return finite;
}

}  // namespace

std::string_view DecodeStatusName(DecodeStatus status) {
  switch (status) {
    case DecodeStatus::kOk:
      return "ok";
    case DecodeStatus::kTooShort:
      return "too short";
    case DecodeStatus::kBadMagic:
      return "bad magic";
    case DecodeStatus::kBadVersion:
      return "unsupported version";
    case DecodeStatus::kBadType:
      return "unknown message type";
    case DecodeStatus::kTooManyJoints:
      return "too many joints";
    case DecodeStatus::kBadLength:
      return "length does not match the header";
    case DecodeStatus::kBadCrc:
      return "CRC mismatch";
    case DecodeStatus::kNonFinite:
      return "non-finite value";
    case DecodeStatus::kWrongType:
      return "unexpected message type";
  }
  return "unknown";
}

uint32_t Crc32(std::span<const uint8_t> data) {
  uint32_t c = 0xFFFFFFFFu;
  for (uint8_t byte : data) c = kCrcTable[(c ^ byte) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

size_t CommandSize(size_t num_joints, bool with_gains) {
  return kHeaderSize + num_joints * 4 * (with_gains ? 5 : 3) + kCrcSize;
}
size_t StateSize(size_t num_joints) { return kHeaderSize + 4 + 8 + 4 + num_joints * 12 + kCrcSize; }
size_t HeartbeatSize() { return kHeaderSize + kCrcSize; }

bool EncodeCommand(const JointCommandMessage& m, std::vector<uint8_t>* out) {
  const size_t n = m.position.size();
  const bool gains = !m.kp.empty();
  if (n > kMaxJoints || m.velocity.size() != n || m.effort.size() != n ||
      m.kp.size() != m.kd.size() || (gains && m.kp.size() != n)) {
    return false;
  }
  out->clear();
  out->reserve(CommandSize(n, gains));
  Writer w(out);
  WriteHeader(w, JointMessageType::kCommand, n, gains ? kFlagHasGains : 0, m.sequence,
              m.timestamp_us);
  for (size_t j = 0; j < n; ++j) {
    w.F32(m.position[j]);
    w.F32(m.velocity[j]);
    w.F32(m.effort[j]);
    if (gains) {
      w.F32(m.kp[j]);
      w.F32(m.kd[j]);
    }
  }
  AppendCrc(out);
  return true;
}

bool EncodeState(const JointStateMessage& m, std::vector<uint8_t>* out) {
  const size_t n = m.position.size();
  if (n > kMaxJoints || m.velocity.size() != n || m.effort.size() != n) return false;
  out->clear();
  out->reserve(StateSize(n));
  Writer w(out);
  WriteHeader(w, JointMessageType::kState, n, 0, m.sequence, m.timestamp_us);
  w.U32(m.ack_sequence);
  w.U64(m.echo_timestamp_us);
  w.U32(m.fault_flags);
  for (size_t j = 0; j < n; ++j) {
    w.F32(m.position[j]);
    w.F32(m.velocity[j]);
    w.F32(m.effort[j]);
  }
  AppendCrc(out);
  return true;
}

bool EncodeHeartbeat(const JointHeartbeatMessage& m, std::vector<uint8_t>* out) {
  if (m.num_joints > kMaxJoints) return false;
  out->clear();
  out->reserve(HeartbeatSize());
  Writer w(out);
  WriteHeader(w, JointMessageType::kHeartbeat, m.num_joints, 0, m.sequence, m.timestamp_us);
  AppendCrc(out);
  return true;
}

DecodeStatus PeekMessage(std::span<const uint8_t> data, JointMessageType* type) {
  Header header;
  const DecodeStatus status = DecodeHeader(data, &header);
  if (status == DecodeStatus::kOk) *type = header.type;
  return status;
}

DecodeStatus DecodeCommand(std::span<const uint8_t> data, JointCommandMessage* m) {
  Header h;
  const DecodeStatus status = DecodeHeader(data, &h);
  if (status != DecodeStatus::kOk) return status;
  if (h.type != JointMessageType::kCommand) return DecodeStatus::kWrongType;
  m->sequence = h.sequence;
  m->timestamp_us = h.timestamp_us;
  const size_t n = h.num_joints;
  const bool gains = (h.flags & kFlagHasGains) != 0;
  m->position.resize(n);
  m->velocity.resize(n);
  m->effort.resize(n);
  m->kp.resize(gains ? n : 0);
  m->kd.resize(gains ? n : 0);
  Reader r(data.subspan(kHeaderSize));
  bool finite = true;
  for (size_t j = 0; j < n; ++j) {
    finite = r.F32(&m->position[j]) && finite;
    finite = r.F32(&m->velocity[j]) && finite;
    finite = r.F32(&m->effort[j]) && finite;
    if (gains) {
      finite = r.F32(&m->kp[j]) && finite;
      finite = r.F32(&m->kd[j]) && finite;
    }
  }
  return finite ? DecodeStatus::kOk : DecodeStatus::kNonFinite;
}

DecodeStatus DecodeState(std::span<const uint8_t> data, JointStateMessage* m) {
  Header h;
  const DecodeStatus status = DecodeHeader(data, &h);
  if (status != DecodeStatus::kOk) return status;
  if (h.type != JointMessageType::kState) return DecodeStatus::kWrongType;
  m->sequence = h.sequence;
  m->timestamp_us = h.timestamp_us;
  Reader r(data.subspan(kHeaderSize));
  m->ack_sequence = r.U32();
  m->echo_timestamp_us = r.U64();
  m->fault_flags = r.U32();
  return ReadJoints(r, h.num_joints, &m->position, &m->velocity, &m->effort)
             ? DecodeStatus::kOk
             : DecodeStatus::kNonFinite;
}

DecodeStatus DecodeHeartbeat(std::span<const uint8_t> data, JointHeartbeatMessage* m) {
  Header h;
  const DecodeStatus status = DecodeHeader(data, &h);
  if (status != DecodeStatus::kOk) return status;
  if (h.type != JointMessageType::kHeartbeat) return DecodeStatus::kWrongType;
  m->sequence = h.sequence;
  m->timestamp_us = h.timestamp_us;
  m->num_joints = h.num_joints;
  return DecodeStatus::kOk;
}

}  // namespace rehearse::hardware
