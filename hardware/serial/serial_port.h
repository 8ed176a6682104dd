#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

namespace rehearse::hardware {

/// Outcome of one read or write on a device; the control path returns these, it never throws.
enum class IoStatus {
  kOk,            ///< data moved
  kTimeout,       ///< nothing moved within the timeout
  kDisconnected,  ///< the device went away (hang-up, EIO: a USB adapter unplugged)
  kError,         ///< another system error; see SerialPort::last_error()
};

/// Human-readable name of a status ("ok", "timeout", ...).
const char* IoStatusName(IoStatus status);

/// Result of SerialPort::Read: status and the number of bytes read.
struct IoResult {
  IoStatus status = IoStatus::kOk;
  size_t bytes = 0;
};

/// A termios serial port in raw 8N1 mode without flow control, opened non-blocking; reads and
/// writes wait with poll() up to a timeout. Not thread-safe: one owner.
class SerialPort {
 public:
  /// Default line speed of the face board and the Maestro.
  static constexpr int kDefaultBaud = 115200;

  /// Opens `path` and configures it (raw, 8N1, no flow control, `baud`), then discards what was
  /// queued before. Throws std::runtime_error naming the path and the system's reason, or an
  /// unsupported baud rate.
  static std::unique_ptr<SerialPort> Open(const std::string& path, int baud = kDefaultBaud);

  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;
  ~SerialPort();

  /// Waits up to `timeout_ms` for data, then reads what is available into `out` (at most its
  /// size). kDisconnected once the device has hung up; every call after that returns it too.
  [[nodiscard]] IoResult Read(std::span<uint8_t> out, int timeout_ms);

  /// Writes all of `data`, waiting up to `timeout_ms` in total for room in the driver's queue.
  /// kTimeout leaves part of the data unwritten (the frame is lost; the peer resyncs).
  [[nodiscard]] IoStatus Write(std::span<const uint8_t> data, int timeout_ms);

  /// True once a hang-up or EIO was seen.
  bool disconnected() const { return disconnected_; }
  /// The device path as given to Open().
  const std::string& path() const { return path_; }
  /// The configured line speed.
  int baud() const { return baud_; }
  /// "PATH: what failed: strerror" for the last kError or kDisconnected.
  const std::string& last_error() const { return last_error_; }

 private:
  SerialPort(int fd, std::string path, int baud);
  IoStatus Fail(const char* what, int error);

  int fd_ = -1;
  std::string path_;
  int baud_ = kDefaultBaud;
  bool disconnected_ = false;
  std::string last_error_;
};

/// True when `baud` is one of the termios speeds this port supports (1200 .. 4000000).
bool IsSupportedBaud(int baud);

}  // namespace rehearse::hardware
