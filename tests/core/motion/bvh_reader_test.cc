#include "core/motion/bvh_reader.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace rehearse::core {
namespace {

using ::testing::HasSubstr;

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" +
                           ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" +
                           name;
  std::ofstream(path) << text;
  return path;
}

// A 1.7-m (170 cm) stick: hips, a spine up 70 cm to the head, and one arm 60 cm along +x.
std::string StickBvh(const std::string& motion) {
  return "HIERARCHY\n"
         "ROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation "
         "Xrotation Yrotation\n"
         "  JOINT Head\n  {\n    OFFSET 0 70 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n"
         "    End Site\n    {\n      OFFSET 0 10 0\n    }\n  }\n"
         "  JOINT Arm\n  {\n    OFFSET 0 60 0\n    CHANNELS 3 Xrotation Yrotation Zrotation\n"
         "    End Site\n    {\n      OFFSET 60 0 0\n    }\n  }\n"
         "  JOINT Leg\n  {\n    OFFSET 0 0 0\n    CHANNELS 1 Xrotation\n"
         "    End Site\n    {\n      OFFSET 0 -90 0\n    }\n  }\n"
         "}\n" +
         motion;
}

std::string Error(const std::string& path, const BvhReadOptions& options = {}) {
  try {
    ReadBvh(path, options);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a refusal of " << path;
  return {};
}

TEST(BvhReaderTest, EvaluatesChannelsInTheirOrderIntoTheRobotFrame) {
  // Frame 0: rest pose at 100 cm up. Frame 1: root turned 90° about BVH y (up).
  const std::string path = Write("stick.bvh", StickBvh("MOTION\nFrames: 2\nFrame Time: 0.04\n"
                                                       "0 100 0 0 0 0  0 0 0  0 0 0  0\n"
                                                       "0 100 0 0 0 90  0 0 0  0 0 0  0\n"));
  BvhReadReport report;
  const HumanMotion motion = ReadBvh(path, {}, &report);
  EXPECT_EQ(report.unit, "centimetres");
  EXPECT_DOUBLE_EQ(report.scale, 0.01);
  EXPECT_NEAR(report.rest_height, 170.0, 1e-9);
  EXPECT_DOUBLE_EQ(motion.fps, 25.0);
  ASSERT_EQ(motion.num_frames(), 2);
  const HumanSkeleton& s = motion.skeleton;
  ASSERT_EQ(s.num_joints(), 7);
  EXPECT_EQ(s.names[s.parents[static_cast<size_t>(s.Find("Arm_end"))]], "Arm");
  // BVH (x, y, z) → robot (z, x, y): the hand end at BVH (60, 160, 0) cm is robot (0, 0.6, 1.6).
  EXPECT_TRUE(motion.positions_m[0].col(s.Find("Arm_end")).isApprox(Eigen::Vector3d(0, 0.6, 1.6)));
  // Turned 90° about the vertical: BVH +x becomes −z, robot −x.
  EXPECT_TRUE(
      motion.positions_m[1].col(s.Find("Arm_end")).isApprox(Eigen::Vector3d(-0.6, 0, 1.6), 1e-9));
  // Orientations are world rotations in the robot frame: a turn about robot z.
  const Eigen::Quaterniond root = (*motion.orientations)[1][0];
  const Eigen::Vector3d x_axis = root * Eigen::Vector3d(0, 0, 1);  // BVH x axis of the root
  EXPECT_TRUE(x_axis.isApprox(Eigen::Vector3d(0, 1, 0), 1e-9) ||
              x_axis.isApprox(Eigen::Vector3d(-1, 0, 0), 1e-9));
}

TEST(BvhReaderTest, UnitsFromTheRestHeightOrTheFlag) {
  // The same stick in metres, and with no human height at all.
  std::string metres = StickBvh("MOTION\nFrames: 1\nFrame Time: 0.01\n0 1 0 0 0 0 0 0 0 0 0 0 0\n");
  for (const std::string from : {"70", "10", "60", "-90"}) {
    const size_t at = metres.find(" " + from + " ");
    ASSERT_NE(at, std::string::npos);
    metres.replace(at + 1, from.size(), std::to_string(std::stod(from) / 100.0));
  }
  BvhReadReport report;
  ReadBvh(Write("metres.bvh", metres), {}, &report);
  EXPECT_EQ(report.unit, "metres");
  BvhReadOptions forced;
  forced.scale = 0.5;
  ReadBvh(Write("metres.bvh", metres), forced, &report);
  EXPECT_EQ(report.unit, "--bvh-scale");
  EXPECT_DOUBLE_EQ(report.scale, 0.5);
  std::string tiny = metres;
  tiny.replace(tiny.find("-0.9"), 4, "-9.0");  // 9.8 units tall: not m, cm, in or CMU
  EXPECT_THAT(Error(Write("tiny.bvh", tiny)), HasSubstr("cannot tell the unit"));
}

TEST(BvhReaderTest, RefusesMalformedFiles) {
  EXPECT_THAT(Error(Write("no_motion.bvh", StickBvh(""))), HasSubstr("no MOTION block"));
  EXPECT_THAT(Error(Write("count.bvh", StickBvh("MOTION\nFrames: 3\nFrame Time: 0.01\n"
                                                "0 1 0 0 0 0 0 0 0 0 0 0 0\n"))),
              HasSubstr(":35: Frames: 3 but the file has 1 frame rows"));
  EXPECT_THAT(Error(Write("ragged.bvh", StickBvh("MOTION\nFrames: 1\nFrame Time: 0.01\n"
                                                 "0 1 0 0 0 0 0 0 0 0 0 0\n"))),
              HasSubstr(":37: frame row has 12 values, expected 13"));
  EXPECT_THAT(Error(Write("nan.bvh", StickBvh("MOTION\nFrames: 1\nFrame Time: 0.01\n"
                                              "0 1 0 0 nan 0 0 0 0 0 0 0 0\n"))),
              HasSubstr(":37: expected a channel value (a finite number), found 'nan'"));
  EXPECT_THAT(Error(Write("time.bvh", StickBvh("MOTION\nFrames: 1\nFrame Time: 0\n0\n"))),
              HasSubstr(":36: expected a frame time > 0 s"));
  std::string channel =
      StickBvh("MOTION\nFrames: 1\nFrame Time: 0.01\n0 1 0 0 0 0 0 0 0 0 0 0 0\n");
  channel.replace(channel.find("Xrotation Yrotation Zrotation"), 9, "Wrotation");
  EXPECT_THAT(Error(Write("channel.bvh", channel)), HasSubstr(":18: unknown channel 'Wrotation'"));
  EXPECT_THAT(Error(Write("empty.bvh", "")), HasSubstr("empty file"));
  EXPECT_THAT(Error(Write("csv.bvh", "time,a\n0,1\n")), HasSubstr(":1: expected 'HIERARCHY'"));
}

TEST(BvhReaderTest, ReadsTheRealCmuClip) {
  const std::string path = std::string(REHEARSE_SHARED_DATA_DIR) + "/motions/cmu/131_01.bvh";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "third-party data absent: " << path;
  BvhReadReport report;
  const HumanMotion motion = ReadBvh(path, {}, &report);
  EXPECT_EQ(motion.num_frames(), 994);
  EXPECT_NEAR(motion.fps, 120.0, 0.01);
  EXPECT_EQ(report.unit, "CMU units (1/0.45 inch)");
  const HumanSkeleton& s = motion.skeleton;
  EXPECT_EQ(s.Find("Hips"), 0);
  ASSERT_GE(s.Find("Head"), 0);
  const Eigen::Matrix3Xd& p = motion.positions_m[0];
  const double stature = p(2, s.Find("Head_end")) -
                         std::min(p(2, s.Find("LeftToe_end")), p(2, s.Find("RightToe_end")));
  EXPECT_GT(stature, 1.4);
  EXPECT_LT(stature, 2.0);
  EXPECT_GT(p(2, s.Find("Head")), p(2, s.Find("Hips")));
}

}  // namespace
}  // namespace rehearse::core
