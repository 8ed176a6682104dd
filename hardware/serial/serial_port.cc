#include "hardware/serial/serial_port.h"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <utility>

namespace rehearse::hardware {
namespace {

struct BaudEntry {
  int baud;
  speed_t speed;
};

constexpr BaudEntry kBauds[] = {
    {1200, B1200},       {2400, B2400},       {4800, B4800},       {9600, B9600},
    {19200, B19200},     {38400, B38400},     {57600, B57600},     {115200, B115200},
    {230400, B230400},   {460800, B460800},   {500000, B500000},   {576000, B576000},
    {921600, B921600},   {1000000, B1000000}, {1500000, B1500000}, {2000000, B2000000},
    {3000000, B3000000}, {4000000, B4000000},
};

bool ToSpeed(int baud, speed_t* speed) {
  for (const BaudEntry& entry : kBauds) {
    if (entry.baud == baud) {
      *speed = entry.speed;
      return true;
    }
  }
  return false;
}

int RemainingMs(std::chrono::steady_clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
      deadline - std::chrono::steady_clock::now());
  return left.count() < 0 ? 0 : static_cast<int>(left.count());
}

}  // namespace

const char* IoStatusName(IoStatus status) {
  switch (status) {
    case IoStatus::kOk:
      return "ok";
    case IoStatus::kTimeout:
      return "timeout";
    case IoStatus::kDisconnected:
      return "disconnected";
    case IoStatus::kError:
      return "error";
  }
  return "unknown";
}

bool IsSupportedBaud(int baud) {
  speed_t speed;
  return ToSpeed(baud, &speed);
}

std::unique_ptr<SerialPort> SerialPort::Open(const std::string& path, int baud) {
  speed_t speed;
  if (!ToSpeed(baud, &speed)) {
    throw std::runtime_error(path + ": unsupported baud rate " + std::to_string(baud) +
                             " (expected one of 1200 .. 4000000, e.g. 115200)");
  }
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    throw std::runtime_error(path + ": cannot open serial port: " + std::strerror(errno));
  }
  termios tio{};
  if (::tcgetattr(fd, &tio) != 0) {
    const int error = errno;
    ::close(fd);
    throw std::runtime_error(path + ": not a serial port (tcgetattr: " + std::strerror(error) +
                             ")");
  }
  ::cfmakeraw(&tio);
  tio.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | CSTOPB | CRTSCTS);
  tio.c_cflag |= CS8 | CLOCAL | CREAD;
  tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  if (::cfsetispeed(&tio, speed) != 0 || ::cfsetospeed(&tio, speed) != 0 ||
      ::tcsetattr(fd, TCSANOW, &tio) != 0) {
    const int error = errno;
    ::close(fd);
    throw std::runtime_error(path + ": cannot configure 8N1 at " + std::to_string(baud) +
                             " baud: " + std::strerror(error));
  }
  ::tcflush(fd, TCIOFLUSH);
  return std::unique_ptr<SerialPort>(new SerialPort(fd, path, baud));
}

SerialPort::SerialPort(int fd, std::string path, int baud)
    : fd_(fd), path_(std::move(path)), baud_(baud) {}

SerialPort::~SerialPort() {
  if (fd_ >= 0) ::close(fd_);
}

IoStatus SerialPort::Fail(const char* what, int error) {
  last_error_ = path_ + ": " + what + ": " + std::strerror(error);
  // EIO is what a tty returns once its device is gone (a pty whose master closed, an unplugged
  // USB adapter); ENXIO and ENODEV are the same for some drivers.
  if (error == EIO || error == ENXIO || error == ENODEV) {
    disconnected_ = true;
    return IoStatus::kDisconnected;
  }
  return IoStatus::kError;
}

IoResult SerialPort::Read(std::span<uint8_t> out, int timeout_ms) {
  if (disconnected_) return {IoStatus::kDisconnected, 0};
  if (out.empty()) return {IoStatus::kOk, 0};
  pollfd pfd{fd_, POLLIN, 0};
  const int ready = ::poll(&pfd, 1, timeout_ms < 0 ? 0 : timeout_ms);
  if (ready < 0) {
    if (errno == EINTR) return {IoStatus::kTimeout, 0};
    return {Fail("poll", errno), 0};
  }
  if (ready == 0) return {IoStatus::kTimeout, 0};
  // Read what is there even on a hang-up: the last bytes before an unplug still count.
  const ssize_t n = ::read(fd_, out.data(), out.size());
  if (n > 0) return {IoStatus::kOk, static_cast<size_t>(n)};
  if (n < 0 && (errno == EAGAIN || errno == EINTR)) return {IoStatus::kTimeout, 0};
  if (n < 0) return {Fail("read", errno), 0};
  // poll() said readable but read() found nothing: end of file, the device hung up.
  if (pfd.revents & (POLLHUP | POLLERR | POLLNVAL)) {
    last_error_ = path_ + ": device hung up";
    disconnected_ = true;
    return {IoStatus::kDisconnected, 0};
  }
  return {IoStatus::kTimeout, 0};
}

IoStatus SerialPort::Write(std::span<const uint8_t> data, int timeout_ms) {
  if (disconnected_) return IoStatus::kDisconnected;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd_, data.data() + done, data.size() - done);
    if (n > 0) {
      done += static_cast<size_t>(n);
      continue;
    }
    if (n < 0 && errno != EAGAIN && errno != EINTR) return Fail("write", errno);
    const int left = RemainingMs(deadline);
    if (left == 0) return IoStatus::kTimeout;
    pollfd pfd{fd_, POLLOUT, 0};
    const int ready = ::poll(&pfd, 1, left);
    if (ready < 0 && errno != EINTR) return Fail("poll", errno);
    if (ready > 0 && (pfd.revents & (POLLHUP | POLLERR | POLLNVAL))) {
      last_error_ = path_ + ": device hung up";
      disconnected_ = true;
      return IoStatus::kDisconnected;
    }
  }
  return IoStatus::kOk;
}

}  // namespace rehearse::hardware
