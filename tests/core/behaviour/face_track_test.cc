#include "core/behaviour/face_track.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "core/robot/urdf_loader.h"

namespace rehearse::core {
namespace {

const RobotModel& Head() {
  static const LoadedRobot loaded =
      LoadRobotModel(std::string(REHEARSE_ASSET_DIR) + "/robots/bionic_head25/bionic_head25.urdf");
  return *loaded.model;
}

// A 1-s cue at 30 fps holding every coordinate 60 % of the way to its upper limit, so it
// starts and ends far from neutral.
void OpenFace(std::vector<double>* times, Eigen::MatrixXd* q) {
  const RobotModel& head = Head();
  const Eigen::VectorXd neutral = head.default_positions();
  const Eigen::VectorXd open = neutral + 0.6 * (head.upper_limits() - neutral);
  times->clear();
  q->resize(31, head.num_positions());
  for (int f = 0; f <= 30; ++f) {
    times->push_back(10.0 + f / 30.0);  // any start: the cue is shifted to 0
    q->row(f) = open.transpose();
  }
}

// Largest speed of any coordinate between consecutive samples, as a fraction of its limit.
double WorstSpeedFraction(const JointTrajectory& track) {
  const Eigen::VectorXd limits = Head().velocity_limits();
  double worst = 0.0;
  for (Eigen::Index f = 1; f < track.positions.rows(); ++f) {
    const double dt =
        track.times_s[static_cast<size_t>(f)] - track.times_s[static_cast<size_t>(f - 1)];
    for (Eigen::Index j = 0; j < track.positions.cols(); ++j) {
      worst = std::max(
          worst, std::abs(track.positions(f, j) - track.positions(f - 1, j)) / dt / limits[j]);
    }
  }
  return worst;
}

TEST(FaceTimelineTrackTest, CuesAreEnteredAndLeftByRampsWithinTheSpeedLimits) {
  const RobotModel& head = Head();
  FaceTimelineTrack track(head, head.default_positions());
  std::vector<double> times;
  Eigen::MatrixXd q;
  OpenFace(&times, &q);
  track.AddCue(3.0, times, q);
  const PlacedFaceCue& cue = track.cues().front();
  EXPECT_GE(cue.ramp_in_s, 0.5);
  EXPECT_GE(cue.ramp_out_s, 0.5);
  EXPECT_DOUBLE_EQ(cue.end_s(), 4.0);
  const Eigen::VectorXd neutral = head.default_positions();
  EXPECT_LT((track.At(3.0 - cue.ramp_in_s) - neutral).norm(), 1e-12);
  EXPECT_LT((track.At(3.0) - q.row(0).transpose()).norm(), 1e-12);
  EXPECT_LT((track.At(4.0) - q.row(30).transpose()).norm(), 1e-12);
  EXPECT_LT((track.At(4.0 + cue.ramp_out_s) - neutral).norm(), 1e-12);
  EXPECT_LT((track.At(0.0) - neutral).norm(), 1e-12);
  EXPECT_LT((track.At(9.0) - neutral).norm(), 1e-12);
  // Sampled at 100 Hz the whole track stays under 55 % of every velocity limit (the ramps are
  // sized for half of it).
  const JointTrajectory sampled = track.Sample(8.0, 100.0);
  ASSERT_EQ(sampled.positions.rows(), 801);
  EXPECT_EQ(sampled.joint_names, head.position_names());
  EXPECT_LT(WorstSpeedFraction(sampled), 0.55);
}

TEST(FaceTimelineTrackTest, WithoutRampsTheSameCueWouldJump) {
  // The check above can fail: the cue's own edge, sampled without its ramp, is a step.
  const RobotModel& head = Head();
  std::vector<double> times;
  Eigen::MatrixXd q;
  OpenFace(&times, &q);
  JointTrajectory step;
  step.joint_names = head.position_names();
  step.times_s = {0.0, 0.01};
  step.positions.resize(2, head.num_positions());
  step.positions.row(0) = head.default_positions().transpose();
  step.positions.row(1) = q.row(0);
  EXPECT_GT(WorstSpeedFraction(step), 1.0);
}

TEST(FaceTimelineTrackTest, AnOverlappingCueBlendsFromWhatTheHeadShows) {
  const RobotModel& head = Head();
  FaceTimelineTrack track(head, head.default_positions());
  std::vector<double> times;
  Eigen::MatrixXd q;
  OpenFace(&times, &q);
  track.AddCue(2.0, times, q);
  // A second cue, back at neutral, starting while the first still plays.
  Eigen::MatrixXd rest = q;
  for (Eigen::Index f = 0; f < rest.rows(); ++f) rest.row(f) = head.default_positions().transpose();
  track.AddCue(2.8, times, rest);
  const JointTrajectory sampled = track.Sample(6.0, 200.0);
  EXPECT_LT(WorstSpeedFraction(sampled), 0.6);
  EXPECT_LT((track.At(2.8) - head.default_positions()).norm(), 1e-12);
}

TEST(FaceTimelineTrackTest, RefusesMismatchedSizes) {
  const RobotModel& head = Head();
  EXPECT_THROW(FaceTimelineTrack(head, Eigen::VectorXd::Zero(3)), std::invalid_argument);
  FaceTimelineTrack track(head, head.default_positions());
  EXPECT_THROW(track.AddCue(0.0, {0.0, 0.1}, Eigen::MatrixXd::Zero(2, 3)), std::invalid_argument);
  EXPECT_THROW(track.AddCue(0.0, {}, Eigen::MatrixXd::Zero(0, head.num_positions())),
               std::invalid_argument);
  EXPECT_THROW((void)track.Sample(1.0, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace rehearse::core
