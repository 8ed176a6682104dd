// The Maestro as a backend on a pseudo-terminal: the test plays the Maestro on the master side
// (answers Get Errors, reads Set Multiple Targets).
#include "hardware/maestro/maestro_backend.h"

#include <poll.h>
#include <unistd.h>

#include <chrono>
#include <thread>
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

TEST(MaestroBackend, RefusesTablesItCannotDriveAndBadUris) {
  EXPECT_THROW(MaestroBackend("serial:/dev/null", FourServos()), std::invalid_argument);
  EXPECT_THROW(MaestroBackend("maestro:/dev/null", {}), std::invalid_argument);
  try {
    MaestroBackend("maestro:/dev/null", DefaultFaceServos());  // 25 servos
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("at most 24 channels; the servo table has 25 servos"));
  }
}

}  // namespace
}  // namespace rehearse::hardware
