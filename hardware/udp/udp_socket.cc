#include "hardware/udp/udp_socket.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <stdexcept>
#include <utility>

namespace rehearse::hardware {

UdpEndpoint ParseHostPort(const std::string& text, const std::string& what) {
  const size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) {
    throw std::invalid_argument(what + ": expected HOST:PORT (e.g. 127.0.0.1:9000), found '" +
                                text + "'");
  }
  const std::string port_text = text.substr(colon + 1);
  unsigned port = 0;
  const auto [end, ec] =
      std::from_chars(port_text.data(), port_text.data() + port_text.size(), port);
  if (ec != std::errc() || end != port_text.data() + port_text.size() || port > 65535) {
    throw std::invalid_argument(what + ": expected a port 0-65535 after ':', found '" + port_text +
                                "'");
  }
  return {text.substr(0, colon), static_cast<uint16_t>(port)};
}

UdpEndpoint ParseUdpUrl(const std::string& url) {
  constexpr std::string_view kScheme = "udp://";
  if (url.rfind(kScheme, 0) != 0) {
    throw std::invalid_argument("backend '" + url + "': expected udp://HOST:PORT");
  }
  UdpEndpoint endpoint = ParseHostPort(url.substr(kScheme.size()), "backend '" + url + "'");
  if (endpoint.port == 0) {
    throw std::invalid_argument("backend '" + url + "': port 0 is not a device port");
  }
  return endpoint;
}

bool ResolveEndpoint(const UdpEndpoint& endpoint, sockaddr_in* address, std::string* error) {
  std::memset(address, 0, sizeof(*address));
  address->sin_family = AF_INET;
  address->sin_port = htons(endpoint.port);
  if (::inet_pton(AF_INET, endpoint.host.c_str(), &address->sin_addr) == 1) return true;
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* result = nullptr;
  const int rc = ::getaddrinfo(endpoint.host.c_str(), nullptr, &hints, &result);
  if (rc != 0 || result == nullptr) {
    *error = "cannot resolve host '" + endpoint.host + "': " + ::gai_strerror(rc);
    return false;
  }
  address->sin_addr = reinterpret_cast<sockaddr_in*>(result->ai_addr)->sin_addr;
  ::freeaddrinfo(result);
  return true;
}

UdpSocket::~UdpSocket() { Close(); }

UdpSocket::UdpSocket(UdpSocket&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}

UdpSocket& UdpSocket::operator=(UdpSocket&& other) noexcept {
  if (this != &other) {
    Close();
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

bool UdpSocket::Open(const UdpEndpoint& local, std::string* error) {
  Close();
  sockaddr_in address{};
  if (!ResolveEndpoint(local, &address, error)) return false;
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    *error = std::string("socket: ") + std::strerror(errno);
    return false;
  }
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) {
    *error = "cannot bind " + local.host + ":" + std::to_string(local.port) + ": " +
             std::strerror(errno);
    Close();
    return false;
  }
  return true;
}

bool UdpSocket::Connect(const UdpEndpoint& peer, std::string* error) {
  sockaddr_in address{};
  if (!ResolveEndpoint(peer, &address, error)) return false;
  if (::connect(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) {
    *error = "cannot connect to " + peer.host + ":" + std::to_string(peer.port) + ": " +
             std::strerror(errno);
    return false;
  }
  return true;
}

void UdpSocket::Close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

uint16_t UdpSocket::local_port() const {
  sockaddr_in address{};
  socklen_t length = sizeof(address);
  if (fd_ < 0 || ::getsockname(fd_, reinterpret_cast<sockaddr*>(&address), &length) != 0) return 0;
  return ntohs(address.sin_port);
}

int UdpSocket::Send(std::span<const uint8_t> data) {
  const ssize_t n = ::send(fd_, data.data(), data.size(), 0);
  return n == static_cast<ssize_t>(data.size()) ? 0 : (n < 0 ? errno : EMSGSIZE);
}

int UdpSocket::SendTo(std::span<const uint8_t> data, const sockaddr_in& to) {
  const ssize_t n = ::sendto(fd_, data.data(), data.size(), 0,
                             reinterpret_cast<const sockaddr*>(&to), sizeof(to));
  return n == static_cast<ssize_t>(data.size()) ? 0 : (n < 0 ? errno : EMSGSIZE);
}

long UdpSocket::Receive(std::span<uint8_t> buffer, sockaddr_in* from, int* error_number) {
  sockaddr_in sender{};
  socklen_t length = sizeof(sender);
  const ssize_t n = ::recvfrom(fd_, buffer.data(), buffer.size(), MSG_TRUNC,
                               reinterpret_cast<sockaddr*>(&sender), &length);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK) return -1;
    if (error_number != nullptr) *error_number = errno;
    return -2;
  }
  if (from != nullptr) *from = sender;
  // A datagram larger than the buffer reports its full size (MSG_TRUNC): the caller sees a size
  // that no message of ours has and refuses it.
  return static_cast<long>(n);
}

bool UdpSocket::WaitReadable(int timeout_ms) {
  pollfd p{fd_, POLLIN, 0};
  return ::poll(&p, 1, timeout_ms) > 0 && (p.revents & POLLIN) != 0;
}

}  // namespace rehearse::hardware
