#include "core/behaviour/compose.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/core/behaviour/behaviour_fixture.h"

namespace rehearse::core {
namespace {

using ::testing::HasSubstr;

TEST(ComposeTest, GapsHoldStandingAndClipsPlayAtTheirStartTimes) {
  const ClipLibrary library;
  const RobotModel& model = Humanoid58();
  const double nod_s = library.Get("nod").duration_s;
  const JointTrajectory t = ComposeClips({{"nod", 1.0, ""}, {"head_shake", 1.0 + nod_s + 1.0, ""}},
                                         library, model, 100.0, 10.0);
  EXPECT_NEAR(t.times_s.back(), 10.0, 1e-9);
  const Eigen::VectorXd standing = model.default_positions();
  const ClipCurve nod(library.Get("nod"), model);
  const ClipCurve shake(library.Get("head_shake"), model);
  for (int f = 0; f < t.num_frames(); ++f) {
    const double time = t.times_s[static_cast<size_t>(f)];
    Eigen::VectorXd expected = standing;
    if (time > 1.0 && time < 1.0 + nod_s) expected = nod.Pose(time - 1.0);
    if (time > 2.0 + nod_s) expected = shake.Pose(time - 2.0 - nod_s);
    ASSERT_TRUE(t.positions.row(f).transpose().isApprox(expected, 1e-12) ||
                (t.positions.row(f).transpose() - expected).norm() < 1e-12)
        << "frame " << f;
  }
  EXPECT_EQ(ComposedDuration({{"nod", 1.0, ""}}, library), 1.0 + nod_s);
}

TEST(ComposeTest, OverlappingClipsCrossFadeSmoothly) {
  const ClipLibrary library;
  const RobotModel& model = Humanoid58();
  // The wave is still up when the nod starts: both play, cross-fading over the overlap.
  const double wave_s = library.Get("wave").duration_s;
  const double nod_start_s = wave_s - 1.0;
  const JointTrajectory t =
      ComposeClips({{"nod", nod_start_s, ""}, {"wave", 0.0, ""}}, library, model, 100.0);
  const ClipCurve wave(library.Get("wave"), model);
  const ClipCurve nod(library.Get("nod"), model);
  const int elbow = model.FindPosition("right_elbow_pitch_joint");
  const int head = model.FindPosition("head_pitch_joint");
  // Before the overlap the wave alone; half way through it, the average of both.
  EXPECT_NEAR(t.positions(100, elbow), wave.Pose(1.0)[elbow], 1e-12);
  const int mid = static_cast<int>(std::lround((nod_start_s + 0.5) * 100.0));
  const double time = mid / 100.0;
  EXPECT_NEAR(t.positions(mid, head),
              0.5 * wave.Pose(time)[head] + 0.5 * nod.Pose(time - nod_start_s)[head], 1e-9);
  // No jumps: frame-to-frame steps stay small everywhere.
  for (int f = 1; f < t.num_frames(); ++f) {
    ASSERT_LT((t.positions.row(f) - t.positions.row(f - 1)).cwiseAbs().maxCoeff(), 0.08)
        << "frame " << f;
  }
}

TEST(ComposeTest, RefusesThreeClipsAtOnceUnknownClipsAndNegativeStarts) {
  const ClipLibrary library;
  const RobotModel& model = Humanoid58();
  EXPECT_THAT(
      [&] {
        ComposeClips({{"wave", 0.0, ""}, {"nod", 1.0, ""}, {"head_shake", 1.5, "here"}}, library,
                     model, 30.0);
      },
      ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("here: clip 'head_shake'")));
  EXPECT_THAT(
      [&] {
        ComposeClips({{"moonwalk", 0.0, "there"}}, library, model, 30.0);
      },
      ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("there: unknown clip 'moonwalk'")));
  EXPECT_THROW(ComposeClips({{"nod", -1.0, ""}}, library, model, 30.0), std::runtime_error);
  // Two in a row, each starting as the one before ends, is fine.
  EXPECT_NO_THROW(
      ComposeClips({{"nod", 0.0, ""}, {"nod", 2.0, ""}, {"nod", 4.0, ""}}, library, model, 30.0));
}

}  // namespace
}  // namespace rehearse::core
