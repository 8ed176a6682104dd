// The Maestro as a backend on a pseudo-terminal: the test plays the Maestro on the master side
// (answers Get Errors, reads Set Multiple Targets).
#include "hardware/maestro/maestro_backend.h"

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <thread>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/backend/governor.h"
#include "hardware/serial/pseudo_terminal.h"

namespace rehearse::hardware {
namespace {

using ::testing::HasSubstr;

std::vector<FaceServo> FourServos() {
  std::vector<FaceServo> servos = DefaultFaceServos();
  servos.resize(4);
  servos[2].neutral = 0.2;
  return servos;
}

// Answers one Get Errors (0xA1) with `errors`, then collects what else comes for `ms`.
std::vector<uint8_t> PlayMaestro(const PseudoTerminal& pty, uint16_t errors, int ms) {
  std::vector<uint8_t> got;
  bool answered = false;
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
  while (std::chrono::steady_clock::now() < end) {
    pollfd pfd{pty.master_fd(), POLLIN, 0};
    if (::poll(&pfd, 1, 5) <= 0) continue;
    uint8_t buffer[256];
    const ssize_t n = ::read(pty.master_fd(), buffer, sizeof(buffer));
    if (n <= 0) continue;
    for (ssize_t i = 0; i < n; ++i) {
      if (!answered && buffer[i] == 0xA1) {
        const uint8_t reply[2] = {static_cast<uint8_t>(errors & 0xFF),
                                  static_cast<uint8_t>(errors >> 8)};
        (void)::write(pty.master_fd(), reply, 2);
        answered = true;
      } else {
        got.push_back(buffer[i]);
      }
    }
  }
  return got;
}

// Maestros daisy-chained on one line, played on the pty's master side: it reads the compact
// protocol (as the board in USB mode, device -1) and the Pololu protocol (0xAA, device number,
// command without its top bit), acts on the commands of its own device numbers only, and
// answers their Get Errors with 0.
class MaestroChain {
 public:
  MaestroChain(const PseudoTerminal& pty, std::vector<int> devices)
      : pty_(pty), devices_(std::move(devices)) {}

  // Serves the line for `ms`.
  void Serve(int ms) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
    while (std::chrono::steady_clock::now() < end) {
      pollfd pfd{pty_.master_fd(), POLLIN, 0};
      if (::poll(&pfd, 1, 5) <= 0) continue;
      uint8_t buffer[256];
      const ssize_t n = ::read(pty_.master_fd(), buffer, sizeof(buffer));
      for (ssize_t i = 0; i < n; ++i) Push(buffer[i]);
    }
  }

  // Set Multiple Targets each device acted on, and its channels' last targets (0.25 µs).
  std::map<int, int> commands;
  std::map<int, std::map<int, uint16_t>> targets;
  int bytes_not_understood = 0;

 private:
  void Push(uint8_t byte) {
    pending_.push_back(byte);
    // A command: [0xAA device] opcode data...; the compact opcode has its top bit set.
    size_t at = 0;
    int device = -1;
    if (pending_[0] == 0xAA) {
      if (pending_.size() < 3) return;
      device = pending_[1];
      at = 2;
    }
    const uint8_t opcode = static_cast<uint8_t>(pending_[at] | 0x80);
    if (opcode == 0xA1) {
      if (Mine(device)) {
        const uint8_t reply[2] = {0, 0};
        (void)::write(pty_.master_fd(), reply, 2);
      }
      pending_.clear();
      return;
    }
    if (opcode != 0x9F) {
      ++bytes_not_understood;
      pending_.clear();
      return;
    }
    if (pending_.size() < at + 3) return;
    const size_t count = pending_[at + 1];
    const size_t first = pending_[at + 2];
    if (pending_.size() < at + 3 + 2 * count) return;
    if (Mine(device)) {
      ++commands[device];
      for (size_t c = 0; c < count; ++c) {
        targets[device][static_cast<int>(first + c)] =
            static_cast<uint16_t>(pending_[at + 3 + 2 * c] | (pending_[at + 4 + 2 * c] << 7));
      }
    }
    pending_.clear();
  }
  bool Mine(int device) const {
    return std::find(devices_.begin(), devices_.end(), device) != devices_.end();
  }

  const PseudoTerminal& pty_;
  std::vector<int> devices_;
  std::vector<uint8_t> pending_;
};

core::JointLimits Limits(const std::vector<FaceServo>& servos) {
  core::JointLimits limits;
  const auto n = static_cast<Eigen::Index>(servos.size());
  limits.lower.resize(n);
  limits.upper.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    limits.lower[i] = servos[static_cast<size_t>(i)].lower;
    limits.upper[i] = servos[static_cast<size_t>(i)].upper;
  }
  limits.velocity = Eigen::VectorXd::Constant(n, 2.0);
  limits.acceleration = Eigen::VectorXd::Constant(n, 50.0);
  limits.effort = Eigen::VectorXd::Constant(n, 1.0);
  return limits;
}

TEST(MaestroBackend, LatchesNeutralAndStreamsGovernedTargets) {
  PseudoTerminal pty;
  const std::vector<FaceServo> servos = FourServos();
  MaestroBackend backend("maestro:" + pty.slave_path(), servos);
  core::GovernorOptions options;
  options.period_s = 0.01;
  options.position_margin = 0.01;
  core::Governor governor(backend, Limits(servos), options);
  ASSERT_EQ(governor.Admit(true, false), core::BackendStatus::kOk);
  std::vector<uint8_t> wire;
  std::thread device([&] { wire = PlayMaestro(pty, 0, 400); });
  ASSERT_EQ(governor.Start(0.0), core::BackendStatus::kOk) << governor.last_error();
  // The Maestro cannot report: the latched pose is the servos' neutral.
  EXPECT_DOUBLE_EQ(backend.latched_positions()[2], 0.2);
  Eigen::VectorXd target = Eigen::VectorXd::Constant(4, 0.5);
  for (int k = 1; k <= 20; ++k) {
    ASSERT_EQ(governor.Cycle(0.01 * k, target), core::BackendStatus::kOk) << backend.last_error();
  }
  device.join();
  EXPECT_EQ(backend.driver()->commands_sent(), 20u);
  // 20 Set Multiple Targets of 4 channels, the last one the last governed command.
  ASSERT_EQ(wire.size(), 20u * (3 + 2 * 4));
  const size_t last = wire.size() - 11;
  EXPECT_EQ(wire[last], 0x9F);
  EXPECT_EQ(wire[last + 1], 4);
  for (size_t i = 0; i < 4; ++i) {
    const uint16_t quarter_us =
        static_cast<uint16_t>(wire[last + 3 + 2 * i] | (wire[last + 4 + 2 * i] << 7));
    EXPECT_EQ(quarter_us,
              MaestroDriver::QuarterMicros(
                  servos[i], governor.last_command().position()[static_cast<Eigen::Index>(i)]));
  }
  // Read reports the last command (the Maestro's own "position").
  // Read reports the last command sent before it (the Maestro's own "position").
  core::JointState state;
  ASSERT_EQ(backend.Read(0.5, 0.01, &state), core::BackendStatus::kOk);
  EXPECT_TRUE(state.fresh);
  EXPECT_EQ(state.position, governor.last_command().position());
  // Unplugged: a device fault, and the governor stops.
  pty.CloseMaster();
  int k = 21;
  while (!governor.stopping_or_stopped() && k < 40) (void)governor.Cycle(0.01 * k++, target);
  EXPECT_EQ(governor.stop_cause(), core::StopCause::kDeviceFault);
  EXPECT_LE(k, 24);
  EXPECT_THAT(backend.last_error(), HasSubstr("hung up"));
  (void)governor.Finish();
}

TEST(MaestroBackend, ConfigureFailsWithoutAMaestroOrWithItsErrorsSet) {
  {
    PseudoTerminal pty;  // nobody answers Get Errors
    MaestroBackend backend("maestro:" + pty.slave_path(), FourServos(), 50);
    EXPECT_EQ(backend.Configure(), core::BackendStatus::kTimeout);
    EXPECT_THAT(backend.last_error(), HasSubstr("no answer to Get Errors"));
  }
  {
    PseudoTerminal pty;
    MaestroBackend backend("maestro:" + pty.slave_path(), FourServos());
    std::thread device([&] { (void)PlayMaestro(pty, 0x0010, 200); });
    EXPECT_EQ(backend.Configure(), core::BackendStatus::kDeviceFault);
    device.join();
    EXPECT_THAT(backend.last_error(), HasSubstr("errors 0x0010"));
  }
  MaestroBackend missing("maestro:/nonexistent/ttyACM0", FourServos());
  EXPECT_EQ(missing.Configure(), core::BackendStatus::kIoError);
  EXPECT_THAT(missing.last_error(), HasSubstr("/nonexistent/ttyACM0"));
}

TEST(MaestroBackend, TwentyFiveServosOnTwoDaisyChainedMaestrosByDeviceNumber) {
  PseudoTerminal pty;
  const std::vector<FaceServo> servos = DefaultFaceServos();  // 25
  MaestroBackend backend("maestro:" + pty.slave_path() + "?devices=12,13", servos);
  core::GovernorOptions options;
  options.period_s = 0.01;
  options.position_margin = 0.01;
  core::Governor governor(backend, Limits(servos), options);
  ASSERT_EQ(governor.Admit(true, false), core::BackendStatus::kOk);
  MaestroChain chain(pty, {12, 13});
  std::thread device([&] { chain.Serve(500); });
  ASSERT_EQ(governor.Start(0.0), core::BackendStatus::kOk) << governor.last_error();
  Eigen::VectorXd target(25);
  for (Eigen::Index i = 0; i < 25; ++i) target[i] = 0.02 * static_cast<double>(i) - 0.25;
  for (int k = 1; k <= 20; ++k) {
    ASSERT_EQ(governor.Cycle(0.01 * k, target), core::BackendStatus::kOk) << backend.last_error();
  }
  device.join();
  EXPECT_EQ(backend.driver()->commands_sent(), 20u);
  EXPECT_EQ(chain.bytes_not_understood, 0);
  // One Set Multiple Targets per board and cycle: servos 0..12 on device 12's channels 0..12,
  // servos 13..24 on device 13's channels 0..11, each the last governed command.
  EXPECT_EQ(chain.commands[12], 20);
  EXPECT_EQ(chain.commands[13], 20);
  ASSERT_EQ(chain.targets[12].size(), 13u);
  ASSERT_EQ(chain.targets[13].size(), 12u);
  const Eigen::VectorXd& sent = governor.last_command().position();
  for (size_t i = 0; i < 25; ++i) {
    const int dev = i < 13 ? 12 : 13;
    const int channel = static_cast<int>(i < 13 ? i : i - 13);
    EXPECT_EQ(chain.targets[dev][channel],
              MaestroDriver::QuarterMicros(servos[i], sent[static_cast<Eigen::Index>(i)]))
        << "servo " << i;
  }
  (void)governor.Finish();
}

TEST(MaestroBackend, AMissingDeviceNumberFailsConfigureNamingIt) {
  PseudoTerminal pty;
  MaestroBackend backend("maestro:" + pty.slave_path() + "?devices=12,13&channels=24,1",
                         DefaultFaceServos(), 100);
  MaestroChain chain(pty, {12});  // device 13 is not on the line
  std::thread device([&] { chain.Serve(400); });
  EXPECT_EQ(backend.Configure(), core::BackendStatus::kTimeout);
  device.join();
  EXPECT_THAT(backend.last_error(), HasSubstr("no answer to Get Errors from device 13"));
  // The single-board default stays the compact protocol: Get Errors is 0xA1 alone.
  PseudoTerminal single;
  MaestroBackend four("maestro:" + single.slave_path(), FourServos());
  MaestroChain usb(single, {-1});
  std::thread board([&] { usb.Serve(300); });
  EXPECT_EQ(four.Configure(), core::BackendStatus::kOk) << four.last_error();
  board.join();
  EXPECT_EQ(usb.bytes_not_understood, 0);
}

TEST(MaestroBackend, RefusesTablesItCannotDriveAndBadUris) {
  EXPECT_THROW(MaestroBackend("serial:/dev/null", FourServos()), std::invalid_argument);
  EXPECT_THROW(MaestroBackend("maestro:/dev/null", {}), std::invalid_argument);
  try {
    MaestroBackend("maestro:/dev/null", DefaultFaceServos());  // 25 servos
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("at most 24 channels; the servo table has 25 servos"));
  }
  EXPECT_THROW(MaestroBackend("maestro:/dev/null?devices=12,13&channels=20,4", DefaultFaceServos()),
               std::invalid_argument);
}

}  // namespace
}  // namespace rehearse::hardware
