// `rehearse run --backend / --face-backend`: a scenario's tracks streamed through the governor
// to the real emulators (`rehearse emulate joints` on UDP loopback, `rehearse emulate face` on a
// pty), as a user runs them. Every child is bounded in time and killed at the end.
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include "tests/apps/child_process.h"

namespace rehearse::apps {
namespace {

namespace fs = std::filesystem;
using testing::Binary;
using testing::Child;
using ::testing::HasSubstr;
using ::testing::Not;
using testing::Rehearse;
using testing::RunResult;

std::string Scenario(const std::string& name) {
  return (fs::path(REHEARSE_ASSET_DIR).parent_path() / "scenarios" / name).string();
}

class RunBackendTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) / "run_backend_test" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  nlohmann::json Report() const {
    std::ifstream in(dir_ / "report.json");
    return nlohmann::json::parse(in);
  }
  fs::path dir_;
};

TEST_F(RunBackendTest, BodyAndFaceStreamAtOnceToTheEmulatorsBesidesTheFiles) {
  Child joints({Binary(), "emulate", "joints", "--listen", "127.0.0.1:0"});
  const std::string port =
      joints.WaitFor(std::regex("listening on udp://127\\.0\\.0\\.1:([0-9]+)"), 20000);
  ASSERT_FALSE(port.empty()) << joints.output();
  Child face({Binary(), "emulate", "face", "--pty"});
  const std::string pty = face.WaitFor(std::regex("^(/dev/pts/[0-9]+)\n"), 20000);
  ASSERT_FALSE(pty.empty()) << face.output();
  ASSERT_FALSE(face.WaitFor(std::regex("Ctrl-C stops"), 5000).empty());
  // The consoling scenario: the humanoid with the head on its neck. Both tracks pass the gate
  // (the face track ramps into and out of its cue), so nothing needs --force. The watchdogs
  // keep a margin over a loaded machine's stalls of one process (see play_command_test.cc).
  const RunResult run =
      Rehearse({"run", Scenario("consoling.yaml"), "-o", dir_.string(), "--no-render",
                "--no-progress", "--backend", "udp://127.0.0.1:" + port, "--face-backend",
                "serial:" + pty, "--watchdog-ms", "1000", "--board-watchdog-ms", "1000"},
               120000);
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output,
              HasSubstr("body: playing on udp://127.0.0.1:" + port + " at 500 Hz in real time"));
  EXPECT_THAT(run.output, HasSubstr("face: playing on serial:" + pty + " at 100 Hz in real time"));
  EXPECT_THAT(run.output, ::testing::ContainsRegex("face track: bionic_head25, [0-9]+ frames, "
                                                   "[0-9.]+ s; safety gate: pass"));
  EXPECT_THAT(run.output, Not(HasSubstr("failed the gate")));
  // The joint emulator answered the commands. On a loaded machine a reply may come too late
  // and count as missing (loopback UDP, two real-time processes on two cores): a few, not more.
  std::smatch link;
  const std::regex link_line("link +([0-9]+) replies, ([0-9]+) missing");
  ASSERT_TRUE(std::regex_search(run.output, link, link_line)) << run.output;
  const long replies = std::stol(link[1].str());
  const long missing = std::stol(link[2].str());
  EXPECT_GT(replies, 5000);
  EXPECT_LE(missing, replies / 100) << link[0].str();
  EXPECT_THAT(run.output, ::testing::ContainsRegex("face link +[1-9][0-9]* telemetry, 0 CRC"));
  // The video is not made, the files are, and the report's path is the last line.
  EXPECT_FALSE(fs::exists(dir_ / "video.mp4"));
  EXPECT_TRUE(fs::exists(dir_ / "face_trajectory.csv"));
  EXPECT_THAT(run.output, HasSubstr((dir_ / "report.json").string() + "\n"));
  const nlohmann::json backends = Report()["backends"];
  ASSERT_EQ(backends.size(), 2u) << backends.dump();
  int64_t face_sent = 0;
  for (const nlohmann::json& b : backends) {
    EXPECT_TRUE(b["finished"].get<bool>()) << b.dump();
    EXPECT_EQ(b["safe_stops"].get<int64_t>(), 0) << b.dump();
    EXPECT_FALSE(b["refused"].get<bool>());
    // Every motion frame of the 12.5-s timeline was played (control_hz 100).
    EXPECT_GE(b["frames_played"].get<int>(), 1250) << b.dump();
    if (b["track"] == "face") face_sent = b["frames_sent"].get<int64_t>();
  }
  EXPECT_EQ(backends[0]["track"], "body");
  EXPECT_EQ(backends[0]["backend"], "udp://127.0.0.1:" + port);
  EXPECT_GT(backends[0]["frames_sent"].get<int64_t>(), 5000);  // 500 Hz for 12.5 s and more
  EXPECT_GT(face_sent, 1250);
  // The devices saw those frames: the board accepted every SET_TARGETS (and the CONFIG
  // records and heartbeats), the joint emulator answered commands.
  face.Signal(SIGTERM);
  EXPECT_EQ(face.Wait(5000), 0);
  std::smatch board;
  ASSERT_TRUE(std::regex_search(face.output(), board,
                                std::regex("host frames ([0-9]+) accepted, 0 CRC errors")))
      << face.output();
  EXPECT_GE(std::stoll(board[1]), face_sent + 26);
  joints.Signal(SIGTERM);
  EXPECT_EQ(joints.Wait(5000), 0);
  EXPECT_THAT(joints.output(), ::testing::ContainsRegex("stopped: [1-9][0-9]* commands"));
}

TEST_F(RunBackendTest, AFailingTrackIsRefusedWithoutForceAndNothingIsStreamed) {
  // A body motion past the head's joint limit, rendered with its violations: the files are
  // written, but the track goes to no device without --force.
  const std::string motion =
      (fs::path(REHEARSE_ASSET_DIR) / "motions" / "examples" / "head_past_limit.csv").string();
  const fs::path scenario = dir_ / "failing.yaml";
  std::ofstream(scenario) << "name: failing\nrobots: [humanoid58]\non_violation: "
                             "render_with_violations\nrates: {control_hz: 50, render_fps: 10}\n"
                             "turns:\n  - motion: {file: "
                          << motion << "}\n";
  const RunResult run = Rehearse({"run", scenario.string(), "-o", dir_.string(), "--no-render",
                                  "--no-progress", "--backend", "sim"},
                                 120000);
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_THAT(run.output, HasSubstr("refused: the body track failed the safety gate"));
  EXPECT_THAT(run.output, Not(HasSubstr("playing on")));
  const nlohmann::json backends = Report()["backends"];
  ASSERT_EQ(backends.size(), 1u);
  EXPECT_TRUE(backends[0]["refused"].get<bool>());
  EXPECT_FALSE(backends[0]["finished"].get<bool>());
  // With --force it plays, within the governor's limits.
  const RunResult forced = Rehearse({"run", scenario.string(), "-o", dir_.string(), "--no-render",
                                     "--no-progress", "--backend", "sim", "--force"},
                                    120000);
  EXPECT_EQ(forced.exit_code, 0) << forced.output;
  EXPECT_THAT(forced.output, HasSubstr("warning: streaming the body track that failed the gate"));
  EXPECT_THAT(forced.output, HasSubstr("body: playing on sim"));
}

TEST_F(RunBackendTest, TheBodyTrackOnSimAndADryRunOfAJointController) {
  const RunResult sim = Rehearse(
      {"run", "-o", dir_.string(), "--no-render", "--no-progress", "--backend", "sim"}, 120000);
  EXPECT_EQ(sim.exit_code, 0) << sim.output;
  EXPECT_THAT(sim.output, HasSubstr("body track: humanoid58, 1001 frames, 10.00 s; safety gate: "
                                    "pass (every turn's motion)"));
  EXPECT_THAT(sim.output, HasSubstr("body: playing on sim at 500 Hz (faster than real time)"));
  EXPECT_THAT(sim.output, HasSubstr("done: 1001/1001 motion frames"));
  const RunResult dry = Rehearse({"run", "-o", dir_.string(), "--no-render", "--no-progress",
                                  "--backend", "udp://127.0.0.1:9", "--backend-dry-run"},
                                 120000);
  EXPECT_EQ(dry.exit_code, 0) << dry.output;
  EXPECT_THAT(dry.output, HasSubstr("body: playing on a dry run of udp://127.0.0.1:9 at 500 Hz"));
  EXPECT_EQ(Report()["backends"][0]["frames_played"].get<int>(), 1001);
}

TEST_F(RunBackendTest, BadBackendFlagsAreUsageErrors) {
  const RunResult bad = Rehearse({"run", "--backend", "tcp://x:1", "-o", dir_.string()});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.output, HasSubstr("--backend: expected sim, udp://HOST:PORT, "
                                    "serial:PATH[?baud=N] or maestro:PATH[?baud=N], found "
                                    "'tcp://x:1'"));
  const RunResult twice = Rehearse({"run", "--backend", "serial:/dev/a", "--face-backend",
                                    "maestro:/dev/b", "-o", dir_.string()});
  EXPECT_EQ(twice.exit_code, 2);
  EXPECT_THAT(twice.output, HasSubstr("--face-backend: the face track already goes to --backend "
                                      "serial:/dev/a"));
  const RunResult devices =
      Rehearse({"run", "--face-backend", "maestro:/dev/b?devices=300", "-o", dir_.string()});
  EXPECT_EQ(devices.exit_code, 2);
  EXPECT_THAT(devices.output, HasSubstr("--face-backend: device 'maestro:/dev/b?devices=300'"));
  // The default scenario has no head: a face device is refused, naming the scenario.
  const RunResult no_head = Rehearse(
      {"run", "--face-backend", "sim", "--no-render", "--no-progress", "-o", dir_.string()},
      120000);
  EXPECT_EQ(no_head.exit_code, 2);
  EXPECT_THAT(no_head.output, HasSubstr("default.yaml: sim: the scenario has no face track"));
}

}  // namespace
}  // namespace rehearse::apps
