// `rehearse play` and `rehearse emulate joints` as a user runs them: the real binary, the real
// emulator process, UDP on 127.0.0.1 with an ephemeral port, signals.
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/apps/child_process.h"

namespace rehearse::apps {
namespace {

namespace fs = std::filesystem;
using testing::Binary;
using testing::Child;
using ::testing::HasSubstr;
using testing::Rehearse;
using testing::RunResult;

std::string Examples() { return std::string(REHEARSE_ASSET_DIR) + "/motions/examples"; }
std::string Arm() {
  // tests/apps/testdata → tests/hardware/joint_controller/testdata (lexically: the first need not
  // exist).
  return (fs::path(REHEARSE_TESTDATA_DIR).parent_path().parent_path() / "hardware" /
          "joint_controller" / "testdata" / "arm3.urdf")
      .string();
}
constexpr const char* kArmChecks = "--checks joint_position,joint_velocity,joint_acceleration";

std::vector<std::string> Split(const std::string& text) {
  std::vector<std::string> words;
  std::string word;
  for (char c : text) {
    if (c == ' ') {
      if (!word.empty()) words.push_back(word);
      word.clear();
    } else {
      word += c;
    }
  }
  if (!word.empty()) words.push_back(word);
  return words;
}

class PlayCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) / "play_command_test" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  // An arm motion `duration_s` long at 50 frames/s.
  std::string ArmMotion(double duration_s) {
    const fs::path path = dir_ / "arm.csv";
    std::ofstream out(path);
    out << "time,shoulder,elbow,slide\n";
    for (int f = 0; f <= static_cast<int>(duration_s * 50); ++f) {
      const double t = f / 50.0;
      out << t << "," << 0.5 * std::sin(t) << "," << -0.3 * std::sin(2 * t) << ",0.02\n";
    }
    return path.string();
  }
  fs::path dir_;
};

TEST_F(PlayCommandTest, HelpAndUsageErrors) {
  const RunResult help = Rehearse({"play", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_THAT(help.output, HasSubstr("--backend"));
  EXPECT_THAT(help.output, HasSubstr("--dry-run"));
  EXPECT_EQ(Rehearse({"play", Examples() + "/wave.csv"}).exit_code, 2);  // no --backend
  const RunResult bad = Rehearse({"play", Examples() + "/wave.csv", "--backend", "tcp://x:1"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.output, HasSubstr("expected sim, udp://HOST:PORT, serial:PATH[?baud=N] or "
                                    "maestro:PATH[?baud=N], found 'tcp://x:1'"));
  const RunResult baud =
      Rehearse({"play", Examples() + "/wave.csv", "--backend", "serial:/dev/x?baud=7"});
  EXPECT_EQ(baud.exit_code, 2);
  EXPECT_THAT(baud.output, HasSubstr("serial:/dev/x?baud=7"));
  const RunResult port = Rehearse({"play", Examples() + "/wave.csv", "--backend", "udp://h:99999"});
  EXPECT_EQ(port.exit_code, 2);
  EXPECT_THAT(port.output, HasSubstr("expected a port 0-65535"));
  const RunResult missing = Rehearse({"play", (dir_ / "none.csv").string(), "--backend", "sim"});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.output, HasSubstr("none.csv: cannot open"));
}

TEST_F(PlayCommandTest, EmulateJointsRefusesBadFlags) {
  EXPECT_EQ(Rehearse({"emulate"}).exit_code, 2);
  const RunResult listen = Rehearse({"emulate", "joints", "--listen", "nonsense"});
  EXPECT_EQ(listen.exit_code, 2);
  EXPECT_THAT(listen.output, HasSubstr("--listen: expected HOST:PORT"));
  const RunResult model =
      Rehearse({"emulate", "joints", "--listen", "127.0.0.1:0", "--model", "spring"});
  EXPECT_EQ(model.exit_code, 2);
  EXPECT_THAT(model.output, HasSubstr("--model: expected first-order or bullet, found 'spring'"));
  // A port this test holds.
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t length = sizeof(address);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)), 0);
  ASSERT_EQ(::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length), 0);
  const std::string held = "127.0.0.1:" + std::to_string(ntohs(address.sin_port));
  const RunResult taken = Rehearse({"emulate", "joints", "--listen", held});
  ::close(fd);
  EXPECT_EQ(taken.exit_code, 2);
  EXPECT_THAT(taken.output, HasSubstr("cannot bind " + held));
}

TEST_F(PlayCommandTest, PlaysAPassingMotionOnSim) {
  const RunResult run = Rehearse({"play", Examples() + "/wave.csv", "--backend", "sim"});
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("safety gate: pass"));
  EXPECT_THAT(run.output, HasSubstr("done: 151/151 motion frames"));
  EXPECT_THAT(run.output, HasSubstr("safe stops     0"));
  EXPECT_THAT(run.output, HasSubstr("late cycles    0"));
}

TEST_F(PlayCommandTest, RefusesAFailingMotionUnlessForced) {
  const std::string motion = Examples() + "/head_past_limit.csv";
  const RunResult refused = Rehearse({"play", motion, "--backend", "sim"});
  EXPECT_EQ(refused.exit_code, 1) << refused.output;
  EXPECT_THAT(refused.output, HasSubstr("safety gate: FAIL: joint_position"));
  EXPECT_THAT(refused.output, HasSubstr("refused"));
  EXPECT_THAT(refused.output, ::testing::Not(HasSubstr("frames sent")));
  const RunResult forced = Rehearse({"play", motion, "--backend", "sim", "--force", "--dry-run"});
  EXPECT_EQ(forced.exit_code, 0) << forced.output;
  EXPECT_THAT(forced.output, HasSubstr("playing on a dry run of sim"));
  // The governor held the head inside its limits.
  EXPECT_THAT(forced.output, ::testing::ContainsRegex("limited +[1-9][0-9]* position clamps"));
}

TEST_F(PlayCommandTest, RetargetsHumanMotionBeforeTheGate) {
  const std::string npy = std::string(REHEARSE_SHARED_DATA_DIR) + "/motions/humanml3d/012314.npy";
  if (!std::filesystem::exists(npy)) GTEST_SKIP() << "third-party data absent: " << npy;
  const RunResult run = Rehearse({"play", npy, "--backend", "sim", "--dry-run", "--checks",
                                  "joint_position,joint_velocity", "--no-progress"});
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("retargeted: err "));
  EXPECT_THAT(run.output, HasSubstr("playing on a dry run of sim"));
  // A human motion file that is not one is refused as bad input, naming the file.
  const std::string bad = (dir_ / "broken.bvh").string();
  std::ofstream(bad) << "HIERARCHY\nROOT hips\n";
  const RunResult refused = Rehearse({"play", bad, "--backend", "sim", "--dry-run"});
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_THAT(refused.output, HasSubstr("broken.bvh"));
}

TEST_F(PlayCommandTest, DryRunOfUdpOpensNoDevice) {
  // Nothing listens on port 9 of loopback (discard); a dry run never sends there.
  const RunResult run =
      Rehearse({"play", ArmMotion(0.5), "--backend", "udp://127.0.0.1:9", "--robot", Arm(),
                "--dry-run", "--checks", "joint_position,joint_velocity,joint_acceleration"});
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("playing on a dry run of udp://127.0.0.1:9"));
  EXPECT_THAT(run.output, ::testing::Not(HasSubstr("link ")));
}

TEST_F(PlayCommandTest, PlaysThroughTheJointEmulatorProcess) {
  Child emulator({Binary(), "emulate", "joints", "--listen", "127.0.0.1:0", "--robot", Arm(),
                  "--model", "bullet"});
  const std::string port =
      emulator.WaitFor(std::regex("listening on udp://127\\.0\\.0\\.1:([0-9]+)"), 10000);
  ASSERT_FALSE(port.empty()) << emulator.output();
  std::vector<std::string> args = {
      "play",    ArmMotion(1.0), "--backend",     "udp://127.0.0.1:" + port,
      "--robot", Arm(),          "--watchdog-ms", "500"};
  for (const std::string& w : Split(kArmChecks)) args.push_back(w);
  const RunResult run = Rehearse(args);
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("in real time"));
  EXPECT_THAT(run.output, ::testing::ContainsRegex("link +[1-9][0-9]* replies"));
  EXPECT_THAT(run.output, HasSubstr("safe stops     0"));
  emulator.Signal(SIGTERM);
  EXPECT_EQ(emulator.Wait(5000), 0);
  EXPECT_THAT(emulator.output(), ::testing::ContainsRegex("stopped: [1-9][0-9]* commands"));
}

TEST_F(PlayCommandTest, NoDeviceIsAClearError) {
  std::vector<std::string> args = {"play",    ArmMotion(0.5), "--backend", "udp://127.0.0.1:9",
                                   "--robot", Arm()};
  for (const std::string& w : Split(kArmChecks)) args.push_back(w);
  const RunResult run = Rehearse(args);
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_THAT(run.output, HasSubstr("cannot start udp://127.0.0.1:9"));
}

TEST_F(PlayCommandTest, SigintStopsSafely) {
  std::vector<std::string> args = {Binary(), "play",       ArmMotion(20.0), "--backend",
                                   "sim",    "--realtime", "--robot",       Arm()};
  for (const std::string& w : Split(kArmChecks)) args.push_back(w);
  Child play(args);
  ASSERT_FALSE(play.WaitFor(std::regex("playing on sim"), 20000).empty()) << play.output();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  play.Signal(SIGINT);
  EXPECT_EQ(play.Wait(10000), 1);
  EXPECT_THAT(play.output(), HasSubstr("safe stops     1 (requested)"));
  EXPECT_THAT(play.output(), HasSubstr("stopped: "));
}

// --- Face inputs on the face-board backends -------------------------------------------------

std::string HeadExample() {
  return std::string(REHEARSE_ASSET_DIR) +
         "/robots/bionic_head25/examples/talking_livelinkface.csv";
}

class PlayFaceTest : public PlayCommandTest {
 protected:
  // The servo trajectory `rehearse face` writes for the example performance.
  std::string FaceTrajectory() {
    const std::string path = (dir_ / "face.csv").string();
    const RunResult face = Rehearse({"face", HeadExample(), "-o", path});
    EXPECT_EQ(face.exit_code, 0) << face.output;
    return path;
  }
};

TEST_F(PlayFaceTest, AFaceTrajectoryPlaysThroughTheEmulatedBoardProcess) {
  const std::string motion = FaceTrajectory();
  Child emulator({Binary(), "emulate", "face", "--pty"});
  const std::string pty = emulator.WaitFor(std::regex("^(/dev/pts/[0-9]+)\n"), 10000);
  ASSERT_FALSE(pty.empty()) << emulator.output();
  ASSERT_FALSE(emulator.WaitFor(std::regex("Ctrl-C stops"), 5000).empty());
  // Two processes: the emulator's being descheduled is no host silence to the board (it reads
  // what waited before it judges), but this play process stalling alone is, and the emulator
  // stalling alone starves the telemetry the governor watches (seen > 100 ms on the loaded
  // 2-core VM). Both watchdogs keep a margin over such stalls: 1 s.
  const RunResult play =
      Rehearse({"play", motion, "--backend", "serial:" + pty, "--no-progress", "--hold", "0.2",
                "--watchdog-ms", "1000", "--board-watchdog-ms", "1000"});
  EXPECT_EQ(play.exit_code, 0) << play.output;
  EXPECT_THAT(play.output, HasSubstr("robot bionic_head25 (25 DoF)"));
  EXPECT_THAT(play.output, HasSubstr("safety gate: pass"));
  EXPECT_THAT(play.output, HasSubstr("playing on serial:" + pty + " at 100 Hz in real time"));
  EXPECT_THAT(play.output, HasSubstr("done: 240/240 motion frames"));
  EXPECT_THAT(play.output, HasSubstr("face link"));
  EXPECT_THAT(play.output, HasSubstr(" 0 CRC errors"));
  EXPECT_THAT(play.output, HasSubstr("safe stops     0"));
  std::smatch sent;
  ASSERT_TRUE(std::regex_search(play.output, sent, std::regex("frames sent +([0-9]+)")));
  const long frames = std::stol(sent[1]);
  EXPECT_GT(frames, 400);  // 4 s at 100 Hz, plus the ramp-in and the hold
  emulator.Signal(SIGTERM);
  EXPECT_EQ(emulator.Wait(5000), 0);
  // The board accepted every SET_TARGETS, plus the CONFIG records and the heartbeats.
  std::smatch board;
  ASSERT_TRUE(std::regex_search(emulator.output(), board,
                                std::regex("host frames ([0-9]+) accepted, 0 CRC errors")))
      << emulator.output();
  EXPECT_GE(std::stol(board[1]), frames + 26);
}

TEST_F(PlayFaceTest, AnUnpluggedBoardEndsInASafeStop) {
  const std::string motion = FaceTrajectory();
  // The emulator counts from its own start, and the 4-s motion plays after play's start-up
  // and gate: 2.5 s pulls the cable mid-motion even when a loaded machine delays play's open.
  Child emulator({Binary(), "emulate", "face", "--pty", "--disconnect-after", "2.5"});
  const std::string pty = emulator.WaitFor(std::regex("^(/dev/pts/[0-9]+)\n"), 10000);
  ASSERT_FALSE(pty.empty()) << emulator.output();
  const RunResult play = Rehearse({"play", motion, "--backend", "serial:" + pty, "--no-progress"});
  EXPECT_EQ(play.exit_code, 1) << play.output;
  EXPECT_THAT(play.output, HasSubstr("stopped:"));
  EXPECT_THAT(play.output, HasSubstr("safe stops     1 (device fault)"));
  EXPECT_EQ(emulator.Wait(5000), 0);
}

TEST_F(PlayFaceTest, BlendshapesAreMappedFirstAndADryRunOpensNoDevice) {
  const RunResult dry = Rehearse({"play", HeadExample(), "--backend", "serial:/nonexistent/ttyACM0",
                                  "--dry-run", "--no-progress"});
  EXPECT_EQ(dry.exit_code, 0) << dry.output;
  EXPECT_THAT(dry.output, HasSubstr("mapped to 25 servos"));
  EXPECT_THAT(dry.output, HasSubstr("robot bionic_head25"));
  EXPECT_THAT(dry.output, HasSubstr("safety gate: pass"));
  EXPECT_THAT(dry.output,
              HasSubstr("playing on a dry run of serial:/nonexistent/ttyACM0 at 100 Hz"));
  EXPECT_THAT(dry.output, HasSubstr("done: "));
  const RunResult maestro_dry =
      Rehearse({"play", HeadExample(), "--backend", "maestro:/nonexistent/ttyACM0", "--dry-run",
                "--no-progress"});
  EXPECT_EQ(maestro_dry.exit_code, 0) << maestro_dry.output;
}

TEST_F(PlayFaceTest, AFaceInputPlaysOnTheSimulatedHead) {
  const RunResult sim =
      Rehearse({"play", FaceTrajectory(), "--backend", "sim", "--no-progress", "--hold", "0.1"});
  EXPECT_EQ(sim.exit_code, 0) << sim.output;
  EXPECT_THAT(sim.output, HasSubstr("robot bionic_head25 (25 DoF)"));
  EXPECT_THAT(sim.output, HasSubstr("safety gate: pass (4 checks"));  // the fixed-base checks
  EXPECT_THAT(sim.output, HasSubstr("done: 240/240 motion frames"));
  EXPECT_THAT(sim.output, HasSubstr("safe stops     0"));
  // A check that needs a floor does not apply to the bolted head.
  const RunResult ground = Rehearse(
      {"play", FaceTrajectory(), "--backend", "sim", "--checks", "ground", "--no-progress"});
  EXPECT_EQ(ground.exit_code, 2);
  EXPECT_THAT(ground.output, HasSubstr("does not apply to fixed-base robot"));
}

TEST_F(PlayFaceTest, DeviceErrorsAreClear) {
  const std::string motion = FaceTrajectory();
  const RunResult missing =
      Rehearse({"play", motion, "--backend", "serial:/nonexistent/ttyACM0", "--no-progress"});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.output, HasSubstr("cannot start serial:/nonexistent/ttyACM0"));
  EXPECT_THAT(missing.output, HasSubstr("/nonexistent/ttyACM0"));
  // The head has 25 servos; the largest Maestro 24 channels.
  const RunResult maestro =
      Rehearse({"play", motion, "--backend", "maestro:/nonexistent/ttyACM0", "--no-progress"});
  EXPECT_EQ(maestro.exit_code, 2);
  EXPECT_THAT(maestro.output, HasSubstr("at most 24 channels; the servo table has 25 servos"));
  // A humanoid motion on the face board: its joints are not the head's.
  const RunResult body =
      Rehearse({"play", Examples() + "/wave.csv", "--backend", "serial:/nonexistent/ttyACM0"});
  EXPECT_EQ(body.exit_code, 2);
}

}  // namespace
}  // namespace rehearse::apps
