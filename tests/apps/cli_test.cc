// End-to-end tests of the `rehearse` command line: the binary as a user runs it.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace rehearse::apps {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

struct CliRun {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

CliRun Rehearse(const std::string& arguments) {
  const std::string command =
      std::string(REHEARSE_BINARY_DIR) + "/bin/rehearse " + arguments + " 2>&1";
  CliRun run;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return run;
  std::array<char, 4096> buffer{};
  size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    run.output.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

std::string Examples() { return std::string(REHEARSE_ASSET_DIR) + "/motions/examples"; }

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // One folder per test: CTest runs tests of this fixture in parallel processes.
    dir_ = fs::path(::testing::TempDir()) / "cli_test" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "batch");
  }
  std::string Write(const std::string& name, const std::string& text) {
    const fs::path path = dir_ / name;
    std::ofstream(path) << text;
    return path.string();
  }
  fs::path dir_;
};

TEST_F(CliTest, HelpListsTheCommands) {
  const CliRun run = Rehearse("--help");
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_THAT(run.output, HasSubstr("validate"));
  EXPECT_THAT(run.output, HasSubstr("info"));
  const CliRun validate_help = Rehearse("validate --help");
  EXPECT_EQ(validate_help.exit_code, 0);
  EXPECT_THAT(validate_help.output, HasSubstr("--report"));
  EXPECT_THAT(validate_help.output, HasSubstr("--jobs"));
}

TEST_F(CliTest, UsageErrorsExitWithTwo) {
  EXPECT_EQ(Rehearse("validate --no-such-flag").exit_code, 2);
  EXPECT_EQ(Rehearse("").exit_code, 2);
  const CliRun unknown_check =
      Rehearse("validate --checks joint_speed " + Examples() + "/wave.csv");
  EXPECT_EQ(unknown_check.exit_code, 2);
  EXPECT_THAT(unknown_check.output, HasSubstr("unknown or repeated check 'joint_speed'"));
}

TEST_F(CliTest, InfoPrintsTheBuiltInHumanoid) {
  const CliRun run = Rehearse("info");
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_THAT(run.output, HasSubstr("degrees of freedom 58"));
  EXPECT_THAT(run.output, HasSubstr("left_knee_pitch_joint"));
  EXPECT_THAT(run.output, HasSubstr("R_pinky_intermediate_joint"));
  EXPECT_THAT(run.output, HasSubstr("loader defaulted 0 limit(s)"));
}

TEST_F(CliTest, InfoReportsAMalformedUrdfWithTheFile) {
  const std::string urdf = Write("bad.urdf",
                                 "<robot name='r'><link name='a'/><joint name='j' "
                                 "type='revolute'><parent link='a'/><child link='b'/>"
                                 "<axis xyz='0 0 0'/><limit lower='0' upper='1' effort='1' "
                                 "velocity='1'/></joint><link name='b'><inertial><mass "
                                 "value='1'/><inertia ixx='1' ixy='0' ixz='0' iyy='1' iyz='0' "
                                 "izz='1'/></inertial></link></robot>");
  const CliRun run = Rehearse("info " + urdf);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.output, HasSubstr("bad.urdf:1: <joint name='j'>: axis must be non-zero"));
}

TEST_F(CliTest, ABadFileInABatchIsReportedAndTheRestStillRun) {
  Write("batch/a_still.csv", "time,head_yaw_joint\n0,0\n0.5,0.1\n1.0,0.2\n");
  Write("batch/b_unknown_joint.csv", "time,head_wobble_joint\n0,0\n1,0\n");
  Write("batch/c_past_limit.csv", "time,head_yaw_joint\n0,0\n1,0.5\n2,1.5\n3,1.5\n");
  const std::string report = (dir_ / "report.json").string();
  const CliRun run =
      Rehearse("validate --no-progress --checks joint_position,joint_velocity --report " + report +
               " " + (dir_ / "batch").string());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_THAT(run.output, HasSubstr("b_unknown_joint.csv:1:2: unknown joint 'head_wobble_joint'"));
  EXPECT_THAT(run.output, HasSubstr("1 passed, 1 failed, 1 could not be checked"));
  std::ifstream in(report);
  const nlohmann::json json = nlohmann::json::parse(in);
  ASSERT_EQ(json["motions"].size(), 3u);
  EXPECT_EQ(json["motions"][0]["verdict"], "pass");
  EXPECT_EQ(json["motions"][1]["verdict"], "error");
  EXPECT_EQ(json["motions"][2]["verdict"], "fail");
  EXPECT_EQ(json["motions"][2]["checks"][0]["violations"][0]["subject"], "head_yaw_joint");
  for (const auto& entry : fs::directory_iterator(dir_)) {
    EXPECT_THAT(entry.path().filename().string(), ::testing::Not(HasSubstr(".tmp.")));
  }
}

TEST_F(CliTest, IgnoreUnknownJointsLetsTheMotionThrough) {
  Write("batch/extra.csv", "time,head_yaw_joint,tail_joint\n0,0,0\n1,0.1,0\n");
  const CliRun run =
      Rehearse("validate --no-progress --checks joint_position --ignore-unknown-joints " +
               (dir_ / "batch" / "extra.csv").string());
  EXPECT_EQ(run.exit_code, 0) << run.output;
}

TEST_F(CliTest, ExitCodeOneWhenAMotionFailsAndNoInputIsBad) {
  Write("batch/past_limit.csv", "time,head_yaw_joint\n0,0\n1,0.5\n2,1.5\n3,1.5\n");
  const CliRun run =
      Rehearse("validate --no-progress --checks joint_position " + (dir_ / "batch").string());
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_THAT(run.output, HasSubstr("joint_position at 2.00 s: head_yaw_joint"));
}

TEST_F(CliTest, PrintConfigAndBadConfig) {
  const CliRun print = Rehearse("validate --print-config");
  EXPECT_EQ(print.exit_code, 0);
  EXPECT_THAT(print.output, HasSubstr("physics_replay:"));
  const std::string bad = Write("bad_safety.yaml", "balance:\n  margn: 1\n");
  const CliRun run = Rehearse("validate --config " + bad + " " + Examples() + "/wave.csv");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.output, HasSubstr("bad_safety.yaml:2: key 'balance.margn': unknown key"));
  const std::string override_unknown =
      Write("unknown_joint.yaml", "joint_velocity:\n  overrides: {tail_joint: 2}\n");
  EXPECT_THAT(Rehearse("validate --config " + override_unknown + " " + Examples()).output,
              HasSubstr("unknown_joint.yaml: joint_velocity.overrides: 'tail_joint' is not a "
                        "moving joint of robot 'humanoid58'"));
}

TEST_F(CliTest, ConfigNamingPartsTheRobotLacksIsRefusedBeforeTheBatch) {
  const std::string feet = Write("feet.yaml", "ground:\n  foot_links: [hoof]\n");
  const CliRun run = Rehearse("validate --config " + feet + " " + Examples());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.output, HasSubstr("feet.yaml: ground.foot_links: 'hoof' is not a link"));
  const std::string rate = Write("rate.yaml", "physics_replay:\n  rate_hz: 0\n");
  EXPECT_THAT(Rehearse("validate --config " + rate + " " + Examples()).output,
              HasSubstr("physics_replay.rate_hz: expected a rate > 0 Hz"));
}

TEST_F(CliTest, RetargetWritesATrajectoryTheGateReads) {
  const std::string npy = std::string(REHEARSE_SHARED_DATA_DIR) + "/motions/humanml3d/012314.npy";
  const CliRun missing = Rehearse("retarget " + (dir_ / "none.npy").string() + " -o x.csv");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.output, HasSubstr("none.npy: cannot open"));
  if (!fs::exists(npy)) GTEST_SKIP() << "third-party data absent: " << npy;
  const std::string out = (dir_ / "retargeted.csv").string();
  const std::string report = (dir_ / "retarget.json").string();
  const CliRun run = Rehearse("retarget " + npy + " -o " + out + " --fps 30 --report " + report);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("key-point error: mean"));
  EXPECT_THAT(run.output, HasSubstr("walking"));
  std::ifstream in(report);
  const nlohmann::json json = nlohmann::json::parse(in);
  EXPECT_EQ(json["output_frames"], 254);  // 8.45 s at 30 fps
  EXPECT_EQ(json["joint_map"], "humanml3d");
  const CliRun gate = Rehearse("validate --no-progress --checks joint_position " + out);
  EXPECT_EQ(gate.exit_code, 0) << gate.output;
}

TEST_F(CliTest, RetargetKeepsTheGatesAccelerationLimit) {
  // The same flags everywhere human motion is retargeted.
  for (const char* command : {"retarget", "validate", "play"}) {
    const CliRun help = Rehearse(std::string(command) + " --help");
    for (const char* flag : {"--retarget-config", "--joint-map", "--fps", "--npy-fps", "--sample",
                             "--bvh-scale", "--no-ga", "--seed", "--speed-limit"}) {
      EXPECT_THAT(help.output, HasSubstr(flag)) << command;
    }
  }
  const std::string npy = std::string(REHEARSE_SHARED_DATA_DIR) + "/motions/humanml3d/012314.npy";
  if (!fs::exists(npy)) GTEST_SKIP() << "third-party data absent: " << npy;
  // A stricter gate than the default: the retargeted output must meet it, and does not
  // without the pass (the default limit leaves this clip's arms above 40 rad/s²).
  const std::string strict =
      Write("strict.yaml", "joint_acceleration:\n  default_limit_rad_s2: 40.0\n");
  const std::string out = (dir_ / "strict.csv").string();
  const std::string report = (dir_ / "strict.json").string();
  const CliRun run = Rehearse("retarget " + npy + " -o " + out + " --no-ga --config " + strict +
                              " --report " + report);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("acceleration pass re-solved"));
  std::ifstream in(report);
  const nlohmann::json json = nlohmann::json::parse(in)["acceleration_limit"];
  EXPECT_EQ(json["run"], true);
  EXPECT_GT(json["worst_acceleration_ratio_before"].get<double>(), 1.0);
  EXPECT_LE(json["worst_acceleration_ratio_after"].get<double>(), 1.0);
  const std::string checks =
      " --no-progress --checks joint_position,joint_velocity,"
      "joint_acceleration --config " +
      strict + " ";
  EXPECT_EQ(Rehearse("validate" + checks + out).exit_code, 0);
  const std::string loose = (dir_ / "loose.csv").string();
  ASSERT_EQ(Rehearse("retarget " + npy + " -o " + loose + " --no-ga").exit_code, 0);
  EXPECT_EQ(Rehearse("validate" + checks + loose).exit_code, 1);
  // validate retargets with the limits of its own --config.
  EXPECT_EQ(Rehearse("validate --no-ga" + checks + npy).exit_code, 0);
  EXPECT_EQ(
      Rehearse("retarget " + npy + " -o " + out + " --config " + (dir_ / "missing.yaml").string())
          .exit_code,
      2);
}

std::string Head() { return std::string(REHEARSE_ASSET_DIR) + "/robots/bionic_head25"; }

TEST_F(CliTest, FaceMapsALiveLinkTakeToServosThatValidatePasses) {
  const std::string servos = (dir_ / "servos.csv").string();
  const std::string report = (dir_ / "face.json").string();
  const std::string shown = (dir_ / "shown.csv").string();
  const CliRun run = Rehearse("face " + Head() + "/examples/talking_livelinkface.csv -o " + servos +
                              " --report " + report + " --reconstructed " + shown);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("240 frames"));
  EXPECT_THAT(run.output, HasSubstr("W 25x55 >= 0 fitted with Ceres"));
  EXPECT_THAT(run.output, HasSubstr("left_upper_lid_joint"));
  EXPECT_THAT(run.output, HasSubstr("round trip"));
  std::ifstream in(report);
  const nlohmann::json json = nlohmann::json::parse(in);
  EXPECT_EQ(json["servos"].size(), 25u);
  EXPECT_GT(json["round_trip"]["lse"].get<double>(), 0.0);
  EXPECT_LT(json["round_trip"]["lse"].get<double>(), 0.5);
  // The quick blinks exceed what the lid servos can do: reported, not clamped silently.
  bool lid_event = false;
  for (const auto& e : json["saturation_events"]) lid_event |= e["joint"] == "left_upper_lid_joint";
  EXPECT_TRUE(lid_event);
  // The shown face is a Live Link Face file that reads back in.
  EXPECT_EQ(Rehearse("face " + shown).exit_code, 0);

  // validate recognises the fixed base and passes the joint and self-collision checks.
  const CliRun validate =
      Rehearse("validate --no-progress --robot " + Head() + "/bionic_head25.urdf " + servos);
  EXPECT_EQ(validate.exit_code, 0) << validate.output;
  EXPECT_THAT(validate.output, HasSubstr("checks: joint_position, joint_velocity, "
                                         "joint_acceleration, self_collision\n"));
  EXPECT_THAT(validate.output, HasSubstr("fixed-base robot"));
  EXPECT_THAT(validate.output, HasSubstr("1 passed, 0 failed"));
  const CliRun balance = Rehearse("validate --no-progress --checks balance --robot " + Head() +
                                  "/bionic_head25.urdf " + servos);
  EXPECT_EQ(balance.exit_code, 2);
  EXPECT_THAT(balance.output, HasSubstr("'balance' does not apply to fixed-base robot"));
}

TEST_F(CliTest, FaceServosPastTheirRangeFailTheGate) {
  // The head's joint checks are real: a jaw swung beyond its stop fails joint_position.
  const std::string motion = Write("jaw.csv", "time,jaw_joint\n0,0\n1,0.3\n2,0.6\n3,0.6\n");
  const CliRun run =
      Rehearse("validate --no-progress --robot " + Head() + "/bionic_head25.urdf " + motion);
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_THAT(run.output, HasSubstr("joint_position"));

  // Self-collision runs on the fixed base too: a brow linkage given 3 cm of travel and driven
  // 2 cm down sinks into the eye.
  std::ifstream in(Head() + "/bionic_head25.urdf");
  std::string urdf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t joint = urdf.find("<joint name=\"left_inner_brow_joint\"");
  const size_t limit = urdf.find("<limit", joint);
  urdf.replace(limit, urdf.find("/>", limit) + 2 - limit,
               "<limit lower=\"-0.03\" upper=\"0.03\" velocity=\"0.1\" effort=\"10\"/>");
  const std::string long_brow = Write("long_brow.urdf", urdf);
  const std::string sink = Write("brow.csv", "time,left_inner_brow_joint\n0,0\n1,-0.02\n2,-0.02\n");
  const CliRun collide = Rehearse("validate --no-progress --robot " + long_brow + " " + sink);
  EXPECT_EQ(collide.exit_code, 1) << collide.output;
  EXPECT_THAT(collide.output,
              HasSubstr("self_collision at 1.00 s: left_eye_link|left_inner_brow_link"));
}

TEST_F(CliTest, FaceRefusesMalformedInputWithTheLine) {
  const std::string bad = Write("bad.csv", "time,jawOpen,mouthSmileLeft\n0,0.1,0.2\n0.1,0.2,nan\n");
  const CliRun run = Rehearse("face " + bad);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.output,
              HasSubstr("bad.csv:3:3: column 'mouthSmileLeft': expected a finite number"));
  const CliRun order = Rehearse("face " + bad + " --order alphabetical");
  EXPECT_EQ(order.exit_code, 2);
  EXPECT_THAT(order.output, HasSubstr("--order: unknown blendshape order 'alphabetical'"));
  EXPECT_EQ(Rehearse("face").exit_code, 2);
  const CliRun help = Rehearse("face --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_THAT(help.output, HasSubstr("--order"));
}

TEST_F(CliTest, RetargetGeneticSearchIsSeededAndCanBeTurnedOff) {
  const std::string npy = std::string(REHEARSE_SHARED_DATA_DIR) + "/motions/humanml3d/012314.npy";
  if (!fs::exists(npy)) GTEST_SKIP() << "third-party data absent: " << npy;
  auto read = [](const std::string& path) {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string a = (dir_ / "a.csv").string();
  const std::string b = (dir_ / "b.csv").string();
  const std::string off = (dir_ / "off.csv").string();
  const std::string report = (dir_ / "off.json").string();
  const CliRun run_a = Rehearse("retarget " + npy + " -o " + a + " --seed 5");
  ASSERT_EQ(run_a.exit_code, 0) << run_a.output;
  EXPECT_THAT(run_a.output, HasSubstr("genetic search (seed 5)"));
  EXPECT_THAT(run_a.output, HasSubstr("GA_body"));
  EXPECT_THAT(run_a.output, HasSubstr("GA_wrist"));
  EXPECT_THAT(run_a.output, HasSubstr("IK alone: mean"));
  ASSERT_EQ(Rehearse("retarget " + npy + " -o " + b + " --seed 5").exit_code, 0);
  EXPECT_EQ(read(a), read(b));
  const CliRun run_off = Rehearse("retarget " + npy + " -o " + off + " --no-ga --report " + report);
  ASSERT_EQ(run_off.exit_code, 0) << run_off.output;
  EXPECT_THAT(run_off.output, HasSubstr("genetic search: off"));
  EXPECT_NE(read(a), read(off));
  std::ifstream in(report);
  const nlohmann::json json = nlohmann::json::parse(in);
  EXPECT_EQ(json["ga"]["enabled"], false);
  EXPECT_TRUE(json.contains("speed_limit"));
  // The speed pass keeps the output within the URDF velocity limits: the gate agrees.
  const CliRun gate =
      Rehearse("validate --no-progress --checks joint_position,joint_velocity " + a);
  EXPECT_EQ(gate.exit_code, 0) << gate.output;
  EXPECT_EQ(Rehearse("retarget " + npy + " -o " + off + " --speed-limit 2").exit_code, 2);
}

TEST_F(CliTest, ValidateRetargetsHumanMotionAndABadFileDoesNotStopTheBatch) {
  const fs::path batch = dir_ / "batch";
  std::ofstream(batch / "broken.npy") << "not a numpy file";
  std::ofstream(batch / "broken.bvh") << "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n}\n";
  fs::copy_file(Examples() + "/wave.csv", batch / "wave.csv");
  const std::string npy = std::string(REHEARSE_SHARED_DATA_DIR) + "/motions/humanml3d/012314.npy";
  const bool have_npy = fs::exists(npy);
  if (have_npy) fs::copy_file(npy, batch / "walk.npy");
  const std::string report = (dir_ / "report.json").string();
  const CliRun run = Rehearse("validate --no-progress --checks joint_position,joint_velocity " +
                              batch.string() + " --report " + report);
  EXPECT_EQ(run.exit_code, 2) << run.output;  // the broken files
  EXPECT_THAT(run.output, HasSubstr("broken.npy: not a NumPy .npy file"));
  EXPECT_THAT(run.output, HasSubstr("broken.bvh"));
  std::ifstream in(report);
  const nlohmann::json json = nlohmann::json::parse(in);
  ASSERT_EQ(json["motions"].size(), have_npy ? 4u : 3u);
  bool saw_wave = false;
  for (const nlohmann::json& motion : json["motions"]) {
    const std::string path = motion["path"];
    if (path.find("wave.csv") != std::string::npos) {
      saw_wave = true;
      EXPECT_EQ(motion["verdict"], "pass");
      EXPECT_FALSE(motion.contains("retarget"));
    }
    if (path.find("walk.npy") != std::string::npos) {
      EXPECT_EQ(motion["verdict"], "pass") << motion.dump(2);
      ASSERT_TRUE(motion.contains("retarget"));
      EXPECT_LT(motion["retarget"]["mean_error_m"].get<double>(), 0.05);
      EXPECT_GE(motion["retarget"]["segments"].size(), 2u);
      EXPECT_EQ(motion["retarget"]["ga"]["enabled"], true);
      EXPECT_EQ(motion["retarget"]["ga"]["stages"].size(), 3u);
      EXPECT_EQ(motion["frames"], 170);
    }
    if (path.find("broken") != std::string::npos) {
      EXPECT_EQ(motion["verdict"], "error");
    }
  }
  EXPECT_TRUE(saw_wave);
  if (have_npy) {
    EXPECT_THAT(run.output, HasSubstr("retargeted: err "));
    // --no-ga reaches the retargeting of validate too.
    const CliRun no_ga = Rehearse("validate --no-progress --checks joint_position --no-ga " +
                                  (batch / "walk.npy").string() + " --report " + report);
    EXPECT_EQ(no_ga.exit_code, 0) << no_ga.output;
    std::ifstream again(report);
    EXPECT_EQ(nlohmann::json::parse(again)["motions"][0]["retarget"]["ga"]["enabled"], false);
  }
}

TEST_F(CliTest, RetargetReportsTheHeadAndHandOrientationErrors) {
  const std::string bvh = std::string(REHEARSE_SHARED_DATA_DIR) + "/motions/cmu/131_01.bvh";
  if (!fs::exists(bvh)) GTEST_SKIP() << "third-party data absent: " << bvh;
  // A joint map whose rest pose is malformed is refused with the file and line.
  const std::string bad_map = Write("bad_map.yaml",
                                    "name: rig\njoints: {left_wrist: lw}\nrest_pose_rpy:\n"
                                    "  left_wrist: [0, 0]\n");
  const CliRun refused =
      Rehearse("retarget " + bvh + " -o " + (dir_ / "x.csv").string() + " --joint-map " + bad_map);
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_THAT(refused.output, HasSubstr("bad_map.yaml:4: key 'rest_pose_rpy.left_wrist'"));
  const std::string report = (dir_ / "retarget.json").string();
  const CliRun run =
      Rehearse("retarget " + bvh + " -o " + (dir_ / "out.csv").string() + " --report " + report);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("orientation error head_pitch_link (head, weight 0.30)"));
  EXPECT_THAT(run.output, HasSubstr("orientation error left_wrist_pitch_link (left_wrist"));
  EXPECT_THAT(run.output, HasSubstr("orientation error right_wrist_pitch_link (right_wrist"));
  std::ifstream in(report);
  const nlohmann::json json = nlohmann::json::parse(in);
  ASSERT_EQ(json["orientation_errors"].size(), 3u);
  for (const auto& error : json["orientation_errors"]) {
    EXPECT_GT(error["weight"].get<double>(), 0.0);
    EXPECT_LT(error["mean_deg"].get<double>(), 30.0) << error.dump();
    EXPECT_GE(error["max_deg"].get<double>(), error["mean_deg"].get<double>());
  }
}

}  // namespace
}  // namespace rehearse::apps
