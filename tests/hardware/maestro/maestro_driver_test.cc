// The Maestro driver against a pseudo-terminal that reads the bytes back: the exact compact
// protocol a Maestro receives, clamping, and the Get Errors exchange.
#include "hardware/maestro/maestro_driver.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hardware/serial/pseudo_terminal.h"

namespace rehearse::hardware {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

std::vector<uint8_t> ReadMaster(const PseudoTerminal& pty, size_t count) {
  std::vector<uint8_t> got;
  const auto start = std::chrono::steady_clock::now();
  while (got.size() < count && std::chrono::steady_clock::now() - start < std::chrono::seconds(1)) {
    uint8_t buffer[256];
    const ssize_t n = ::read(pty.master_fd(), buffer, sizeof(buffer));
    if (n > 0) got.insert(got.end(), buffer, buffer + n);
  }
  return got;
}

std::vector<FaceServo> ThreeServos() {
  std::vector<FaceServo> servos = DefaultFaceServos();
  servos.resize(3);
  servos[1].direction = -1;
  servos[2].lower = 0.0;
  servos[2].upper = 0.5;
  servos[2].pwm_at_lower_us = 992;
  servos[2].pwm_at_upper_us = 2000;
  return servos;
}

TEST(Maestro, EncodesSetMultipleTargetsInSevenBitHalves) {
  const std::vector<uint16_t> targets = {6000, 4000, 16383};
  EXPECT_THAT(MaestroDriver::EncodeSetMultipleTargets(2, targets),
              ElementsAre(0x9F, 3, 2, 0x70, 0x2E, 0x20, 0x1F, 0x7F, 0x7F));
}

TEST(Maestro, ThePololuProtocolAddressesADeviceNumber) {
  const std::vector<uint16_t> targets = {6000, 4000};
  // 0xAA, device 12, 0x9F without its top bit, then the compact command's data.
  EXPECT_THAT(MaestroDriver::EncodeSetMultipleTargets(0, targets, 12),
              ElementsAre(0xAA, 12, 0x1F, 2, 0, 0x70, 0x2E, 0x20, 0x1F));
}

TEST(Maestro, OneCycleOnTwoBoardsIsOneWriteOfOneCommandPerDevice) {
  PseudoTerminal pty;
  MaestroDriver maestro(
      SerialPort::Open(pty.slave_path()), ThreeServos(),
      {{.device = 12, .first_servo = 0, .count = 2}, {.device = 13, .first_servo = 2, .count = 1}});
  ASSERT_EQ(maestro.SetTargets(std::vector<double>{0.0, 0.785, 0.25}), IoStatus::kOk);
  EXPECT_THAT(ReadMaster(pty, 16),
              ElementsAre(0xAA, 12, 0x1F, 2, 0, 6000 & 0x7F, 6000 >> 7, 4000 & 0x7F, 4000 >> 7,
                          0xAA, 13, 0x1F, 1, 0, 5984 & 0x7F, 5984 >> 7));
  EXPECT_EQ(maestro.commands_sent(), 1u);
  // Boards that skip or repeat servos are refused.
  EXPECT_THROW(MaestroDriver(SerialPort::Open(pty.slave_path()), ThreeServos(),
                             {{.device = 12, .first_servo = 0, .count = 2},
                              {.device = 13, .first_servo = 1, .count = 2}}),
               std::invalid_argument);
  EXPECT_THROW(MaestroDriver(SerialPort::Open(pty.slave_path()), ThreeServos(),
                             {{.device = 12, .first_servo = 0, .count = 2}}),
               std::invalid_argument);
}

TEST(Maestro, StreamsClampedTargetsThatThePtyReadsBack) {
  PseudoTerminal pty;
  MaestroDriver maestro(SerialPort::Open(pty.slave_path()), ThreeServos());
  // Servo 0: neutral → 1500 µs = 6000. Servo 1, mirrored: its upper end → 1000 µs = 4000.
  // Servo 2: 0.25 of [0, 0.5] → 1496 µs = 5984; then a target past the end clamps to 2000 µs.
  ASSERT_EQ(maestro.SetTargets(std::vector<double>{0.0, 0.785, 0.25}), IoStatus::kOk);
  ASSERT_EQ(maestro.SetTargets(std::vector<double>{-3.0, -0.785, 9.0}), IoStatus::kOk);
  EXPECT_THAT(ReadMaster(pty, 18), ElementsAre(0x9F, 3, 0, 6000 & 0x7F, 6000 >> 7, 4000 & 0x7F,
                                               4000 >> 7, 5984 & 0x7F, 5984 >> 7,  //
                                               0x9F, 3, 0, 4000 & 0x7F, 4000 >> 7, 8000 & 0x7F,
                                               8000 >> 7, 8000 & 0x7F, 8000 >> 7));
  EXPECT_EQ(maestro.commands_sent(), 2u);
  EXPECT_EQ(maestro.targets_clamped(), 2u);
}

TEST(Maestro, RefusesWrongCountsAndNanWithoutSending) {
  PseudoTerminal pty;
  MaestroDriver maestro(SerialPort::Open(pty.slave_path()), ThreeServos());
  EXPECT_EQ(maestro.SetTargets(std::vector<double>{0.0, 0.0}), IoStatus::kError);
  EXPECT_THAT(maestro.last_error(), HasSubstr("expected 3 targets, got 2"));
  EXPECT_EQ(maestro.SetTargets(std::vector<double>{0.0, std::nan(""), 0.0}), IoStatus::kError);
  EXPECT_THAT(maestro.last_error(), HasSubstr("servo_01 is NaN"));
  EXPECT_EQ(maestro.commands_sent(), 0u);
  uint8_t byte;
  EXPECT_EQ(::read(pty.master_fd(), &byte, 1), -1);  // nothing on the wire
}

TEST(Maestro, GetErrorsAsksAndReadsTheTwoByteAnswer) {
  PseudoTerminal pty;
  MaestroDriver maestro(SerialPort::Open(pty.slave_path()), ThreeServos());
  std::thread device([&] {
    const std::vector<uint8_t> request = ReadMaster(pty, 1);
    if (request.size() == 1 && request[0] == 0xA1) {
      const uint8_t reply[2] = {0x10, 0x01};  // serial timeout + script error bits
      (void)::write(pty.master_fd(), reply, 2);
    }
  });
  uint16_t errors = 0;
  EXPECT_EQ(maestro.GetErrors(&errors, 500), IoStatus::kOk);
  device.join();
  EXPECT_EQ(errors, 0x0110);
  EXPECT_EQ(maestro.GetErrors(&errors, 30), IoStatus::kTimeout);  // nobody answers now
}

TEST(Maestro, RefusesTablesItCannotDriveAndBadUris) {
  PseudoTerminal pty;
  EXPECT_THROW(MaestroDriver(SerialPort::Open(pty.slave_path()), DefaultFaceServos()),
               std::invalid_argument);  // 25 servos, 24 channels
  try {
    (void)MaestroDriver::Open("serial:" + pty.slave_path(), ThreeServos());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("expected maestro:PATH[?baud=N][&devices=...][&channels=...], "
                                    "found scheme 'serial'"));
  }
  auto maestro = MaestroDriver::Open("maestro:" + pty.slave_path() + "?baud=57600", ThreeServos());
  EXPECT_EQ(maestro->port().baud(), 57600);
}

}  // namespace
}  // namespace rehearse::hardware
