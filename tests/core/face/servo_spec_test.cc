#include "core/face/servo_spec.h"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/core/face/face_fixture.h"

namespace rehearse::core {
namespace {

using ::testing::HasSubstr;

std::string BundledSpecText() {
  std::ifstream in(HeadDir() + "/servos.yaml");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The bundled spec with the first occurrence of `from` replaced by `to`.
std::string Edited(const std::string& from, const std::string& to) {
  std::string text = BundledSpecText();
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

class ServoSpecTest : public FaceFileTest {};

TEST_F(ServoSpecTest, BundledSpecHasTwentyFiveServosInsideTheUrdfLimits) {
  const Head& head = BundledHead();
  ASSERT_EQ(head.spec.size(), 25);
  for (int k = 0; k < 25; ++k) {
    const Servo& servo = head.spec.servos[static_cast<size_t>(k)];
    EXPECT_EQ(servo.id, k);
    const Joint& joint = head.model->joint(head.model->FindJoint(servo.joint));
    EXPECT_GT(servo.lower, joint.lower) << servo.joint;
    EXPECT_LT(servo.upper, joint.upper) << servo.joint;
  }
  EXPECT_EQ(head.spec.servos[0].joint, "neck_yaw_joint");
  EXPECT_EQ(head.model->num_positions(), 25);
}

TEST_F(ServoSpecTest, PulseWidthFollowsTheDirection) {
  Servo servo;
  servo.lower = -0.5;
  servo.upper = 0.5;
  servo.pwm_lower_us = 1000;
  servo.pwm_upper_us = 2000;
  EXPECT_DOUBLE_EQ(PulseWidthUs(servo, -0.5), 1000.0);
  EXPECT_DOUBLE_EQ(PulseWidthUs(servo, 0.25), 1750.0);
  servo.direction = -1;
  EXPECT_DOUBLE_EQ(PulseWidthUs(servo, -0.5), 2000.0);
  EXPECT_DOUBLE_EQ(PulseWidthUs(servo, 0.5), 1000.0);
}

TEST_F(ServoSpecTest, MalformedSpecsAreRefusedWithFileLineAndKey) {
  const Head& head = BundledHead();
  struct Case {
    std::string name, from, to, message;
  };
  const Case cases[] = {
      {"direction.yaml", "direction: 1", "direction: 2",
       "servos[0].direction: expected 1 or -1, found '2'"},
      {"range.yaml", "range: [-0.6, 0.6]", "range: [-0.9, 0.6]",
       "servos[0].range: range [-0.9, 0.6] leaves the URDF limits of 'neck_yaw_joint'"},
      {"inverted.yaml", "range: [-0.6, 0.6]", "range: [0.6, -0.6]",
       "servos[0].range: expected lower < upper"},
      {"neutral.yaml", "neutral: 0", "neutral: 0.7",
       "servos[0].neutral: expected a rest position inside the range"},
      {"joint.yaml", "joint: neck_yaw_joint", "joint: neck_yaw",
       "servos[0].joint: robot 'bionic_head25' has no joint 'neck_yaw'"},
      {"id.yaml", "id: 1\n", "id: 0\n", "servos[1].id: channel 0 given twice"},
      {"pwm.yaml", "pwm_us: [1100, 1900]", "pwm_us: [100, 1900]",
       "servos[0].pwm_us: expected pulse widths within 400..2600 us, found 100"},
      {"number.yaml", "neutral: 0", "neutral: zero",
       "servos[0].neutral: expected a finite number, found 'zero'"},
      {"unknown.yaml", "    neutral: 0\n", "    neutrl: 0\n", "servos[0].neutrl: unknown key"},
  };
  for (const Case& c : cases) {
    const std::string text = Edited(c.from, c.to);
    const size_t at = BundledSpecText().find(c.from);
    const int line =
        static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n')) + 1;
    const std::string path = WriteText(c.name, text);
    EXPECT_THAT(ErrorOf([&] { LoadServoSpec(path, head.model.get()); }),
                HasSubstr(c.name + ":" + std::to_string(line) + ": " + c.message))
        << c.name;
  }
  EXPECT_THAT(ErrorOf([&] {
                LoadServoSpec(WriteText("missing.yaml", Edited("    pwm_us: [1100, 1900]\n", "")),
                              head.model.get());
              }),
              HasSubstr("servos[0]: missing key 'pwm_us'"));
  EXPECT_THAT(ErrorOf([&] { LoadServoSpec(WriteText("top.yaml", "servo:\n  - id: 0\n")); }),
              HasSubstr("top.yaml:1: servo: unknown key (expected 'servos')"));
  // Without the robot the spec is checked on its own: an out-of-URDF range passes.
  EXPECT_NO_THROW(
      LoadServoSpec(WriteText("alone.yaml", Edited("range: [-0.6, 0.6]", "range: [-0.9, 0.6]"))));
  // A spec that leaves a joint of the robot without a servo is refused with the model.
  std::string short_spec = BundledSpecText();
  short_spec = short_spec.substr(0, short_spec.find("  - id: 24"));
  EXPECT_THAT(
      ErrorOf([&] { LoadServoSpec(WriteText("short.yaml", short_spec), head.model.get()); }),
      HasSubstr("has joints no servo drives: right_lower_lip_joint"));
}

TEST_F(ServoSpecTest, TemplatesAreCheckedAgainstTheSpec) {
  const Head& head = BundledHead();
  ASSERT_EQ(head.templates.templates.size(), 25u);
  EXPECT_EQ(head.templates.symmetric_pairs.size(), 9u);
  std::ifstream in(HeadDir() + "/templates.yaml");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  const auto edited = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  struct Case {
    std::string name, text, message;
  };
  const Case cases[] = {
      {"name.yaml", edited("{eyeBlinkLeft: 1}", "{eyeBlinkLft: 1}"),
       "templates[6].blendshapes.eyeBlinkLft: unknown blendshape"},
      {"weight.yaml", edited("{eyeBlinkLeft: 1}", "{eyeBlinkLeft: 1.5}"),
       "templates[6].blendshapes.eyeBlinkLeft: expected a weight in [0, 1]"},
      {"joint.yaml", edited("joint: jaw_joint", "joint: neck_yaw_joint"),
       "templates[16].joint: servo 16 drives 'jaw_joint'"},
      {"at.yaml", edited("at: lower", "at: bottom"), ".at: expected lower or upper"},
      {"neutral_end.yaml",
       edited("    joint: jaw_joint\n    action: \"open the jaw\"\n    at: upper",
              "    joint: jaw_joint\n    action: \"open the jaw\"\n    at: lower"),
       "templates[16].at: the lower end of servo 16 is its neutral position"},
      {"pair.yaml",
       edited("[left_upper_lid_joint, right_upper_lid_joint]",
              "[left_upper_lid_joint, left_upper_lid_joint]"),
       "symmetric_pairs[0]: expected two different servos"},
      {"calibration.yaml", edited("left_upper_lip_joint: 0.002", "left_upper_lip_joint: 0.02"),
       "calibration[0].servos.left_upper_lip_joint: expected a position inside the servo range"},
  };
  for (const Case& c : cases) {
    const std::string path = WriteText(c.name, c.text);
    const std::string error = ErrorOf([&] { LoadMotionTemplates(path, head.spec); });
    EXPECT_THAT(error, HasSubstr(c.name + ":")) << c.name;
    EXPECT_THAT(error, HasSubstr(c.message)) << c.name;
  }
}

}  // namespace
}  // namespace rehearse::core
