#include "core/backend/player.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/core/backend/recording_backend.h"

namespace rehearse::core {
namespace {

using testing::RecordingBackend;

JointLimits Limits(int n) { return testing::UniformLimits(n, -2.0, 2.0, 3.0, 100.0, 1.0); }

GovernorOptions Options(double rate_hz) {
  GovernorOptions options;
  options.period_s = 1.0 / rate_hz;
  return options;
}

TEST(PlayerTest, InterpolatesBetweenFrames) {
  RecordingBackend backend(2, Eigen::Vector2d::Zero());
  Governor governor(backend, Limits(2), Options(100.0));
  Eigen::MatrixXd q(3, 2);
  q << 0.0, 1.0, 1.0, 0.0, 1.0, 2.0;
  Player player({0.0, 1.0, 3.0}, q, governor, {.rate_hz = 100.0});
  Eigen::VectorXd sample;
  player.Sample(0.25, &sample);
  EXPECT_NEAR(sample[0], 0.25, 1e-12);
  EXPECT_NEAR(sample[1], 0.75, 1e-12);
  player.Sample(2.0, &sample);
  EXPECT_NEAR(sample[1], 1.0, 1e-12);
  player.Sample(10.0, &sample);
  EXPECT_NEAR(sample[1], 2.0, 1e-12);
  player.Sample(-1.0, &sample);
  EXPECT_NEAR(sample[1], 1.0, 1e-12);
}

TEST(PlayerTest, RefusesMismatchedInput) {
  RecordingBackend backend(2, Eigen::Vector2d::Zero());
  Governor governor(backend, Limits(2), Options(100.0));
  EXPECT_THROW(Player({0.0, 1.0}, Eigen::MatrixXd::Zero(2, 3), governor, {.rate_hz = 100.0}),
               std::invalid_argument);
  EXPECT_THROW(Player({0.0, 0.0}, Eigen::MatrixXd::Zero(2, 2), governor, {.rate_hz = 100.0}),
               std::invalid_argument);
  EXPECT_THROW(Player({0.0, 1.0}, Eigen::MatrixXd::Zero(2, 2), governor, {.rate_hz = 500.0}),
               std::invalid_argument);
  EXPECT_THROW(Player({}, Eigen::MatrixXd::Zero(0, 2), governor, {.rate_hz = 100.0}),
               std::invalid_argument);
}

TEST(PlayerTest, PlaysToTheLastFrameThroughTheGovernor) {
  RecordingBackend backend(2, Eigen::Vector2d(0.5, -0.5));
  Governor governor(backend, Limits(2), Options(100.0));
  const int frames = 101;
  Eigen::MatrixXd q(frames, 2);
  std::vector<double> times;
  for (int f = 0; f < frames; ++f) {
    const double t = f * 0.02;
    times.push_back(t);
    q(f, 0) = 0.5 * std::sin(t);
    q(f, 1) = 0.3 * t;
  }
  Player player(times, q, governor, {.rate_hz = 100.0, .hold_s = 0.3});
  ASSERT_EQ(governor.Admit(true, false), BackendStatus::kOk);
  ASSERT_EQ(governor.Start(0.0), BackendStatus::kOk);
  double now = 0.0;
  int cycles = 0;
  bool saw_ramp_in = false;
  while (!player.finished() && cycles < 2000) {
    now += 0.01;
    saw_ramp_in = saw_ramp_in || player.phase() == PlayerPhase::kRampIn;
    (void)player.Cycle(now);
    ++cycles;
  }
  EXPECT_TRUE(saw_ramp_in);
  EXPECT_EQ(player.phase(), PlayerPhase::kDone);
  EXPECT_EQ(player.frames_played(), frames);
  EXPECT_NEAR(player.motion_time_s(), 2.0, 1e-9);
  EXPECT_TRUE(backend.positions.back().isApprox(q.row(frames - 1).transpose(), 1e-6));
  EXPECT_EQ(player.timing().late_cycles, 0);
  EXPECT_LT(player.timing().max_jitter_s, 1e-9);
}

TEST(PlayerTest, RecordsLateCyclesAndJitterFromTheTimesGiven) {
  RecordingBackend backend(1, Eigen::VectorXd::Zero(1));
  Governor governor(backend, Limits(1), Options(100.0));
  Player player({0.0, 10.0}, Eigen::MatrixXd::Zero(2, 1), governor, {.rate_hz = 100.0});
  ASSERT_EQ(governor.Admit(true, false), BackendStatus::kOk);
  ASSERT_EQ(governor.Start(0.0), BackendStatus::kOk);
  const double times[] = {0.01, 0.02, 0.031, 0.040, 0.060, 0.070};
  for (double t : times) (void)player.Cycle(t);
  EXPECT_EQ(player.timing().cycles, 6);
  EXPECT_EQ(player.timing().late_cycles, 1);  // the 20 ms period
  EXPECT_NEAR(player.timing().max_jitter_s, 0.010, 1e-9);
  EXPECT_NEAR(player.timing().max_period_s, 0.020, 1e-9);
  EXPECT_NEAR(player.timing().mean_period_s, 0.012, 1e-9);
}

TEST(PlayerTest, StopsWhenTheGovernorStops) {
  RecordingBackend backend(1, Eigen::VectorXd::Zero(1));
  Governor governor(backend, Limits(1), Options(100.0));
  Eigen::MatrixXd q(2, 1);
  q << 0.0, 1.5;
  Player player({0.0, 1.0}, q, governor, {.rate_hz = 100.0});
  ASSERT_EQ(governor.Admit(true, false), BackendStatus::kOk);
  ASSERT_EQ(governor.Start(0.0), BackendStatus::kOk);
  double now = 0.0;
  for (int c = 0; c < 50; ++c) (void)player.Cycle(now += 0.01);
  governor.RequestStop();
  for (int c = 0; c < 100 && !player.finished(); ++c) (void)player.Cycle(now += 0.01);
  EXPECT_EQ(player.phase(), PlayerPhase::kStopped);
  EXPECT_LT(backend.positions.back()[0], 1.5);
}

}  // namespace
}  // namespace rehearse::core
