#pragma once

#include <netinet/in.h>

#include <cstdint>
#include <span>
#include <string>

namespace rehearse::hardware {

/// An IPv4 host and UDP port.
struct UdpEndpoint {
  std::string host;
  uint16_t port = 0;
};

/// Parses "HOST:PORT" (PORT 0–65535; HOST a dotted IPv4 address or a name such as
/// `localhost`). Throws std::invalid_argument naming `what` (e.g. "--listen") and saying what
/// was expected and found.
UdpEndpoint ParseHostPort(const std::string& text, const std::string& what);

/// Parses "udp://HOST:PORT" (PORT 1–65535). Throws std::invalid_argument as ParseHostPort.
UdpEndpoint ParseUdpUrl(const std::string& url);

/// Resolves an endpoint to an IPv4 socket address; false (with `error`) when the host does not
/// resolve.
[[nodiscard]] bool ResolveEndpoint(const UdpEndpoint& endpoint, sockaddr_in* address,
                                   std::string* error);

/// A non-blocking IPv4 UDP socket (owns its descriptor; movable, not copyable).
class UdpSocket {
 public:
  UdpSocket() = default;
  ~UdpSocket();
  UdpSocket(UdpSocket&& other) noexcept;
  UdpSocket& operator=(UdpSocket&& other) noexcept;
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  /// Opens the socket bound to `local` (port 0: an ephemeral port). False with `error` on
  /// failure.
  [[nodiscard]] bool Open(const UdpEndpoint& local, std::string* error);
  /// Sets the default peer (Send() goes there; datagrams from other addresses are dropped by
  /// the kernel; an unreachable peer shows as ECONNREFUSED on later calls).
  [[nodiscard]] bool Connect(const UdpEndpoint& peer, std::string* error);
  void Close();
  bool is_open() const { return fd_ >= 0; }
  /// The bound port (after Open).
  uint16_t local_port() const;

  /// Sends one datagram to the connected peer / to `to`. Returns the errno on failure, 0 on
  /// success.
  int Send(std::span<const uint8_t> data);
  int SendTo(std::span<const uint8_t> data, const sockaddr_in& to);
  /// Receives one datagram into `buffer` without blocking. Returns its size, -1 when none is
  /// waiting, or -2 on an error (errno in *error_number). `from` gets the sender when given.
  long Receive(std::span<uint8_t> buffer, sockaddr_in* from = nullptr, int* error_number = nullptr);
  /// Waits until a datagram is waiting or `timeout_ms` passes; true when one is waiting.
  bool WaitReadable(int timeout_ms);

 private:
  int fd_ = -1;
};

}  // namespace rehearse::hardware
