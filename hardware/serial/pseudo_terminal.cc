#include "hardware/serial/pseudo_terminal.h"

#include <fcntl.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace rehearse::hardware {
namespace {

[[noreturn]] void Throw(const char* what, int error) {
  throw std::runtime_error(std::string("pseudo-terminal: ") + what + ": " + std::strerror(error));
}

}  // namespace

PseudoTerminal::PseudoTerminal() {
  master_fd_ = ::posix_openpt(O_RDWR | O_NOCTTY);
  if (master_fd_ < 0) Throw("posix_openpt", errno);
  char name[128];
  if (::grantpt(master_fd_) != 0 || ::unlockpt(master_fd_) != 0 ||
      ::ptsname_r(master_fd_, name, sizeof(name)) != 0) {
    const int error = errno;
    ::close(master_fd_);
    Throw("grantpt/unlockpt/ptsname", error);
  }
  slave_path_ = name;
  held_slave_fd_ = ::open(name, O_RDWR | O_NOCTTY | O_CLOEXEC);
  termios tio{};
  if (held_slave_fd_ < 0 || ::tcgetattr(held_slave_fd_, &tio) != 0) {
    const int error = errno;
    CloseMaster();
    Throw("opening the slave side", error);
  }
  // Raw from the start: a cooked pty would echo the device's bytes back to it.
  ::cfmakeraw(&tio);
  if (::tcsetattr(held_slave_fd_, TCSANOW, &tio) != 0) {
    const int error = errno;
    CloseMaster();
    Throw("tcsetattr", error);
  }
  const int flags = ::fcntl(master_fd_, F_GETFL);
  ::fcntl(master_fd_, F_SETFL, flags | O_NONBLOCK);
  ::fcntl(master_fd_, F_SETFD, FD_CLOEXEC);
}

PseudoTerminal::~PseudoTerminal() { CloseMaster(); }

void PseudoTerminal::CloseMaster() {
  if (held_slave_fd_ >= 0) ::close(held_slave_fd_);
  if (master_fd_ >= 0) ::close(master_fd_);
  held_slave_fd_ = -1;
  master_fd_ = -1;
}

}  // namespace rehearse::hardware
