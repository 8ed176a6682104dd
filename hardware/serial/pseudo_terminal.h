#pragma once

#include <string>

namespace rehearse::hardware {

/// A pseudo-terminal pair (posix_openpt, grantpt, unlockpt, ptsname) in raw mode: the device
/// side (master) belongs to whoever plays the device, the slave path is what a host opens as
/// its serial port. The slave is also held open here, so the master does not read EIO before a
/// host opens it or between two hosts; a host still sees a hang-up when the master closes.
class PseudoTerminal {
 public:
  /// Creates the pair. Throws std::runtime_error with the failing call and the reason.
  PseudoTerminal();
  PseudoTerminal(const PseudoTerminal&) = delete;
  PseudoTerminal& operator=(const PseudoTerminal&) = delete;
  /// Closes both sides.
  ~PseudoTerminal();

  /// The device side; -1 after CloseMaster().
  int master_fd() const { return master_fd_; }
  /// The path a host opens, e.g. /dev/pts/7.
  const std::string& slave_path() const { return slave_path_; }
  /// Closes the device side (and the slave held here): a host reading the slave sees a hang-up,
  /// as when a USB serial adapter is pulled.
  void CloseMaster();
  /// False after CloseMaster().
  bool is_open() const { return master_fd_ >= 0; }

 private:
  int master_fd_ = -1;
  int held_slave_fd_ = -1;
  std::string slave_path_;
};

}  // namespace rehearse::hardware
