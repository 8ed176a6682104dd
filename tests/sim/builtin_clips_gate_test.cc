// Every built-in gesture clip and every shipped scenario's body track passes the whole safety
// gate (sim/checks.h MakeAllChecks: joint limits, speed, acceleration, ground, balance,
// self-collision, physics replay).
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/behaviour/clip.h"
#include "core/behaviour/compose.h"
#include "core/behaviour/scenario.h"
#include "core/behaviour/timeline.h"
#include "core/robot/urdf_loader.h"
#include "core/safety/gate.h"
#include "sim/checks.h"

namespace rehearse::sim {
namespace {

namespace fs = std::filesystem;

const core::RobotModel& Humanoid() {
  static const auto model =
      core::LoadRobotModel(std::string(REHEARSE_ASSET_DIR) + "/robots/humanoid58/humanoid58.urdf")
          .model;
  return *model;
}

const core::Gate& FullGate() {
  static const core::Gate gate(MakeAllChecks(core::SafetyConfig{}));
  return gate;
}

// Gates a trajectory and returns "" on a pass, else every violation, one per line.
std::string Violations(const core::JointTrajectory& trajectory) {
  const core::BoundTrajectory bound = core::BindTrajectory(trajectory, Humanoid());
  const core::Verdict verdict = FullGate().Run({Humanoid(), bound});
  EXPECT_EQ(verdict.checks.size(), AllCheckNames().size());
  std::string text;
  for (const core::CheckOutcome& outcome : verdict.checks) {
    for (const core::Violation& v : outcome.violations) {
      text += v.check + " at " + std::to_string(v.time_s) + " s: " + v.subject + " " + v.what +
              " " + std::to_string(v.value) + " (limit " + std::to_string(v.limit) + ")\n";
    }
  }
  EXPECT_EQ(verdict.passed, text.empty());
  return text;
}

std::vector<std::string> ClipNames() {
  std::vector<std::string> names;
  const core::ClipLibrary library;
  for (const core::Clip& clip : library.clips()) names.push_back(clip.name);
  return names;
}

class BuiltInClipGateTest : public ::testing::TestWithParam<std::string> {};

// At the rate `rehearse clips` writes (30 fps), and at the scenarios' control rate (100 Hz)
// after a second of standing: the replay of a free-standing robot is sensitive to the state a
// gesture starts from, so a clip must pass from more than one.
TEST_P(BuiltInClipGateTest, PassesTheWholeGate) {
  const core::ClipLibrary library;
  const core::Clip& clip = library.Get(GetParam());
  EXPECT_EQ(Violations(core::SampleClip(clip, Humanoid(), 30.0)), "");
  EXPECT_EQ(Violations(core::ComposeClips({{clip.name, 1.0, ""}}, library, Humanoid(), 100.0,
                                          clip.duration_s + 1.5)),
            "");
}

INSTANTIATE_TEST_SUITE_P(Clips, BuiltInClipGateTest, ::testing::ValuesIn(ClipNames()));

std::vector<std::string> ScenarioNames() {
  std::vector<std::string> names;
  const fs::path dir = fs::path(REHEARSE_ASSET_DIR).parent_path() / "scenarios";
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ".yaml") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

class ShippedScenarioGateTest : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedScenarioGateTest, BodyTrackPassesTheWholeGate) {
  const fs::path path =
      fs::path(REHEARSE_ASSET_DIR).parent_path() / "scenarios" / (GetParam() + ".yaml");
  core::ScenarioLoadOptions options;
  const fs::path head = fs::path(REHEARSE_ASSET_DIR) / "robots/bionic_head25/bionic_head25.urdf";
  if (!fs::exists(head)) {
    // The face scenario names the head, whose model may not be in this tree yet; the body
    // track is the humanoid's all the same, so give the loader a stand-in head file.
    const fs::path dir = fs::path(::testing::TempDir()) / ("gate_assets_" + GetParam());
    fs::remove_all(dir);
    fs::create_directories(dir / "robots/bionic_head25");
    fs::create_directories(dir / "motions");
    fs::create_directory_symlink(fs::path(REHEARSE_ASSET_DIR) / "robots/humanoid58",
                                 dir / "robots/humanoid58");
    fs::create_directory_symlink(fs::path(REHEARSE_ASSET_DIR) / "motions/clips",
                                 dir / "motions/clips");
    std::ofstream(dir / "robots/bionic_head25/bionic_head25.urdf") << "<robot/>\n";
    options.asset_dir = dir.string();
  }
  const core::Scenario scenario = core::LoadScenario(path.string(), options);
  const core::Timeline timeline =
      core::BuildTimeline(scenario, {}, &Humanoid(), core::ClipLibrary(scenario.clip_dir));
  EXPECT_EQ(Violations(timeline.body), "");
}

INSTANTIATE_TEST_SUITE_P(Scenarios, ShippedScenarioGateTest, ::testing::ValuesIn(ScenarioNames()));

}  // namespace
}  // namespace rehearse::sim
