// The board's servo table: made from the head's servo spec (core/face loads and checks the
// YAML), refused when the wire cannot carry it, and converted to the firmware's fixed point.
#include "hardware/face_board/servo_table.h"

#include <filesystem>

#include "core/robot/urdf_loader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace rehearse::hardware {
namespace {

using ::testing::HasSubstr;

std::string Testdata(const std::string& name) {
  return std::string(REHEARSE_TESTDATA_DIR) + "/" + name;
}

// The head's files, from the source tree.
std::string HeadFile(const std::string& name) {
  return (std::filesystem::path(REHEARSE_TESTDATA_DIR) / "../../../../assets/robots/bionic_head25" /
          name)
      .lexically_normal()
      .string();
}

core::Servo MakeServo(int id, const std::string& joint) {
  core::Servo s;
  s.id = id;
  s.joint = joint;
  s.lower = -0.1;
  s.upper = 0.1;
  return s;
}

std::string SpecError(const core::ServoSpec& spec) {
  try {
    (void)FaceServosFromSpec(spec);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(ServoTable, ComesFromTheServoSpecInChannelOrder) {
  const std::vector<FaceServo> servos =
      FaceServosFromSpec(core::LoadServoSpec(Testdata("servos_ok.yaml")));
  ASSERT_EQ(servos.size(), 3u);
  EXPECT_EQ(servos[0].joint, "brow_left_joint");
  EXPECT_EQ(servos[1].joint, "brow_right_joint");
  EXPECT_EQ(servos[1].direction, -1);
  EXPECT_DOUBLE_EQ(servos[0].slew_limit, 5.0);  // the default
  EXPECT_DOUBLE_EQ(servos[2].upper, 0.35);
  EXPECT_DOUBLE_EQ(servos[2].pwm_at_lower_us, 1500);
  EXPECT_DOUBLE_EQ(servos[0].counts_per_unit, FACE_COUNTS_PER_RAD);  // no model: revolute
  const std::vector<FaceServo> slow = FaceServosFromSpec(
      core::LoadServoSpec(Testdata("servos_ok.yaml")), nullptr, {.slew_rad_s = 2.5});
  const face_servo_config c = ToFirmwareServo(slow[1]);
  EXPECT_EQ(c.lower, -3000);
  EXPECT_EQ(c.upper, 3000);
  EXPECT_EQ(c.neutral, -500);
  EXPECT_EQ(c.direction, -1);
  EXPECT_EQ(c.slew_limit, 2500);  // 2.5 rad/s = 25000 counts/s = 2500 × 10 counts/s
  EXPECT_EQ(face_servo_config_valid(&c), 0);
}

TEST(ServoTable, TheHeadsSpecGivesPrismaticServosMetresOnTheWire) {
  const core::LoadedRobot head = core::LoadRobotModel(HeadFile("bionic_head25.urdf"));
  const core::ServoSpec spec = core::LoadServoSpec(HeadFile("servos.yaml"), head.model.get());
  const std::vector<FaceServo> servos = FaceServosFromSpec(spec, head.model.get());
  ASSERT_EQ(servos.size(), 25u);
  int prismatic = 0;
  for (size_t i = 0; i < servos.size(); ++i) {
    EXPECT_EQ(servos[i].joint, spec.servos[i].joint);
    const bool is_prismatic = head.model->joint(head.model->FindJoint(servos[i].joint)).type ==
                              core::JointType::kPrismatic;
    EXPECT_DOUBLE_EQ(servos[i].counts_per_unit,
                     is_prismatic ? FACE_COUNTS_PER_M : FACE_COUNTS_PER_RAD)
        << servos[i].joint;
    EXPECT_DOUBLE_EQ(servos[i].slew_limit, is_prismatic ? 0.25 : 5.0);
    prismatic += is_prismatic ? 1 : 0;
    const face_servo_config c = ToFirmwareServo(servos[i]);
    EXPECT_EQ(face_servo_config_valid(&c), 0) << servos[i].joint;
  }
  EXPECT_GT(prismatic, 0);
  const int brow = spec.FindJoint("left_inner_brow_joint");
  ASSERT_GE(brow, 0);
  EXPECT_EQ(ToFirmwareServo(servos[static_cast<size_t>(brow)]).upper, 250);  // 2.5 mm
}

TEST(ServoTable, TheDefaultTableHas25ValidChannels) {
  const std::vector<FaceServo> servos = DefaultFaceServos();
  ASSERT_EQ(servos.size(), 25u);
  for (const FaceServo& s : servos) {
    const face_servo_config c = ToFirmwareServo(s);
    EXPECT_EQ(face_servo_config_valid(&c), 0) << s.joint;
  }
  EXPECT_EQ(servos[24].joint, "servo_24");
}

TEST(ServoTable, RefusesSpecsTheWireCannotCarryNamingFileAndServo) {
  core::ServoSpec spec;
  spec.source = "head/servos.yaml";
  EXPECT_THAT(SpecError(spec),
              HasSubstr("head/servos.yaml: the face board has 1 .. 25 channels, found 0"));
  for (int i = 0; i < 26; ++i) spec.servos.push_back(MakeServo(i, "j" + std::to_string(i)));
  EXPECT_THAT(SpecError(spec), HasSubstr("found 26 servos"));
  spec.servos.resize(3);
  EXPECT_EQ(SpecError(spec), "");  // a valid spec
  spec.servos[1].lower = -4.0;
  EXPECT_THAT(SpecError(spec), HasSubstr("head/servos.yaml: servos[1] (j1): range and neutral must "
                                         "lie within ±3.2767"));
  spec.servos[1].lower = 0.0;
  spec.servos[1].upper = 0.00001;
  spec.servos[1].neutral = 0.0;
  EXPECT_THAT(SpecError(spec), HasSubstr("servos[1] (j1): range: narrower than one count"));
  spec.servos[1] = MakeServo(1, "j1");
  spec.servos[2].pwm_upper_us = 3500;
  EXPECT_THAT(SpecError(spec), HasSubstr("servos[2] (j2): pwm_us: expected pulse widths within"));
  spec.servos[2] = MakeServo(5, "j2");
  EXPECT_THAT(SpecError(spec), HasSubstr("servos[2] (j2): expected id 2, found 5"));
  // What the spec loader refuses never reaches the table (one loader, one message).
  try {
    (void)FaceServosFromSpec(core::LoadServoSpec("/nonexistent/servos.yaml"));
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/servos.yaml: cannot open"));
  }
}

TEST(ServoTable, CountsRoundAndSaturate) {
  EXPECT_EQ(ToCounts(0.12345, FACE_COUNTS_PER_RAD), 1235);  // rounds half away from zero
  EXPECT_EQ(ToCounts(-0.00004, FACE_COUNTS_PER_RAD), 0);
  EXPECT_EQ(ToCounts(10.0, FACE_COUNTS_PER_RAD), 32767);
  EXPECT_EQ(ToCounts(-10.0, FACE_COUNTS_PER_RAD), -32768);
  EXPECT_EQ(ToCounts(std::nan(""), FACE_COUNTS_PER_RAD), -32768);
  EXPECT_EQ(ToCounts(0.01, FACE_COUNTS_PER_M), 1000);
}

TEST(ServoTable, BoardSettingsAreRangeChecked) {
  FaceBoardConfig config;
  config.servos = DefaultFaceServos();
  const face_board_settings s = ToFirmwareSettings(config);
  EXPECT_EQ(s.watchdog_ms, 300);
  EXPECT_EQ(s.telemetry_period_ms, 20);
  EXPECT_EQ(s.servo_count, 25);
  config.watchdog_ms = 10;
  EXPECT_THROW((void)ToFirmwareSettings(config), std::invalid_argument);
  config.watchdog_ms = 300;
  config.servos.push_back(config.servos.back());
  EXPECT_THROW((void)ToFirmwareSettings(config), std::invalid_argument);
}

}  // namespace
}  // namespace rehearse::hardware
