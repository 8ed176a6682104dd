#include "core/motion/gait.h"

#include <cmath>

#include <gtest/gtest.h>

namespace rehearse::core {
namespace {

// 2 s standing, 3 s walking forward at 0.6 m/s, 2 s turning in place at 1 rad/s, 1 s standing,
// at 30 fps.
void MakeRoot(std::vector<Eigen::Vector2d>* xy, std::vector<double>* yaw) {
  double x = 0.0;
  double heading = 0.0;
  for (int i = 0; i < 8 * 30; ++i) {
    const double t = i / 30.0;
    if (t >= 2.0 && t < 5.0) x += 0.6 / 30.0;
    if (t >= 5.0 && t < 7.0) heading += 1.0 / 30.0;
    xy->emplace_back(x, 0.0);
    yaw->push_back(std::remainder(heading, 2 * M_PI));
  }
}

TEST(GaitTest, ClassifiesStandingWalkingAndTurning) {
  std::vector<Eigen::Vector2d> xy;
  std::vector<double> yaw;
  MakeRoot(&xy, &yaw);
  const std::vector<GaitSegment> segments = ClassifyGait(xy, yaw, 30.0);
  ASSERT_EQ(segments.size(), 4u);
  EXPECT_EQ(segments[0].mode, GaitMode::kStanding);
  EXPECT_EQ(segments[1].mode, GaitMode::kWalking);
  EXPECT_EQ(segments[2].mode, GaitMode::kTurning);
  EXPECT_EQ(segments[3].mode, GaitMode::kStanding);
  EXPECT_NEAR(segments[1].first_frame, 60, 5);
  EXPECT_NEAR(segments[2].first_frame, 150, 5);
  EXPECT_NEAR(segments[1].mean_speed_m_s, 0.6, 0.05);
  EXPECT_NEAR(segments[2].mean_yaw_rate_rad_s, 1.0, 0.1);
  EXPECT_EQ(segments.front().first_frame, 0);
  EXPECT_EQ(segments.back().last_frame, 8 * 30 - 1);
  for (size_t i = 1; i < segments.size(); ++i) {
    EXPECT_EQ(segments[i].first_frame, segments[i - 1].last_frame + 1) << "segments tile the clip";
  }
}

TEST(GaitTest, YawWrapsAroundAndShortBlipsMerge) {
  std::vector<Eigen::Vector2d> xy(90, Eigen::Vector2d::Zero());
  std::vector<double> yaw(90, M_PI - 0.01);
  // Crossing ±π is no turn; a 0.1-s shuffle of 5 cm is no walk.
  for (int i = 45; i < 90; ++i) yaw[static_cast<size_t>(i)] = -M_PI + 0.01;
  for (int i = 30; i < 33; ++i) xy[static_cast<size_t>(i)].x() = 0.05;
  const std::vector<GaitSegment> segments = ClassifyGait(xy, yaw, 30.0);
  ASSERT_EQ(segments.size(), 1u);
  EXPECT_EQ(segments[0].mode, GaitMode::kStanding);
}

TEST(GaitTest, RefusesMismatchedInput) {
  EXPECT_THROW(ClassifyGait({}, {}, 30.0), std::invalid_argument);
  EXPECT_THROW(ClassifyGait({Eigen::Vector2d::Zero()}, {0.0, 1.0}, 30.0), std::invalid_argument);
  EXPECT_THROW(ClassifyGait({Eigen::Vector2d::Zero()}, {0.0}, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace rehearse::core
