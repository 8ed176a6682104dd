#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace rehearse::hardware {

/// The joint-controller protocol over UDP (hardware/joint_controller/PROTOCOL.md): one message
/// per datagram, little-endian, a 20-byte header, a payload and a CRC-32 trailer.
namespace joint_protocol {

/// First two bytes of every message: 'R', 'J'.
inline constexpr uint8_t kMagic0 = 'R';
inline constexpr uint8_t kMagic1 = 'J';
/// Protocol version this codec speaks.
inline constexpr uint8_t kVersion = 1;
/// Header and trailer sizes (bytes).
inline constexpr size_t kHeaderSize = 20;
inline constexpr size_t kCrcSize = 4;
/// Most joints one message may carry (keeps a state reply under 8 KiB).
inline constexpr uint16_t kMaxJoints = 256;
/// COMMAND flag: per-joint kp and kd follow the targets.
inline constexpr uint16_t kFlagHasGains = 0x0001;

/// Device fault flags in a STATE reply.
inline constexpr uint32_t kFaultHostTimeout = 0x0001;  ///< no host message within its timeout
inline constexpr uint32_t kFaultModel = 0x0002;        ///< the joint model / drive failed
inline constexpr uint32_t kFaultOverTemperature = 0x0004;
inline constexpr uint32_t kFaultEmergencyStop = 0x0008;

}  // namespace joint_protocol

/// Message types (byte 3 of the header).
enum class JointMessageType : uint8_t {
  /// Host → device: per-joint targets. The device answers with a STATE.
  kCommand = 1,
  /// Device → host: measured state, the sequence it answers and fault flags.
  kState = 2,
  /// Host → device: no targets; keeps the device's host watchdog fed and asks for a STATE.
  kHeartbeat = 3,
};

/// Host → device targets. Vectors have one entry per joint; kp and kd are both empty (device
/// gains) or both full. Sent as float32.
struct JointCommandMessage {
  uint32_t sequence = 0;
  /// Sender's monotonic clock (µs).
  uint64_t timestamp_us = 0;
  std::vector<double> position;
  std::vector<double> velocity;
  std::vector<double> effort;
  std::vector<double> kp;
  std::vector<double> kd;
};

/// Host → device keep-alive.
struct JointHeartbeatMessage {
  uint32_t sequence = 0;
  uint64_t timestamp_us = 0;
  uint16_t num_joints = 0;
};

/// Device → host state.
struct JointStateMessage {
  /// The device's own reply counter (+1 per reply): gaps are lost replies, a step back is a
  /// reordered one.
  uint32_t sequence = 0;
  /// Device's monotonic clock (µs).
  uint64_t timestamp_us = 0;
  /// Sequence and timestamp of the host message this answers.
  uint32_t ack_sequence = 0;
  uint64_t echo_timestamp_us = 0;
  /// joint_protocol::kFault* bits.
  uint32_t fault_flags = 0;
  std::vector<double> position;
  std::vector<double> velocity;
  std::vector<double> effort;
};

/// Why a datagram was refused.
enum class [[nodiscard]] DecodeStatus{
    kOk,
    kTooShort,
    kBadMagic,
    kBadVersion,
    kBadType,
    kTooManyJoints,
    /// The size does not match what the header announces.
    kBadLength,
    kBadCrc,
    /// A float is NaN or Inf.
    kNonFinite,
    /// The message is valid but of another type than asked for.
    kWrongType,
};

/// "ok", "too short", ... for messages.
std::string_view DecodeStatusName(DecodeStatus status);

/// CRC-32/ISO-HDLC (the zlib / Ethernet CRC): reflected polynomial 0xEDB88320, initial value
/// 0xFFFFFFFF, final XOR 0xFFFFFFFF. Check value: Crc32("123456789") = 0xCBF43926.
uint32_t Crc32(std::span<const uint8_t> data);

/// Encoded sizes (bytes).
size_t CommandSize(size_t num_joints, bool with_gains);
size_t StateSize(size_t num_joints);
size_t HeartbeatSize();

/// Encoders: replace `out` with the datagram. Return false (out untouched) when the vectors
/// disagree in size or exceed kMaxJoints.
[[nodiscard]] bool EncodeCommand(const JointCommandMessage& message, std::vector<uint8_t>* out);
[[nodiscard]] bool EncodeState(const JointStateMessage& message, std::vector<uint8_t>* out);
[[nodiscard]] bool EncodeHeartbeat(const JointHeartbeatMessage& message, std::vector<uint8_t>* out);

/// Checks magic, version, type, size and CRC of a datagram and returns its type. Never reads
/// outside `data`, whatever it holds.
DecodeStatus PeekMessage(std::span<const uint8_t> data, JointMessageType* type);

/// Decoders: validate (as PeekMessage, plus finite floats) and fill the message.
DecodeStatus DecodeCommand(std::span<const uint8_t> data, JointCommandMessage* message);
DecodeStatus DecodeState(std::span<const uint8_t> data, JointStateMessage* message);
DecodeStatus DecodeHeartbeat(std::span<const uint8_t> data, JointHeartbeatMessage* message);

}  // namespace rehearse::hardware
