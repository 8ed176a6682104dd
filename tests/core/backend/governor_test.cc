#include "core/backend/governor.h"

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "core/backend/player.h"
#include "tests/core/backend/recording_backend.h"

namespace rehearse::core {
namespace {

using testing::RecordingBackend;
using testing::UniformLimits;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Checks every command the backend accepted against the band, speed and acceleration limits.
// Returns the number of commands checked; fails the test at the first breach.
size_t ExpectAllCommandsWithinLimits(const RecordingBackend& backend, const Governor& governor,
                                     const std::string& label) {
  const double dt = governor.options().period_s;
  const Eigen::VectorXd vmax = governor.limits().velocity * governor.options().velocity_scale;
  const Eigen::VectorXd amax =
      governor.limits().acceleration * governor.options().acceleration_scale;
  Eigen::VectorXd p_prev =
      backend.latched_positions().cwiseMax(governor.band_lower()).cwiseMin(governor.band_upper());
  Eigen::VectorXd v_prev = Eigen::VectorXd::Zero(p_prev.size());
  for (size_t c = 0; c < backend.positions.size(); ++c) {
    const Eigen::VectorXd& p = backend.positions[c];
    for (Eigen::Index j = 0; j < p.size(); ++j) {
      const double v = (p[j] - p_prev[j]) / dt;
      const double a = (v - v_prev[j]) / dt;
      const bool ok = std::isfinite(p[j]) && p[j] >= governor.band_lower()[j] &&
                      p[j] <= governor.band_upper()[j] &&
                      std::abs(v) <= vmax[j] * (1 + 1e-9) + 1e-9 &&
                      std::abs(a) <= amax[j] * (1 + 1e-6) + 1e-6 &&
                      std::abs(backend.velocities[c][j] - v) <= 1e-9 * (1 + std::abs(v));
      if (!ok) {
        ADD_FAILURE() << label << ": command " << c << " joint " << j << " p=" << p[j] << " band ["
                      << governor.band_lower()[j] << ", " << governor.band_upper()[j] << "] v=" << v
                      << " (max " << vmax[j] << ") a=" << a << " (max " << amax[j] << ")";
        return c;
      }
      v_prev[j] = v;
    }
    p_prev = p;
  }
  return backend.positions.size();
}

// A hostile target: NaN, Inf, huge values, jumps, or the wrong size.
Eigen::VectorXd HostileTarget(std::mt19937_64& rng, int n, const Eigen::VectorXd& smooth) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::VectorXd target = smooth;
  const double pick = u(rng);
  if (pick < 0.03)
    return Eigen::VectorXd::Constant(std::uniform_int_distribution<int>(0, 2 * n)(rng), 0.5);
  for (int j = 0; j < n; ++j) {
    const double r = u(rng);
    if (r < 0.02)
      target[j] = kNaN;
    else if (r < 0.04)
      target[j] = (u(rng) < 0.5 ? -1 : 1) * kInf;
    else if (r < 0.06)
      target[j] = (u(rng) < 0.5 ? -1 : 1) * 1e300;
    else if (r < 0.10)
      target[j] = 100.0 * (u(rng) - 0.5);
    else if (r < 0.11)
      target[j] = std::numeric_limits<double>::denorm_min();
  }
  return target;
}

struct Scenario {
  int n;
  double rate_hz;
  bool hostile;
  bool hostile_time;
};

void RunRandomScenario(uint64_t seed, const Scenario& s) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  JointLimits limits;
  limits.lower.resize(s.n);
  limits.upper.resize(s.n);
  limits.velocity.resize(s.n);
  limits.acceleration.resize(s.n);
  limits.effort = Eigen::VectorXd::Constant(s.n, 5.0);
  Eigen::VectorXd start(s.n);
  for (int j = 0; j < s.n; ++j) {
    const double centre = 4.0 * (u(rng) - 0.5);
    const double half = 0.01 + 2.0 * u(rng);  // some ranges narrower than twice the margin
    limits.lower[j] = centre - half;
    limits.upper[j] = centre + half;
    if (u(rng) < 0.05) {
      limits.lower[j] = -kInf;
      limits.upper[j] = kInf;
    }
    limits.velocity[j] = 0.1 + 10.0 * u(rng);
    limits.acceleration[j] = 1.0 + 300.0 * u(rng);
    const double lo = std::isfinite(limits.lower[j]) ? limits.lower[j] : -3.0;
    const double hi = std::isfinite(limits.upper[j]) ? limits.upper[j] : 3.0;
    start[j] = lo + (hi - lo) * u(rng);
  }
  RecordingBackend backend(s.n, start);
  GovernorOptions options;
  options.period_s = 1.0 / s.rate_hz;
  options.position_margin = 0.02;
  options.velocity_scale = 0.5 + 0.5 * u(rng);
  options.watchdog_timeout_s = 1e9;
  Governor governor(backend, limits, options);
  ASSERT_EQ(governor.Admit(true, false), BackendStatus::kOk);
  ASSERT_EQ(governor.Start(0.0), BackendStatus::kOk);

  // A random smooth-ish trajectory: sums of sines with random amplitudes, often far beyond the
  // limits, plus random steps.
  Eigen::VectorXd amplitude(s.n), frequency(s.n), phase(s.n), offset(s.n);
  for (int j = 0; j < s.n; ++j) {
    amplitude[j] = 5.0 * u(rng);
    frequency[j] = 0.1 + 8.0 * u(rng);
    phase[j] = 6.28 * u(rng);
    offset[j] = 4.0 * (u(rng) - 0.5);
  }
  const int cycles = static_cast<int>(2.0 * s.rate_hz);
  double time = 0.0;
  for (int c = 1; c <= cycles; ++c) {
    time += options.period_s * (s.hostile_time ? 3.0 * u(rng) - 0.5 : 1.0);
    if (s.hostile_time && u(rng) < 0.01) time = kNaN;
    Eigen::VectorXd target(s.n);
    const double t = c * options.period_s;
    for (int j = 0; j < s.n; ++j) {
      target[j] = offset[j] + amplitude[j] * std::sin(frequency[j] * t + phase[j]);
      if (u(rng) < 0.002) offset[j] += 10.0 * (u(rng) - 0.5);
    }
    if (s.hostile) target = HostileTarget(rng, s.n, target);
    if (u(rng) < 0.001) governor.RequestStop();
    (void)governor.Cycle(time, target);
    if (std::isnan(time)) time = c * options.period_s;
  }
  const size_t checked =
      ExpectAllCommandsWithinLimits(backend, governor, "seed " + std::to_string(seed));
  EXPECT_EQ(checked, static_cast<size_t>(cycles));
}

TEST(GovernorPropertyTest, RandomTrajectoriesNeverLeaveTheLimits) {
  for (uint64_t seed = 1; seed <= 60; ++seed) {
    RunRandomScenario(seed,
                      {static_cast<int>(1 + seed % 12), seed % 2 ? 500.0 : 100.0, false, false});
  }
}

TEST(GovernorPropertyTest, HostileTrajectoriesNeverLeaveTheLimits) {
  for (uint64_t seed = 100; seed <= 160; ++seed) {
    RunRandomScenario(seed, {static_cast<int>(1 + seed % 12), 500.0, true, seed % 3 == 0});
  }
}

TEST(GovernorPropertyTest, FiftyEightJointsHostile) {
  for (uint64_t seed = 1000; seed < 1005; ++seed) RunRandomScenario(seed, {58, 500.0, true, true});
}

class GovernorTest : public ::testing::Test {
 protected:
  static constexpr int kN = 3;
  GovernorTest()
      : backend_(kN, Eigen::Vector3d(0.1, -0.2, 0.0)),
        governor_(backend_, UniformLimits(kN, -1.0, 1.0, 2.0, 50.0), Options()) {}
  static GovernorOptions Options() {
    GovernorOptions options;
    options.period_s = 0.01;
    options.watchdog_timeout_s = 0.1;
    return options;
  }
  // Runs cycles toward `target` until the governor stops, or `cycles` pass.
  int Run(const Eigen::VectorXd& target, int cycles) {
    int c = 0;
    for (; c < cycles && governor_.state() != GovernorState::kStopped; ++c) {
      time_ += 0.01;
      (void)governor_.Cycle(time_, target);
    }
    return c;
  }
  RecordingBackend backend_;
  Governor governor_;
  double time_ = 0.0;
};

TEST_F(GovernorTest, RefusesAFailedVerdictUnlessForced) {
  EXPECT_EQ(governor_.Admit(false, false), BackendStatus::kRefused);
  EXPECT_EQ(governor_.Start(0.0), BackendStatus::kRefused);
  EXPECT_EQ(backend_.activations, 0);
  EXPECT_EQ(backend_.lifecycle(), Lifecycle::kUnconfigured);
  EXPECT_EQ(governor_.Cycle(0.01, Eigen::Vector3d::Zero()), BackendStatus::kNotActive);
  EXPECT_TRUE(backend_.positions.empty());
  EXPECT_EQ(governor_.Admit(false, true), BackendStatus::kOk);
  EXPECT_EQ(governor_.Start(0.0), BackendStatus::kOk);
  EXPECT_EQ(backend_.activations, 1);
}

TEST_F(GovernorTest, BackendRefusesWritesUnlessActive) {
  ASSERT_EQ(backend_.Configure(), BackendStatus::kOk);
  EXPECT_EQ(backend_.Write(0.0, 0.01, governor_.last_command()), BackendStatus::kNotActive);
  ASSERT_EQ(governor_.Admit(true, false), BackendStatus::kOk);
  ASSERT_EQ(governor_.Start(0.0), BackendStatus::kOk);
  EXPECT_EQ(backend_.Write(0.01, 0.01, governor_.last_command()), BackendStatus::kOk);
  ASSERT_EQ(governor_.Finish(), BackendStatus::kOk);
  EXPECT_EQ(backend_.lifecycle(), Lifecycle::kInactive);
  EXPECT_EQ(backend_.Write(0.02, 0.01, governor_.last_command()), BackendStatus::kNotActive);
  EXPECT_EQ(backend_.Activate(0.0), BackendStatus::kOk);
  EXPECT_EQ(backend_.Activate(0.0), BackendStatus::kWrongState);
}

TEST_F(GovernorTest, StartsFromTheLatchedPoseAndRampsIn) {
  ASSERT_EQ(governor_.Admit(true, false), BackendStatus::kOk);
  ASSERT_EQ(governor_.Start(0.0), BackendStatus::kOk);
  EXPECT_TRUE(backend_.latched_positions().isApprox(Eigen::Vector3d(0.1, -0.2, 0.0)));
  EXPECT_TRUE(governor_.ramping_in());
  const Eigen::Vector3d target(0.5, 0.5, -0.5);
  (void)governor_.Cycle(0.01, target);
  // First command moves from the latched pose by at most one acceleration step.
  const Eigen::VectorXd first = backend_.positions.front();
  EXPECT_LE((first - Eigen::Vector3d(0.1, -0.2, 0.0)).cwiseAbs().maxCoeff(), 50.0 * 1e-4 + 1e-12);
  time_ = 0.01;
  Run(target, 300);
  EXPECT_EQ(governor_.state(), GovernorState::kTracking);
  EXPECT_TRUE(backend_.positions.back().isApprox(target, 1e-6));
  // Ramp-in speed: a quarter of the 2 rad/s limit.
  double max_speed = 0.0;
  for (size_t c = 1; c < backend_.velocities.size(); ++c) {
    max_speed = std::max(max_speed, backend_.velocities[c].cwiseAbs().maxCoeff());
  }
  EXPECT_LE(max_speed, 0.5 + 1e-9);
  EXPECT_GT(max_speed, 0.4);
  ExpectAllCommandsWithinLimits(backend_, governor_, "ramp-in");
}

TEST_F(GovernorTest, RefusesAStartOutsideTheLimits) {
  RecordingBackend far(kN, Eigen::Vector3d(0.0, 1.5, 0.0));
  Governor governor(far, UniformLimits(kN, -1.0, 1.0, 2.0, 50.0), Options());
  ASSERT_EQ(governor.Admit(true, false), BackendStatus::kOk);
  EXPECT_EQ(governor.Start(0.0), BackendStatus::kOutOfLimits);
  EXPECT_NE(governor.last_error().find("'j1'"), std::string::npos) << governor.last_error();
  EXPECT_EQ(far.lifecycle(), Lifecycle::kInactive);
}

TEST_F(GovernorTest, NormalMotionDoesNotStop) {
  ASSERT_EQ(governor_.Admit(true, false), BackendStatus::kOk);
  ASSERT_EQ(governor_.Start(0.0), BackendStatus::kOk);
  for (int c = 1; c <= 500; ++c) {
    const double t = c * 0.01;
    time_ = t;
    (void)governor_.Cycle(t, Eigen::Vector3d(0.3 * std::sin(t), 0.2, -0.1 * t / 5.0));
  }
  EXPECT_EQ(governor_.state(), GovernorState::kTracking);
  EXPECT_EQ(governor_.stop_cause(), StopCause::kNone);
  EXPECT_EQ(governor_.stats().safe_stops, 0);
  EXPECT_EQ(governor_.stats().commands_sent, 500);
}

TEST_F(GovernorTest, StopRequestRampsToHold) {
  ASSERT_EQ(governor_.Admit(true, false), BackendStatus::kOk);
  ASSERT_EQ(governor_.Start(0.0), BackendStatus::kOk);
  // Get moving fast toward +1.
  Run(Eigen::Vector3d(-0.9, 0.9, 0.9), 60);
  ASSERT_GT(backend_.velocities.back().cwiseAbs().maxCoeff(), 0.2);
  governor_.RequestStop();
  EXPECT_EQ(governor_.state(), GovernorState::kStopping);
  const int cycles = Run(Eigen::Vector3d(-0.9, 0.9, 0.9), 200);
  EXPECT_EQ(governor_.state(), GovernorState::kStopped);
  EXPECT_EQ(governor_.stop_cause(), StopCause::kRequested);
  EXPECT_LT(cycles, 20);  // 2 rad/s at 50 rad/s² stops in 4 cycles
  EXPECT_EQ(backend_.velocities.back().cwiseAbs().maxCoeff(), 0.0);
  const Eigen::VectorXd hold = backend_.positions.back();
  Run(Eigen::Vector3d(1.0, 1.0, 1.0), 10);  // keeps holding, target ignored
  EXPECT_EQ(backend_.positions.back(), hold);
  ExpectAllCommandsWithinLimits(backend_, governor_, "stop");
}

TEST_F(GovernorTest, WatchdogTripsOnStaleState) {
  ASSERT_EQ(governor_.Admit(true, false), BackendStatus::kOk);
  ASSERT_EQ(governor_.Start(0.0), BackendStatus::kOk);
  Run(Eigen::Vector3d::Zero(), 20);
  backend_.fresh = false;
  // 0.1 s timeout at 0.01 s cycles: still tracking after 9 stale cycles, stopping by the 11th.
  Run(Eigen::Vector3d::Zero(), 9);
  EXPECT_FALSE(governor_.stopping_or_stopped());
  Run(Eigen::Vector3d::Zero(), 2);
  EXPECT_TRUE(governor_.stopping_or_stopped());
  EXPECT_EQ(governor_.stop_cause(), StopCause::kWatchdog);
}

TEST_F(GovernorTest, DeviceFaultTrips) {
  ASSERT_EQ(governor_.Admit(true, false), BackendStatus::kOk);
  ASSERT_EQ(governor_.Start(0.0), BackendStatus::kOk);
  Run(Eigen::Vector3d::Zero(), 20);
  EXPECT_FALSE(governor_.stopping_or_stopped());
  backend_.fault_flags = 0x4;
  Run(Eigen::Vector3d::Zero(), 1);
  EXPECT_TRUE(governor_.stopping_or_stopped());
  EXPECT_EQ(governor_.stop_cause(), StopCause::kDeviceFault);
  EXPECT_EQ(governor_.stats().safe_stops, 1);
}

TEST_F(GovernorTest, ClockGoingBackwardsTrips) {
  ASSERT_EQ(governor_.Admit(true, false), BackendStatus::kOk);
  ASSERT_EQ(governor_.Start(0.0), BackendStatus::kOk);
  (void)governor_.Cycle(0.01, Eigen::Vector3d::Zero());
  (void)governor_.Cycle(0.02, Eigen::Vector3d::Zero());
  EXPECT_FALSE(governor_.stopping_or_stopped());
  (void)governor_.Cycle(0.015, Eigen::Vector3d::Zero());
  EXPECT_EQ(governor_.stop_cause(), StopCause::kClockFault);
}

TEST_F(GovernorTest, WrongSizeAndNonFiniteTargetsHold) {
  ASSERT_EQ(governor_.Admit(true, false), BackendStatus::kOk);
  ASSERT_EQ(governor_.Start(0.0), BackendStatus::kOk);
  EXPECT_EQ(governor_.Cycle(0.01, Eigen::VectorXd::Zero(2)), BackendStatus::kBadCommand);
  EXPECT_EQ(governor_.Cycle(0.02, Eigen::Vector3d(kNaN, kInf, -kInf)), BackendStatus::kOk);
  EXPECT_EQ(governor_.stats().bad_targets, 1);
  EXPECT_EQ(governor_.stats().nonfinite_targets, 3);
  EXPECT_TRUE(backend_.positions.back().isApprox(Eigen::Vector3d(0.1, -0.2, 0.0)));
}

TEST(GovernorConstructionTest, RefusesBadLimits) {
  RecordingBackend backend(2, Eigen::Vector2d::Zero());
  EXPECT_THROW(Governor(backend, UniformLimits(3, -1, 1, 1, 1)), std::invalid_argument);
  EXPECT_THROW(Governor(backend, UniformLimits(2, 1, -1, 1, 1)), std::invalid_argument);
  EXPECT_THROW(Governor(backend, UniformLimits(2, -1, 1, 0, 1)), std::invalid_argument);
  EXPECT_THROW(Governor(backend, UniformLimits(2, -1, 1, 1, kInf)), std::invalid_argument);
  EXPECT_THROW(Governor(backend, UniformLimits(2, kNaN, 1, 1, 1)), std::invalid_argument);
  EXPECT_NO_THROW(Governor(backend, UniformLimits(2, -kInf, kInf, 1, 1)));
}

TEST(InterfaceTest, NamesAndLookup) {
  const std::vector<std::string> joints = {"knee", "hip"};
  const std::vector<std::string> names = InterfaceNames(joints);
  ASSERT_EQ(names.size(), 6u);
  EXPECT_EQ(names[0], "knee/position");
  EXPECT_EQ(names[4], "hip/velocity");
  JointState state;
  state.Resize(2);
  state.effort[1] = 3.5;
  double value = 0.0;
  EXPECT_TRUE(state.Lookup(joints, "hip/effort", &value));
  EXPECT_EQ(value, 3.5);
  EXPECT_FALSE(state.Lookup(joints, "hip/torque", &value));
  EXPECT_FALSE(state.Lookup(joints, "ankle/position", &value));
}

}  // namespace
}  // namespace rehearse::core
