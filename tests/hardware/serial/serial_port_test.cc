// The termios port on real pseudo-terminals: raw bytes both ways, timeouts, hang-up detection,
// and the errors a user sees for a bad path or baud.
#include "hardware/serial/serial_port.h"

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hardware/serial/pseudo_terminal.h"

namespace rehearse::hardware {
namespace {

using ::testing::HasSubstr;
using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

std::string OpenError(const std::string& path, int baud = 115200) {
  try {
    (void)SerialPort::Open(path, baud);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(SerialPort, RefusesAMissingPathANonTerminalAndAnUnsupportedBaud) {
  EXPECT_THAT(OpenError("/nonexistent/ttyUSB9"),
              HasSubstr("/nonexistent/ttyUSB9: cannot open serial port: No such file"));
  const std::string file =
      (std::filesystem::path(::testing::TempDir()) / "serial_port_test_not_a_tty").string();
  std::ofstream(file) << "x";
  EXPECT_THAT(OpenError(file), HasSubstr(file + ": not a serial port"));
  PseudoTerminal pty;
  EXPECT_THAT(OpenError(pty.slave_path(), 12345), HasSubstr("unsupported baud rate 12345"));
  EXPECT_TRUE(OpenError(pty.slave_path(), 921600).empty());
  EXPECT_FALSE(IsSupportedBaud(0));
  EXPECT_TRUE(IsSupportedBaud(115200));
}

TEST(SerialPort, MovesRawBytesBothWaysWithoutTranslation) {
  PseudoTerminal pty;
  auto port = SerialPort::Open(pty.slave_path());
  EXPECT_EQ(port->baud(), 115200);
  // Every byte value, including CR, LF, XON/XOFF, ^C and 0xFF, arrives unchanged.
  std::vector<uint8_t> all(256);
  for (int i = 0; i < 256; ++i) all[static_cast<size_t>(i)] = static_cast<uint8_t>(i);
  ASSERT_EQ(port->Write(all, 100), IoStatus::kOk);
  std::vector<uint8_t> got;
  const auto start = Clock::now();
  while (got.size() < all.size() && MsSince(start) < 1000) {
    uint8_t buffer[512];
    const ssize_t n = ::read(pty.master_fd(), buffer, sizeof(buffer));
    if (n > 0) got.insert(got.end(), buffer, buffer + n);
  }
  EXPECT_EQ(got, all);
  ASSERT_EQ(::write(pty.master_fd(), all.data(), all.size()), 256);
  got.clear();
  while (got.size() < all.size() && MsSince(start) < 2000) {
    uint8_t buffer[512];
    const IoResult r = port->Read(buffer, 50);
    ASSERT_NE(r.status, IoStatus::kDisconnected);
    got.insert(got.end(), buffer, buffer + r.bytes);
  }
  EXPECT_EQ(got, all);
}

TEST(SerialPort, ReadTimesOutWhenNothingComes) {
  PseudoTerminal pty;
  auto port = SerialPort::Open(pty.slave_path());
  uint8_t buffer[16];
  const auto start = Clock::now();
  const IoResult r = port->Read(buffer, 30);
  const double ms = MsSince(start);
  EXPECT_EQ(r.status, IoStatus::kTimeout);
  EXPECT_EQ(r.bytes, 0u);
  EXPECT_GE(ms, 25.0);
  EXPECT_LT(ms, 200.0);
}

TEST(SerialPort, DetectsAHangUpWithin100MsAndNamesThePath) {
  PseudoTerminal pty;
  auto port = SerialPort::Open(pty.slave_path());
  Clock::time_point closed;
  std::thread unplug([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    closed = Clock::now();
    pty.CloseMaster();
  });
  IoStatus status = IoStatus::kOk;
  const auto start = Clock::now();
  while (status != IoStatus::kDisconnected && MsSince(start) < 2000) {
    uint8_t buffer[16];
    status = port->Read(buffer, 20).status;
  }
  const auto detected = Clock::now();
  unplug.join();
  ASSERT_EQ(status, IoStatus::kDisconnected);
  const double latency_ms = std::chrono::duration<double, std::milli>(detected - closed).count();
  EXPECT_LT(latency_ms, 100.0);
  EXPECT_TRUE(port->disconnected());
  EXPECT_THAT(port->last_error(), HasSubstr(pty.slave_path()));
  const uint8_t byte = 0;
  EXPECT_EQ(port->Write({&byte, 1}, 10), IoStatus::kDisconnected);
}

TEST(SerialPort, WriteTimesOutWhenThePeerDoesNotRead) {
  PseudoTerminal pty;
  auto port = SerialPort::Open(pty.slave_path());
  const std::vector<uint8_t> chunk(4096, 0x55);
  IoStatus status = IoStatus::kOk;
  const auto start = Clock::now();
  // The pty buffers some tens of kilobytes; then the writer must give up after its timeout.
  for (int i = 0; i < 1000 && status == IoStatus::kOk; ++i) status = port->Write(chunk, 20);
  EXPECT_EQ(status, IoStatus::kTimeout);
  EXPECT_LT(MsSince(start), 2000.0);
}

}  // namespace
}  // namespace rehearse::hardware
