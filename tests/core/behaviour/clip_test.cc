#include "core/behaviour/clip.h"

#include <cmath>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/robot/kinematics.h"
#include "tests/core/behaviour/behaviour_fixture.h"

namespace rehearse::core {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

// The message a malformed clip is refused with.
std::string LoadError(const std::string& name) {
  try {
    const Clip clip = LoadClip(TestData(name));
    CheckClip(clip, Humanoid58());
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "accepted";
}

TEST(ClipTest, MalformedClipsAreRefusedNamingFileLineAndKey) {
  EXPECT_THAT(
      LoadError("clip_unknown_key.yaml"),
      AllOf(HasSubstr("clip_unknown_key.yaml:4: key 'keyframe'"), HasSubstr("unknown key")));
  EXPECT_THAT(
      LoadError("clip_wrong_type.yaml"),
      AllOf(HasSubstr("clip_wrong_type.yaml:2: key 'duration_s'"), HasSubstr("found 'long'")));
  EXPECT_THAT(LoadError("clip_time_order.yaml"),
              AllOf(HasSubstr("clip_time_order.yaml:5: key 'keyframes[1].time_s'"),
                    HasSubstr("after the previous keyframe")));
  EXPECT_THAT(LoadError("clip_time_past_end.yaml"),
              HasSubstr("key 'keyframes[0].time_s': expected a time after"));
  EXPECT_THAT(LoadError("clip_bad_value.yaml"),
              AllOf(HasSubstr(":6: key 'keyframes[0].joints.head_yaw_joint'"),
                    HasSubstr("expected a finite number, found a list")));
  EXPECT_THAT(LoadError("clip_duplicate_joint.yaml"),
              AllOf(HasSubstr(":7: key 'keyframes[0].joints.head_yaw_joint'"),
                    HasSubstr("joint given twice")));
  EXPECT_THAT(LoadError("clip_missing_key.yaml"),
              AllOf(HasSubstr("key 'duration_s'"), HasSubstr("missing")));
  EXPECT_THAT(
      LoadError("clip_unknown_joint.yaml"),
      AllOf(HasSubstr("clip_unknown_joint.yaml:7: key 'keyframes[0].joints.neck_twist_joint'"),
            HasSubstr("has no movable joint")));
  EXPECT_THAT(LoadError("clip_past_limit.yaml"),
              AllOf(HasSubstr(":6: key 'keyframes[0].joints.head_yaw_joint'"),
                    HasSubstr("outside the joint's limits")));
  EXPECT_THAT(LoadError("clip_other_robot.yaml"), HasSubstr("written for 'unitree_h1'"));
  EXPECT_THAT(LoadError("no_such_clip.yaml"), HasSubstr("cannot open clip"));
  EXPECT_EQ(LoadError("clip_carry.yaml"), "accepted");
}

TEST(ClipTest, SamplingStartsAndEndsStandingAndHitsEveryKeyframe) {
  const RobotModel& model = Humanoid58();
  const Clip clip = LoadClip(TestData("clip_carry.yaml"));
  const JointTrajectory t = SampleClip(clip, model, 10.0);
  ASSERT_EQ(t.num_frames(), 31);
  EXPECT_DOUBLE_EQ(t.times_s.back(), 3.0);
  ASSERT_EQ(t.num_joints(), model.num_positions());
  const int head = model.FindPosition("head_yaw_joint");
  const int elbow = model.FindPosition("right_elbow_pitch_joint");
  const Eigen::VectorXd standing = model.default_positions();
  EXPECT_TRUE(t.positions.row(0).transpose().isApprox(standing));
  EXPECT_TRUE(t.positions.row(30).transpose().isApprox(standing));
  // Frame 10 is the first keyframe, frame 20 the second; the head carries its value across.
  EXPECT_NEAR(t.positions(10, head), 0.4, 1e-12);
  EXPECT_NEAR(t.positions(10, elbow), -1.0, 1e-12);
  EXPECT_NEAR(t.positions(15, head), 0.4, 1e-12);
  EXPECT_NEAR(t.positions(20, elbow), -0.5, 1e-12);
  EXPECT_NEAR(t.positions(20, head), 0.4, 1e-12);
  // Minimum jerk: half way between keyframes in time is half way in value.
  EXPECT_NEAR(t.positions(15, elbow), -0.75, 1e-12);
  EXPECT_NEAR(t.positions(5, head), 0.2, 1e-12);
  // ... and it leaves and reaches a keyframe with zero velocity (s(τ) ≈ 10τ³ near 0).
  const ClipCurve curve(clip, model);
  const double eps = 1e-3;
  EXPECT_LT(std::abs(curve.Pose(1.0 + eps)[elbow] - curve.Pose(1.0)[elbow]), 1e-7);
  EXPECT_LT(std::abs(curve.Pose(1.0 - eps)[head] - curve.Pose(1.0)[head]), 1e-7);
  EXPECT_THROW(SampleClip(clip, model, 0.0), std::invalid_argument);
}

TEST(ClipTest, LibraryHasEveryBuiltInGestureAndRefusesUnknownNames) {
  const ClipLibrary library;
  for (const char* name : {"wave", "nod", "head_shake", "point", "shrug", "thinking", "present",
                           "beat", "basketball", "bird_flight", "drums", "teapot", "idle"}) {
    const Clip* clip = library.Find(name);
    ASSERT_NE(clip, nullptr) << name;
    EXPECT_FALSE(clip->description.empty()) << name;
    EXPECT_NO_THROW(CheckClip(*clip, Humanoid58())) << name;
  }
  EXPECT_EQ(library.clips().size(), 13u);
  EXPECT_THAT([&] { (void)library.Get("moonwalk"); },
              ::testing::ThrowsMessage<std::runtime_error>(
                  AllOf(HasSubstr("unknown clip 'moonwalk'"), HasSubstr("wave"))));
  EXPECT_THROW(ClipLibrary(TestData("no_such_folder")), std::runtime_error);
}

// Where the hands and the head go: each gesture looks like its name (checked with core FK at
// the moment that defines it).
struct Probe {
  Eigen::Vector3d right_hand, left_hand, head;
  /// Where the face looks (the head link's x axis in the world).
  Eigen::Vector3d gaze;
};

Probe At(const std::string& clip_name, double t_s) {
  static const ClipLibrary library;
  const RobotModel& model = Humanoid58();
  const ClipCurve curve(library.Get(clip_name), model);
  Eigen::Isometry3d X_world_root = Eigen::Isometry3d::Identity();
  X_world_root.translation() = Eigen::Vector3d(0.0, 0.0, 0.93);
  const auto poses = ForwardKinematics(model, X_world_root, curve.Pose(t_s));
  return {MarkerPosition(model, poses, model.FindMarker("right_hand")),
          MarkerPosition(model, poses, model.FindMarker("left_hand")),
          MarkerPosition(model, poses, model.FindMarker("head")),
          poses[static_cast<size_t>(model.FindLink("head_pitch_link"))].linear().col(0)};
}

TEST(ClipTest, GesturesPutTheHandsWhereTheirNamesSay) {
  // Standing: hands hang at 0.74 m beside the thighs.
  const Probe rest = At("wave", 0.0);
  EXPECT_NEAR(rest.right_hand.z(), 0.74, 0.01);
  // Wave: right hand raised to head height, well out to the right.
  const Probe wave = At("wave", 1.2);
  EXPECT_GT(wave.right_hand.z(), 1.45);
  EXPECT_LT(wave.right_hand.y(), -0.45);
  // The wave swings the hand side to side by more than 10 cm.
  EXPECT_GT(std::abs(At("wave", 1.55).right_hand.y() - At("wave", 1.9).right_hand.y()), 0.1);
  // Pointing: right hand far forward at shoulder height.
  const Probe point = At("point", 1.6);
  EXPECT_GT(point.right_hand.x(), 0.5);
  EXPECT_GT(point.right_hand.z(), 1.25);
  // Thinking: right hand just in front of the chin.
  const Probe thinking = At("thinking", 2.0);
  EXPECT_LT((thinking.right_hand - thinking.head).norm(), 0.25);
  EXPECT_GT(thinking.right_hand.x(), thinking.head.x() + 0.08);
  // Bird flight: both hands spread over 0.7 m to each side at the top of a flap.
  const Probe flap = At("bird_flight", 1.9);
  EXPECT_GT(flap.left_hand.y(), 0.7);
  EXPECT_LT(flap.right_hand.y(), -0.7);
  // Basketball: dribbling hand low in front; at the release both hands above the head.
  const Probe dribble = At("basketball", 1.1);
  EXPECT_GT(dribble.right_hand.x(), 0.3);
  EXPECT_LT(dribble.right_hand.z(), 1.1);
  const Probe shot = At("basketball", 4.6);
  EXPECT_GT(shot.right_hand.z(), shot.head.z() + 0.25);
  EXPECT_GT(shot.left_hand.z(), shot.head.z() + 0.2);
  // Teapot: the handle hand on the left hip, the spout hand out to the right above it.
  const Probe teapot = At("teapot", 3.3);
  EXPECT_NEAR(teapot.left_hand.z(), 0.95, 0.08);
  EXPECT_GT(teapot.left_hand.y(), 0.15);
  EXPECT_LT(teapot.right_hand.y(), -0.5);
  EXPECT_GT(teapot.right_hand.z(), 1.1);
  // ... and tipping over moves the head toward the spout (−y).
  EXPECT_LT(At("teapot", 5.2).head.y(), -0.05);
  // Drums: both hands in front at waist height.
  const Probe drums = At("drums", 1.5);
  EXPECT_GT(drums.left_hand.x(), 0.3);
  EXPECT_GT(drums.right_hand.x(), 0.3);
  EXPECT_LT(drums.right_hand.z(), 1.2);
  // Nod and head shake move the head, not the hands.
  EXPECT_LT(At("nod", 0.35).gaze.z(), -0.3);
  EXPECT_GT(At("head_shake", 0.3).gaze.y(), 0.35);
  EXPECT_LT(At("head_shake", 0.7).gaze.y(), -0.35);
  EXPECT_NEAR(At("nod", 0.35).right_hand.z(), 0.74, 0.01);
}

}  // namespace
}  // namespace rehearse::core
