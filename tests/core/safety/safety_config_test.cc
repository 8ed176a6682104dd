#include "core/safety/safety_config.h"

#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace rehearse::core {
namespace {

using ::testing::HasSubstr;

std::string WriteTemp(const std::string& name, const std::string& text) {
  // Named after the test too: CTest runs these tests in parallel processes.
  const std::string path = ::testing::TempDir() + "/" +
                           ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" +
                           name;
  std::ofstream(path) << text;
  return path;
}

std::string LoadError(const std::string& text) {
  try {
    LoadSafetyConfig(WriteTemp("bad_safety.yaml", text));
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a refusal of:\n" << text;
  return {};
}

TEST(SafetyConfigTest, ShippedFileEqualsTheBuiltInDefaults) {
  const std::string shipped = std::string(REHEARSE_ASSET_DIR) + "/config/safety.yaml";
  ASSERT_TRUE(std::filesystem::exists(shipped)) << shipped;
  EXPECT_EQ(SafetyConfigToYaml(LoadSafetyConfig(shipped)), SafetyConfigToYaml(SafetyConfig{}));
}

TEST(SafetyConfigTest, OverridesASubsetAndKeepsTheRest) {
  const SafetyConfig config = LoadSafetyConfig(WriteTemp("partial.yaml",
                                                         "joint_velocity:\n"
                                                         "  limit_scale: 0.8\n"
                                                         "  overrides: {left_knee_pitch_joint: 3}\n"
                                                         "physics_replay:\n"
                                                         "  lock_fingers: false\n"));
  EXPECT_DOUBLE_EQ(config.joint_velocity.limit_scale, 0.8);
  EXPECT_DOUBLE_EQ(config.joint_velocity.overrides.at("left_knee_pitch_joint"), 3.0);
  EXPECT_FALSE(config.physics_replay.lock_fingers);
  EXPECT_DOUBLE_EQ(config.physics_replay.max_tilt_rad, SafetyConfig{}.physics_replay.max_tilt_rad);
}

TEST(SafetyConfigTest, RoundTripsThroughYaml) {
  SafetyConfig config;
  config.self_collision.allowed_pairs = {"a|b", "c|d"};
  config.ground.foot_links = {"left_foot"};
  config.physics_replay.solver_iterations = 7;
  const std::string path = WriteTemp("round_trip.yaml", SafetyConfigToYaml(config));
  EXPECT_EQ(SafetyConfigToYaml(LoadSafetyConfig(path)), SafetyConfigToYaml(config));
}

TEST(SafetyConfigTest, RefusesUnknownSectionAndKeyWithLine) {
  EXPECT_THAT(LoadError("joint_speed:\n  limit_scale: 1\n"),
              HasSubstr("bad_safety.yaml:1: key 'joint_speed': unknown section"));
  EXPECT_THAT(LoadError("balance:\n  margin_m: 0.01\n  margn: 2\n"),
              HasSubstr("bad_safety.yaml:3: key 'balance.margn': unknown key"));
}

TEST(SafetyConfigTest, RefusesWrongTypes) {
  EXPECT_THAT(LoadError("balance:\n  margin_m: wide\n"),
              HasSubstr("key 'balance.margin_m': expected a finite number, found 'wide'"));
  EXPECT_THAT(LoadError("physics_replay:\n  lock_fingers: maybe\n"),
              HasSubstr("expected true or false, found 'maybe'"));
  EXPECT_THAT(LoadError("physics_replay:\n  solver_iterations: 2.5\n"),
              HasSubstr("expected an integer"));
  EXPECT_THAT(LoadError("ground:\n  foot_links: left_foot\n"), HasSubstr("expected a list"));
  EXPECT_THAT(LoadError("joint_position:\n  margin_rad: .nan\n"), HasSubstr("finite number"));
}

TEST(SafetyConfigTest, RefusesMissingFile) {
  EXPECT_THROW(LoadSafetyConfig("/nonexistent/safety.yaml"), std::runtime_error);
}

}  // namespace
}  // namespace rehearse::core
