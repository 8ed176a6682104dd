// End-to-end tests of `rehearse run`: the binary on small scenarios written per test.
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/trajectory/joint_trajectory.h"
#include "sim/video/media_probe.h"
#include "sim/video/png.h"

namespace rehearse::apps {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ::testing::HasSubstr;

struct CommandRun {
  int exit_code = -1;
  std::string output;
};

CommandRun Rehearse(const std::string& arguments) {
  const std::string command =
      std::string(REHEARSE_BINARY_DIR) + "/bin/rehearse " + arguments + " 2>&1";
  CommandRun run;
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

std::string ReadAll(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::stringstream bytes;
  bytes << file.rdbuf();
  return bytes.str();
}

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream file(path);
  file << text;
}

// A 2-s scenario at 160x120 and 10 fps: a short spoken answer with a nod.
constexpr const char* kTinyScenario = R"(name: tiny
robots: [humanoid58]
random_seed: 3
duration_s: 2
rates: {control_hz: 50, render_fps: 10}
resolution: [160, 120]
timing: {lead_in_s: 0.1, tail_s: 0.1, response_delay_s: 0.1}
turns:
  - speech: "Hi."
    motion: {clip: nod}
)";

class RunCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) / "run_command_test" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  fs::path dir_;
};

TEST_F(RunCommandTest, WritesVideoReportTrajectoryAndSpeech) {
  WriteText(dir_ / "tiny.yaml", kTinyScenario);
  const fs::path out = dir_ / "out";
  const CommandRun run =
      Rehearse("run " + (dir_ / "tiny.yaml").string() + " -o " + out.string() + " --no-progress");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  // The last line is the video's path.
  EXPECT_THAT(run.output, ::testing::EndsWith((out / "video.mp4").string() + "\n"));

  const json report = json::parse(ReadAll(out / "report.json"));
  EXPECT_EQ(report["scenario"]["name"], "tiny");
  const double duration_s = report["duration_s"];
  EXPECT_GE(duration_s, 2.0);
  ASSERT_EQ(report["turns"].size(), 1u);
  const json& turn = report["turns"][0];
  EXPECT_TRUE(turn["speech_synthesised"]);
  EXPECT_GT(turn["speech_s"].get<double>(), 0.1);
  EXPECT_NEAR(turn["motion_s"].get<double>(), 2.0, 0.05) << "the nod clip lasts 2 s";
  EXPECT_NEAR(turn["T_i_s"].get<double>(),
              std::max(turn["speech_s"].get<double>(), turn["motion_s"].get<double>()), 1e-9)
      << "no user line: T_i = max(speech, motion)";
  EXPECT_TRUE(turn["verdict"]["passed"]);
  EXPECT_FALSE(turn["verdict"]["checks"].empty());
  EXPECT_TRUE(report["all_motions_passed"]);
  EXPECT_TRUE(report["playback"]["finished"]);
  EXPECT_EQ(report["playback"]["backend"], "sim");
  for (const char* stage : {"load_s", "speech_s", "gate_s", "timeline_s", "play_s", "render_s",
                            "encode_s", "total_s"}) {
    EXPECT_TRUE(report["timings_s"].contains(stage)) << stage;
  }
  const int frames = report["video"]["frames"];
  EXPECT_EQ(frames, static_cast<int>(std::lround(duration_s * 10)));
  EXPECT_GT(report["video"]["render_encode_fps"].get<double>(), 0.0);

  const sim::MediaInfo media = sim::ProbeMedia((out / "video.mp4").string());
  EXPECT_EQ(media.video_codec, "h264");
  EXPECT_EQ(media.width, 160);
  EXPECT_EQ(media.height, 120);
  EXPECT_EQ(media.video_frames, frames);
  EXPECT_NEAR(media.fps, 10.0, 1e-6);
  EXPECT_TRUE(media.has_audio);
  EXPECT_EQ(media.audio_codec, "aac");

  // The played body track: every frame of the timeline, the nod visible in the head pitch.
  const core::JointTrajectory played = core::ReadTrajectoryCsv((out / "trajectory.csv").string());
  EXPECT_EQ(played.num_frames(), static_cast<int>(std::lround(duration_s * 50)) + 1);
  const auto pitch =
      std::find(played.joint_names.begin(), played.joint_names.end(), "head_pitch_joint") -
      played.joint_names.begin();
  ASSERT_LT(pitch, played.num_joints());
  EXPECT_GT(played.positions.col(pitch).maxCoeff(), 0.25) << "the nod reaches 0.35 rad";
  const CommandRun validate = Rehearse("validate " + (out / "trajectory.csv").string());
  EXPECT_EQ(validate.exit_code, 0) << validate.output;

  const std::string wav = ReadAll(out / "speech.wav");
  ASSERT_GT(wav.size(), 44u);
  EXPECT_EQ(wav.substr(0, 4), "RIFF");
  // 16-bit mono at 22050 Hz over the whole timeline.
  EXPECT_NEAR(static_cast<double>(wav.size() - 44) / 2 / 22050, duration_s, 0.05);
}

TEST_F(RunCommandTest, SameScenarioTwiceGivesTheSameTrackVerdictsAndStill) {
  WriteText(dir_ / "tiny.yaml", kTinyScenario);
  std::string trajectory[2], still[2];
  json verdict[2];
  for (int k = 0; k < 2; ++k) {
    const fs::path out = dir_ / ("out" + std::to_string(k));
    const CommandRun run = Rehearse("run " + (dir_ / "tiny.yaml").string() + " -o " + out.string() +
                                    " --no-video --still 0.9 --no-progress");
    ASSERT_EQ(run.exit_code, 0) << run.output;
    trajectory[k] = ReadAll(out / "trajectory.csv");
    still[k] = ReadAll(out / "still.png");
    verdict[k] = json::parse(ReadAll(out / "report.json"))["turns"][0]["verdict"];
    for (json& check : verdict[k]["checks"]) check.erase("seconds");
    verdict[k].erase("seconds");
    EXPECT_FALSE(fs::exists(out / "video.mp4")) << "--no-video";
  }
  EXPECT_FALSE(trajectory[0].empty());
  EXPECT_EQ(trajectory[0], trajectory[1]);
  EXPECT_EQ(still[0].substr(1, 3), "PNG");
  EXPECT_EQ(std::hash<std::string>{}(still[0]), std::hash<std::string>{}(still[1]));
  EXPECT_EQ(verdict[0], verdict[1]);
}

TEST_F(RunCommandTest, MalformedScenarioExitsWith2NamingTheKey) {
  std::string text = kTinyScenario;
  text.replace(text.find("resolution: [160, 120]"), 22, "resolution: [161, 120]");
  WriteText(dir_ / "bad.yaml", text);
  const CommandRun run = Rehearse("run " + (dir_ / "bad.yaml").string() + " -o " +
                                  (dir_ / "out").string() + " --no-progress");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_THAT(run.output, HasSubstr("bad.yaml"));
  EXPECT_THAT(run.output, HasSubstr("resolution"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / "report.json"));

  const CommandRun missing = Rehearse("run " + (dir_ / "absent.yaml").string() + " --no-progress");
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_THAT(missing.output, HasSubstr("absent.yaml"));
}

TEST_F(RunCommandTest, AFailingMotionIsReportedAndSkipped) {
  // The head pitched to 1.2 rad, past its 0.79-rad limit.
  WriteText(dir_ / "too_far.csv", "time,head_pitch_joint\n0,0\n0.5,0.6\n1.0,1.2\n1.5,0.6\n2.0,0\n");
  std::string text = kTinyScenario;
  text.replace(text.find("{clip: nod}"), 11, "{file: too_far.csv}");
  text += "on_violation: skip\n";
  WriteText(dir_ / "failing.yaml", text);
  const fs::path out = dir_ / "out";
  const CommandRun run = Rehearse("run " + (dir_ / "failing.yaml").string() + " -o " +
                                  out.string() + " --no-video --no-progress");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("FAILS the safety gate"));
  EXPECT_THAT(run.output, HasSubstr("joint_position"));
  const json report = json::parse(ReadAll(out / "report.json"));
  const json& turn = report["turns"][0];
  EXPECT_FALSE(turn["verdict"]["passed"]);
  EXPECT_TRUE(turn["motion_skipped"]);
  EXPECT_FALSE(report["all_motions_passed"]);
  bool found = false;
  for (const json& check : turn["verdict"]["checks"]) {
    for (const json& v : check["violations"]) {
      found = found || (v["check"] == "joint_position" && v["subject"] == "head_pitch_joint");
    }
  }
  EXPECT_TRUE(found) << turn["verdict"].dump(2);
  // Not played: the head stays where the robot stands.
  const core::JointTrajectory played = core::ReadTrajectoryCsv((out / "trajectory.csv").string());
  const auto pitch =
      std::find(played.joint_names.begin(), played.joint_names.end(), "head_pitch_joint") -
      played.joint_names.begin();
  ASSERT_LT(pitch, played.num_joints());
  EXPECT_LT(played.positions.col(pitch).cwiseAbs().maxCoeff(), 0.05);
}

// Pixels clearly red (the tint of violating links and the verdict text).
int RedPixels(const sim::Image& image) {
  int red = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const auto p = image.Pixel(x, y);
      red += (p[0] > p[1] + 60 && p[0] > p[2] + 60) ? 1 : 0;
    }
  }
  return red;
}

TEST_F(RunCommandTest, AFailingMotionRenderedWithViolationsIsTintedWhereItHappens) {
  WriteText(dir_ / "too_far.csv", "time,head_pitch_joint\n0,0\n0.5,0.6\n1.0,1.2\n1.5,0.6\n2.0,0\n");
  std::string text = kTinyScenario;
  text.replace(text.find("{clip: nod}"), 11, "{file: too_far.csv}");
  text.replace(text.find("resolution: [160, 120]"), 22, "resolution: [320, 240]");
  const std::string skip_text = text + "on_violation: skip\n";
  text += "on_violation: render_with_violations\n";
  WriteText(dir_ / "shown.yaml", text);
  WriteText(dir_ / "skipped.yaml", skip_text);
  // The head is past its limit around 1 s into the motion, not at its start.
  for (const char* t : {"1.1", "0.05"}) {
    const CommandRun shown =
        Rehearse("run " + (dir_ / "shown.yaml").string() + " -o " + (dir_ / "shown").string() +
                 " --no-video --still " + t + " --no-progress");
    ASSERT_EQ(shown.exit_code, 0) << shown.output;
    EXPECT_THAT(shown.output, HasSubstr("rendered with its violations shown"));
    const CommandRun skipped =
        Rehearse("run " + (dir_ / "skipped.yaml").string() + " -o " + (dir_ / "skipped").string() +
                 " --no-video --still " + t + " --no-progress");
    ASSERT_EQ(skipped.exit_code, 0) << skipped.output;
    const int red_shown = RedPixels(sim::ReadPng((dir_ / "shown" / "still.png").string()));
    const int red_skipped = RedPixels(sim::ReadPng((dir_ / "skipped" / "still.png").string()));
    if (std::string(t) == "1.1") {
      EXPECT_GT(red_shown, red_skipped + 300) << "the head tinted red at " << t << " s";
    } else {
      EXPECT_LT(red_shown, red_skipped + 20) << "nothing tinted before the violation";
    }
  }
  const json report = json::parse(ReadAll(dir_ / "shown" / "report.json"));
  EXPECT_FALSE(report["turns"][0]["verdict"]["passed"]);
  EXPECT_FALSE(report["turns"][0]["motion_skipped"]);
  EXPECT_TRUE(report["turns"][0]["rendered_with_violations"]);
}

TEST_F(RunCommandTest, MapsTheFaceOntoTheHeadMountedOnTheHumanoid) {
  fs::copy_file(
      fs::path(REHEARSE_ASSET_DIR).parent_path() / "scenarios" / "data" / "consoling_face.csv",
      dir_ / "face.csv");
  std::string text = kTinyScenario;
  text.replace(text.find("robots: [humanoid58]"), 20, "robots: [humanoid58, bionic_head25]");
  text += "    face: {blendshapes: face.csv}\n";
  WriteText(dir_ / "face.yaml", text);
  const fs::path out = dir_ / "out";
  const CommandRun run = Rehearse("run " + (dir_ / "face.yaml").string() + " -o " + out.string() +
                                  " --no-video --still 1.0 --no-progress");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const json report = json::parse(ReadAll(out / "report.json"));
  ASSERT_EQ(report["face"].size(), 1u);
  EXPECT_EQ(report["face"][0]["frames"], 401)
      << "8 s of Live Link Face (30 frames/s) mapped at the 50-Hz control rate";
  EXPECT_TRUE(report["face_verdict"]["passed"].get<bool>()) << report["face_verdict"].dump();
  EXPECT_NEAR(report["face"][0]["duration_s"].get<double>(), 8.0, 1e-6);
  const core::JointTrajectory face =
      core::ReadTrajectoryCsv((out / "face_trajectory.csv").string());
  EXPECT_EQ(face.num_joints(), 25) << "the bionic head's servos";
  double range = 0.0;
  for (int j = 0; j < face.num_joints(); ++j) {
    range = std::max(range, face.positions.col(j).maxCoeff() - face.positions.col(j).minCoeff());
  }
  EXPECT_GT(range, 0.05) << "the face moves during the answer";
  EXPECT_EQ(sim::ReadPng((out / "still.png").string()).width, 160);
}

// --backend itself is tested in run_backend_test.cc; here: nobody listening is a clear error.
TEST_F(RunCommandTest, BackendWithoutADeviceIsAClearError) {
  WriteText(dir_ / "tiny.yaml", kTinyScenario);
  const CommandRun run = Rehearse("run " + (dir_ / "tiny.yaml").string() + " -o " +
                                  (dir_ / "out").string() + " --backend udp://127.0.0.1:9");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_THAT(run.output, HasSubstr("cannot start udp://127.0.0.1:9"));
}

}  // namespace
}  // namespace rehearse::apps
