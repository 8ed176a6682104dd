#include "core/behaviour/scenario.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/behaviour/timeline.h"
#include "tests/core/behaviour/behaviour_fixture.h"

namespace rehearse::core {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

const std::vector<std::string> kChecks = {"joint_position", "joint_velocity", "joint_acceleration",
                                          "ground",         "balance",        "self_collision",
                                          "physics_replay"};

ScenarioLoadOptions Options() {
  ScenarioLoadOptions options;
  options.known_checks = kChecks;
  return options;
}

std::string LoadError(const std::string& name, const ScenarioLoadOptions& options = Options()) {
  try {
    // A bare name is a file of testdata; a path is taken as it is.
    (void)LoadScenario(name.find('/') == std::string::npos ? TestData(name) : name, options);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "accepted";
}

// An asset folder with humanoid58, the clips and a stand-in head URDF (the loader only needs
// the head's file to exist), per test.
std::string AssetsWithHead(const std::string& test) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("assets_" + test);
  fs::remove_all(dir);
  fs::create_directories(dir / "robots" / "bionic_head25");
  fs::create_directories(dir / "motions");
  fs::create_directory_symlink(fs::path(REHEARSE_ASSET_DIR) / "robots" / "humanoid58",
                               dir / "robots" / "humanoid58");
  fs::create_directory_symlink(fs::path(REHEARSE_ASSET_DIR) / "motions" / "clips",
                               dir / "motions" / "clips");
  std::ofstream(dir / "robots" / "bionic_head25" / "bionic_head25.urdf") << "<robot/>\n";
  return dir.string();
}

TEST(ScenarioTest, ReadsEveryField) {
  const Scenario s = LoadScenario(TestData("scenario_good.yaml"), Options());
  EXPECT_EQ(s.name, "good");
  EXPECT_EQ(s.robots, std::vector<std::string>{"humanoid58"});
  EXPECT_THAT(s.body_urdf, HasSubstr("humanoid58.urdf"));
  EXPECT_TRUE(s.head_urdf.empty());
  EXPECT_EQ(s.random_seed, 3u);
  EXPECT_FALSE(s.duration_s.has_value());
  EXPECT_EQ(s.control_hz, 50.0);
  EXPECT_EQ(s.render_fps, 25.0);
  EXPECT_EQ(s.camera.preset, CameraSpec::Preset::kCustom);
  EXPECT_TRUE(s.camera.position_m.isApprox(Eigen::Vector3d(2.0, -1.0, 1.4)));
  EXPECT_EQ(s.camera.fov_deg, 40.0);
  EXPECT_EQ(s.width, 320);
  EXPECT_EQ(s.height, 240);
  EXPECT_EQ(s.condition, FeedbackCondition::kDMVF);
  EXPECT_EQ(s.checks, (std::vector<std::string>{"joint_position", "joint_velocity"}));
  EXPECT_EQ(s.on_violation, OnViolation::kRenderWithViolations);
  EXPECT_EQ(s.output_dir, "out/good");
  EXPECT_EQ(s.timing.lead_in_s, 1.0);
  EXPECT_EQ(s.timing.gap_s, 0.75);
  ASSERT_EQ(s.turns.size(), 3u);
  EXPECT_EQ(s.turns[0].user_text, "Hello there.");
  EXPECT_EQ(s.turns[0].motion.kind, MotionSource::Kind::kClip);
  EXPECT_EQ(s.turns[0].motion.clip, "wave");
  EXPECT_EQ(s.turns[1].motion.kind, MotionSource::Kind::kClips);
  ASSERT_EQ(s.turns[1].motion.clips.size(), 2u);
  EXPECT_EQ(s.turns[1].motion.clips[1].clip, "head_shake");
  EXPECT_EQ(s.turns[1].motion.clips[1].start_s, 1.5);
  EXPECT_EQ(s.turns[2].motion.kind, MotionSource::Kind::kFile);
  EXPECT_TRUE(fs::exists(s.turns[2].motion.file));
}

TEST(ScenarioTest, MalformedScenariosAreRefusedNamingKeyAndFile) {
  EXPECT_THAT(LoadError("scenario_unknown_key.yaml"),
              AllOf(HasSubstr("scenario_unknown_key.yaml:4: key 'turns[0].gesture'"),
                    HasSubstr("unknown key")));
  EXPECT_THAT(LoadError("scenario_wrong_type.yaml"),
              AllOf(HasSubstr("scenario_wrong_type.yaml:2: key 'rates.control_hz'"),
                    HasSubstr("found 'fast'")));
  EXPECT_THAT(LoadError("scenario_missing_file.yaml"),
              AllOf(HasSubstr("scenario_missing_file.yaml:4: key 'turns[1].motion.file'"),
                    HasSubstr("no_such_motion.csv' does not exist")));
  EXPECT_THAT(LoadError("scenario_bad_condition.yaml"),
              AllOf(HasSubstr("scenario_bad_condition.yaml:2: key 'condition'"),
                    HasSubstr("VF, MF, DMVF, GMVF, FMVF, found 'XMVF'")));
  EXPECT_THAT(
      LoadError("scenario_unknown_clip.yaml"),
      AllOf(HasSubstr(":3: key 'turns[0].motion.clip'"), HasSubstr("unknown clip 'moonwalk'")));
  EXPECT_THAT(LoadError("scenario_bad_camera.yaml"),
              AllOf(HasSubstr(":2: key 'camera'"), HasSubstr("found 'overhead'")));
  EXPECT_THAT(LoadError("scenario_odd_resolution.yaml"),
              AllOf(HasSubstr("key 'resolution[0]'"), HasSubstr("even")));
  EXPECT_THAT(LoadError("scenario_unknown_robot.yaml"),
              AllOf(HasSubstr("key 'robots[1]'"), HasSubstr("unknown robot 'r2d2'")));
  EXPECT_THAT(LoadError("scenario_face_without_head.yaml"),
              AllOf(HasSubstr("key 'turns[0].face'"), HasSubstr("needs bionic_head25")));
  EXPECT_THAT(LoadError("scenario_fmvf_file.yaml"),
              AllOf(HasSubstr("key 'turns[0].motion'"), HasSubstr("FMVF")));
  EXPECT_THAT(LoadError("scenario_three_clips.yaml"),
              AllOf(HasSubstr("scenario_three_clips.yaml:7: key 'turns[0].motion.clips[2]'"),
                    HasSubstr("two other clips")));
  EXPECT_THAT(LoadError("scenario_unknown_check.yaml"),
              AllOf(HasSubstr("key 'checks[1]'"), HasSubstr("unknown check 'teleport'")));
  EXPECT_THAT(LoadError("scenario_bad_motion_file.yaml"),
              AllOf(HasSubstr("scenario_bad_motion_file.yaml:3: key 'turns[0].motion.file'"),
                    HasSubstr("bad_motion.csv:3:2")));
  EXPECT_THAT(LoadError("scenario_missing_turns.yaml"),
              AllOf(HasSubstr("key 'turns'"), HasSubstr("missing")));
  EXPECT_THAT(LoadError("scenario_empty_turn.yaml"), HasSubstr("key 'turns[0]': an empty turn"));
  EXPECT_THAT(LoadError("no_such_scenario.yaml"), HasSubstr("cannot open scenario"));
  // The head's URDF must exist when a scenario uses it.
  ScenarioLoadOptions no_head = Options();
  no_head.asset_dir = AssetsWithHead("no_head");
  fs::remove_all(fs::path(no_head.asset_dir) / "robots" / "bionic_head25");
  EXPECT_THAT(LoadError("scenario_face.yaml", no_head),
              AllOf(HasSubstr("key 'robots[1]'"), HasSubstr("bionic_head25.urdf' does not exist")));
}

TEST(ScenarioTest, FaceScenarioTakesTheHeadAndALiveLinkFaceCsv) {
  ScenarioLoadOptions options = Options();
  options.asset_dir = AssetsWithHead("face");
  const Scenario s = LoadScenario(TestData("scenario_face.yaml"), options);
  EXPECT_THAT(s.head_urdf, HasSubstr("bionic_head25.urdf"));
  EXPECT_EQ(s.camera.preset, CameraSpec::Preset::kFaceCloseup);
  EXPECT_THAT(s.turns[0].face_csv, HasSubstr("face_good.csv"));
  // Frame fields up to 23: 24-fps timecodes, from 10:00:00:00 to 10:00:06:00.
  EXPECT_DOUBLE_EQ(s.turns[0].face_duration_s, 6.0);
  // The track is read at load, so a bad value is refused there, naming the key and the cell.
  EXPECT_THAT(LoadError("scenario_bad_face_csv.yaml", options),
              AllOf(HasSubstr("key 'turns[0].face.blendshapes'"), HasSubstr("face_bad.csv:3:"),
                    HasSubstr("1.7")));
}

// The answer lasts as long as its longest part: here the 6-s face track, longer than the
// speech and the nod.
TEST(ScenarioTest, AFaceTrackLongerThanSpeechAndMotionSetsTheTurnsLength) {
  ScenarioLoadOptions options = Options();
  options.asset_dir = AssetsWithHead("face_length");
  const Scenario s = LoadScenario(TestData("scenario_face.yaml"), options);
  const Timeline t = BuildTimeline(s, {0.8}, &Humanoid58(), ClipLibrary(s.clip_dir));
  ASSERT_EQ(t.turns.size(), 1u);
  const TimelineTurn& turn = t.turns[0];
  EXPECT_DOUBLE_EQ(turn.face_s, 6.0);
  EXPECT_LT(turn.motion_s, 6.0);
  EXPECT_DOUBLE_EQ(turn.speech_s, 0.8);
  EXPECT_DOUBLE_EQ(turn.end_s, turn.response_start_s + 6.0);
  EXPECT_GT(turn.duration_s(), 6.0);
  bool face_end = false;
  for (const TimelineEvent& e : t.events) {
    if (e.kind == "face_end") {
      face_end = true;
      EXPECT_DOUBLE_EQ(e.time_s, turn.end_s);
    }
  }
  EXPECT_TRUE(face_end);
}

// Every scenario shipped in scenarios/ loads and builds its timeline; the one with the head
// needs bionic_head25's URDF, and is refused naming it while that file is absent.
TEST(ScenarioTest, EveryShippedScenarioLoadsAndBuildsItsTimeline) {
  const fs::path dir = fs::path(REHEARSE_ASSET_DIR).parent_path() / "scenarios";
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ".yaml") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names,
            (std::vector<std::string>{"basketball", "bird_flight", "consoling", "default", "drums",
                                      "greeting", "storytelling", "teapot", "ted_talk"}));
  const bool head_present =
      fs::exists(fs::path(REHEARSE_ASSET_DIR) / "robots" / "bionic_head25" / "bionic_head25.urdf");
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    const std::string path = (dir / (name + ".yaml")).string();
    ScenarioLoadOptions options = Options();
    if (name == "consoling" && !head_present) {
      EXPECT_THAT(LoadError(path, options), HasSubstr("bionic_head25.urdf' does not exist"));
      options.asset_dir = AssetsWithHead("shipped_consoling");
    }
    const Scenario s = LoadScenario(path, options);
    EXPECT_FALSE(s.description.empty());
    const Timeline t = BuildTimeline(s, {}, &Humanoid58(), ClipLibrary(s.clip_dir));
    EXPECT_EQ(t.turns.size(), s.turns.size());
    EXPECT_GT(t.duration_s, 5.0);
    EXPECT_EQ(t.body.num_joints(), Humanoid58().num_positions());
    for (const TimelineTurn& turn : t.turns) {
      EXPECT_TRUE(turn.motion.has_value()) << "turn " << turn.index;
      EXPECT_GT(turn.speech_s, 1.0) << "turn " << turn.index;
    }
    if (name == "default") {
      EXPECT_GE(t.duration_s, 8.0);
      EXPECT_LE(t.duration_s, 10.0);
      EXPECT_TRUE(t.notes.empty());
    }
    if (name == "consoling") {
      ASSERT_EQ(t.face_cues.size(), 1u);
      EXPECT_THAT(t.face_cues[0].blendshapes_csv, HasSubstr("consoling_face.csv"));
    }
  }
}

}  // namespace
}  // namespace rehearse::core
