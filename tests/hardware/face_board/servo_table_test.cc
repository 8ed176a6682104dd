// The servo table: the YAML a user writes, refused with file:line: key when it is wrong, and
// its conversion to the firmware's fixed-point record.
#include "hardware/face_board/servo_table.h"

#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace rehearse::hardware {
namespace {

using ::testing::HasSubstr;

std::string Testdata(const std::string& name) {
  return std::string(REHEARSE_TESTDATA_DIR) + "/" + name;
}

std::string WriteYaml(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::path(::testing::TempDir()) / ("servo_table_test_" + name);
  std::ofstream(path) << text;
  return path.string();
}

std::string LoadError(const std::string& text) {
  const std::string path = WriteYaml(
      ::testing::UnitTest::GetInstance()->current_test_info()->name() + std::string(".yaml"), text);
  try {
    (void)LoadFaceServos(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(ServoTable, LoadsAndSortsByChannel) {
  const std::vector<FaceServo> servos = LoadFaceServos(Testdata("servos_ok.yaml"));
  ASSERT_EQ(servos.size(), 3u);
  EXPECT_EQ(servos[0].joint, "brow_left_joint");
  EXPECT_EQ(servos[1].joint, "brow_right_joint");
  EXPECT_EQ(servos[1].direction, -1);
  EXPECT_DOUBLE_EQ(servos[1].slew_limit, 2.5);
  EXPECT_DOUBLE_EQ(servos[0].slew_limit, 5.0);  // the default
  EXPECT_DOUBLE_EQ(servos[2].upper, 0.35);
  EXPECT_DOUBLE_EQ(servos[2].pwm_at_lower_us, 1500);
  const face_servo_config c = ToFirmwareServo(servos[1]);
  EXPECT_EQ(c.lower, -3000);
  EXPECT_EQ(c.upper, 3000);
  EXPECT_EQ(c.neutral, -500);
  EXPECT_EQ(c.direction, -1);
  EXPECT_EQ(c.slew_limit, 2500);  // 2.5 rad/s = 25000 counts/s = 2500 × 10 counts/s
  EXPECT_EQ(face_servo_config_valid(&c), 0);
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

TEST(ServoTable, RefusesMalformedTablesNamingFileLineAndKey) {
  EXPECT_THAT(LoadError("motors: []\n"), HasSubstr("expected a top-level 'servos:' list"));
  EXPECT_THAT(LoadError("servos:\n  - {id: 0, joint: a, range: [0.2, 0.1], neutral: 0.15, "
                        "direction: 1, pwm_us: [1000, 2000]}\n"),
              HasSubstr(":2: servos[0]: range: expected lo < hi, found [0.2, 0.1]"));
  EXPECT_THAT(LoadError("servos:\n  - {id: 0, joint: a, range: [-0.1, 0.1], neutral: 0.5, "
                        "direction: 1, pwm_us: [1000, 2000]}\n"),
              HasSubstr("neutral: expected a value within the range"));
  EXPECT_THAT(LoadError("servos:\n  - {id: 0, joint: a, range: [-0.1, 0.1], neutral: 0, "
                        "direction: 2, pwm_us: [1000, 2000]}\n"),
              HasSubstr(":2: servos[0].direction: expected 1 or -1, found 2"));
  EXPECT_THAT(LoadError("servos:\n  - {id: 0, joint: a, range: [-0.1, 0.1], neutral: 0, "
                        "direction: 1, pwm_us: [1000, 5000]}\n"),
              HasSubstr("pwm_us: expected pulse widths within 100 .. 3000"));
  EXPECT_THAT(LoadError("servos:\n  - {id: 0, joint: a, range: [-0.1, 0.1], neutral: 0, "
                        "direction: 1, pwm_us: [1000]}\n"),
              HasSubstr("servos[0].pwm_us: expected a list of two numbers"));
  EXPECT_THAT(LoadError("servos:\n  - {id: 0, joint: a, range: [-0.1, nan], neutral: 0, "
                        "direction: 1, pwm_us: [1000, 2000]}\n"),
              HasSubstr("servos[0].range[1]: expected a finite number, found 'nan'"));
  EXPECT_THAT(LoadError("servos:\n  - {id: 0, joint: a, range: [-4, 4], neutral: 0, "
                        "direction: 1, pwm_us: [1000, 2000]}\n"),
              HasSubstr("within ±3.2767"));
  EXPECT_THAT(LoadError("servos:\n  - {id: 0, joint: a, neutral: 0, direction: 1, "
                        "pwm_us: [1000, 2000]}\n"),
              HasSubstr("missing key 'range'"));
  EXPECT_THAT(LoadError("servos:\n  - {id: 0, joint: a, range: [-0.1, 0.1], neutral: 0, "
                        "direction: 1, pwm_us: [1000, 2000], speed: 3}\n"),
              HasSubstr("servos[0].speed: unknown key"));
  EXPECT_THAT(LoadError("servos:\n  - {id: 1, joint: a, range: [-0.1, 0.1], neutral: 0, "
                        "direction: 1, pwm_us: [1000, 2000]}\n"),
              HasSubstr("servos[0].id: expected an integer 0 .. 0"));
  EXPECT_THAT(LoadError("servos:\n"
                        "  - {id: 0, joint: a, range: [-0.1, 0.1], neutral: 0, direction: 1, "
                        "pwm_us: [1000, 2000]}\n"
                        "  - {id: 0, joint: b, range: [-0.1, 0.1], neutral: 0, direction: 1, "
                        "pwm_us: [1000, 2000]}\n"),
              HasSubstr(":3: servos[1].id: id 0 appears twice"));
  EXPECT_THAT(LoadError("servos: [ {id: 0\n"), HasSubstr(".yaml:"));
  try {
    (void)LoadFaceServos("/nonexistent/servos.yaml");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/servos.yaml: cannot read the servo table"));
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
