#include "core/behaviour/timeline.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/behaviour/speech_estimate.h"
#include "tests/core/behaviour/behaviour_fixture.h"

namespace rehearse::core {
namespace {

using ::testing::HasSubstr;

Scenario Good() { return LoadScenario(TestData("scenario_good.yaml")); }

// A scenario file written for one test, in its own temp folder.
std::string WriteScenario(const std::string& test, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + test + ".yaml";
  std::ofstream(path) << text;
  return path;
}

TEST(TimelineTest, TurnsFollowEachOtherFromSpeechAndMotionLengths) {
  const Scenario s = Good();
  const ClipLibrary library;
  const RobotModel& model = Humanoid58();
  const double wave_s = library.Get("wave").duration_s;
  // Turn 0: speech (1 s) shorter than the wave; turn 1: speech (9 s) longer than its clips.
  const Timeline t = BuildTimeline(s, {1.0, 9.0, 0.0}, &model, library);
  ASSERT_EQ(t.turns.size(), 3u);
  const TimelineTurn& a = t.turns[0];
  const TimelineTurn& b = t.turns[1];
  const TimelineTurn& c = t.turns[2];
  EXPECT_DOUBLE_EQ(a.start_s, 1.0);  // lead_in_s
  EXPECT_NEAR(a.user_s, EstimateSpeechDuration("Hello there."), 1e-12);
  EXPECT_NEAR(a.response_start_s, a.start_s + a.user_s + 0.2, 1e-12);  // response_delay_s
  EXPECT_TRUE(a.speech_synthesised);
  EXPECT_DOUBLE_EQ(a.speech_s, 1.0);
  EXPECT_NEAR(a.motion_s, wave_s, 0.011);
  EXPECT_NEAR(a.end_s, a.response_start_s + a.motion_s, 1e-12);
  EXPECT_NEAR(b.start_s, a.end_s + 0.75, 1e-12);  // gap_s
  EXPECT_DOUBLE_EQ(b.user_s, 0.0);
  EXPECT_DOUBLE_EQ(b.response_start_s, b.start_s);
  EXPECT_NEAR(b.duration_s(), 9.0, 1e-12);
  EXPECT_EQ(b.motion_source, "clips nod@0 head_shake@1.5");
  EXPECT_NEAR(c.start_s, b.end_s + 0.75, 1e-12);
  EXPECT_DOUBLE_EQ(c.speech_s, 0.0);                 // no speech text
  EXPECT_NEAR(t.duration_s, c.end_s + 0.25, 1e-12);  // tail_s
  EXPECT_EQ(t.body.num_frames(), static_cast<int>(std::ceil(t.duration_s * 50.0 - 1e-9)) + 1);

  // Speech segments and events where the turns put them.
  ASSERT_EQ(t.speech.size(), 2u);
  EXPECT_DOUBLE_EQ(t.speech[1].start_s, b.response_start_s);
  EXPECT_DOUBLE_EQ(t.speech[1].end_s, b.response_start_s + 9.0);
  EXPECT_EQ(t.speech[1].text, "Watch this.");
  for (size_t i = 1; i < t.events.size(); ++i) {
    EXPECT_LE(t.events[i - 1].time_s, t.events[i].time_s);
  }
  EXPECT_EQ(t.events.front().kind, "turn_start");
  EXPECT_EQ(t.events.back().kind, "turn_end");

  // The body track stands outside the motions and plays the wave from the answer start.
  const Eigen::VectorXd standing = model.default_positions();
  const ClipCurve wave(library.Get("wave"), model);
  const int elbow = model.FindPosition("right_elbow_pitch_joint");
  for (int f = 0; f < t.body.num_frames(); ++f) {
    const double time = t.body.times_s[static_cast<size_t>(f)];
    if (time < a.response_start_s || (time > a.end_s && time < b.start_s)) {
      ASSERT_LT((t.body.positions.row(f).transpose() - standing).norm(), 1e-12) << time;
    }
  }
  const int f = static_cast<int>(std::lround((a.response_start_s + 1.6) * 50.0));
  EXPECT_NEAR(t.body.positions(f, elbow), wave.Pose(f / 50.0 - a.response_start_s)[elbow], 0.02);
  EXPECT_LT(t.body.positions(f, elbow), -1.0);
}

TEST(TimelineTest, FileMotionIsRampedFromAndBackToStanding) {
  const Scenario s = Good();
  const Timeline t = BuildTimeline(s, {});
  const TimelineTurn& c = t.turns[2];
  ASSERT_TRUE(c.motion.has_value());
  EXPECT_THAT(c.motion_source, HasSubstr("arm_motion.csv"));
  // The file is 1 s long and starts at -0.6 rad: ramps of at least 0.5 s each side.
  EXPECT_GE(c.motion_s, 2.0);
  const RobotModel& model = Humanoid58();
  const int elbow = model.FindPosition("right_elbow_pitch_joint");
  const JointTrajectory& m = *c.motion;
  EXPECT_NEAR(m.positions(0, elbow), 0.0, 1e-12);
  EXPECT_NEAR(m.positions(m.num_frames() - 1, elbow), 0.0, 1e-12);
  EXPECT_NEAR(m.positions.col(elbow).minCoeff(), -0.8, 0.02);
  for (int f = 1; f < t.body.num_frames(); ++f) {
    ASSERT_LT((t.body.positions.row(f) - t.body.positions.row(f - 1)).cwiseAbs().maxCoeff(), 0.1)
        << "frame " << f;
  }
}

TEST(TimelineTest, ConditionsDecideWhatPlays) {
  const std::string turns =
      "robots: [humanoid58]\n"
      "turns:\n"
      "  - user: \"Show me.\"\n"
      "    speech: \"Here is a wave for you.\"\n"
      "    motion: {clip: wave}\n";
  const RobotModel& model = Humanoid58();
  const ClipLibrary library;
  const double wave_s = library.Get("wave").duration_s;

  const Timeline vf = BuildTimeline(LoadScenario(WriteScenario("vf", "condition: VF\n" + turns)),
                                    {2.0}, &model, library);
  EXPECT_FALSE(vf.turns[0].motion.has_value());
  EXPECT_DOUBLE_EQ(vf.turns[0].motion_s, 0.0);
  EXPECT_NEAR(vf.turns[0].end_s - vf.turns[0].response_start_s, 2.0, 1e-12);
  EXPECT_EQ(vf.speech.size(), 1u);
  const Eigen::VectorXd standing = model.default_positions();
  for (int f = 0; f < vf.body.num_frames(); ++f) {
    ASSERT_LT((vf.body.positions.row(f).transpose() - standing).norm(), 1e-12);
  }

  const Timeline mf = BuildTimeline(LoadScenario(WriteScenario("mf", "condition: MF\n" + turns)),
                                    {2.0}, &model, library);
  EXPECT_TRUE(mf.speech.empty());
  EXPECT_DOUBLE_EQ(mf.turns[0].speech_s, 0.0);
  EXPECT_NEAR(mf.turns[0].end_s - mf.turns[0].response_start_s, wave_s, 0.011);

  const Timeline dmvf = BuildTimeline(
      LoadScenario(WriteScenario("dmvf", "condition: DMVF\n" + turns)), {9.0}, &model, library);
  EXPECT_EQ(dmvf.speech.size(), 1u);
  EXPECT_TRUE(dmvf.turns[0].motion.has_value());
  EXPECT_NEAR(dmvf.turns[0].duration_s(), dmvf.turns[0].user_s + 0.3 + 9.0, 1e-12);
}

TEST(TimelineTest, DurationPadsOrIsExceededWithANoteAndSkippedMotionsStand) {
  const RobotModel& model = Humanoid58();
  const ClipLibrary library;
  const std::string base =
      "robots: [humanoid58]\n"
      "turns:\n"
      "  - speech: \"Hello.\"\n"
      "    motion: {clip: nod}\n";
  const Timeline padded = BuildTimeline(
      LoadScenario(WriteScenario("padded", "duration_s: 12\n" + base)), {1.0}, &model, library);
  EXPECT_DOUBLE_EQ(padded.duration_s, 12.0);
  EXPECT_TRUE(padded.notes.empty());
  const Timeline over = BuildTimeline(LoadScenario(WriteScenario("over", "duration_s: 2\n" + base)),
                                      {1.0}, &model, library);
  EXPECT_GT(over.duration_s, 2.0);
  ASSERT_EQ(over.notes.size(), 1u);
  EXPECT_THAT(over.notes[0], HasSubstr("longer than duration_s"));

  const Scenario s = LoadScenario(WriteScenario("skip", base));
  const Timeline skipped = BuildTimeline(s, {1.0}, &model, library, {0});
  EXPECT_TRUE(skipped.turns[0].motion_skipped);
  EXPECT_FALSE(skipped.turns[0].motion.has_value());
  EXPECT_THAT(skipped.notes.back(), HasSubstr("skipped"));
  const Eigen::VectorXd standing = model.default_positions();
  for (int f = 0; f < skipped.body.num_frames(); ++f) {
    ASSERT_LT((skipped.body.positions.row(f).transpose() - standing).norm(), 1e-12);
  }

  EXPECT_THROW(BuildTimeline(s, {1.0, 2.0}, &model, library), std::invalid_argument);
  EXPECT_THROW(BuildTimeline(s, {-1.0}, &model, library), std::invalid_argument);
  EXPECT_THROW(BuildTimeline(s, {1.0}, nullptr, library), std::invalid_argument);
}

TEST(TimelineTest, HumanMotionFilesAreRetargeted) {
  const std::string npy = std::string(REHEARSE_SHARED_DATA_DIR) + "/motions/humanml3d/012314.npy";
  if (!std::filesystem::exists(npy)) GTEST_SKIP() << "no shared data at " << npy;
  const Scenario s = LoadScenario(
      WriteScenario("gmvf",
                    "robots: [humanoid58]\ncondition: GMVF\nturns:\n  - speech: \"Like this.\"\n"
                    "    motion: {file: " +
                        npy + "}\n"));
  const Timeline t = BuildTimeline(s, {1.0});
  ASSERT_TRUE(t.turns[0].motion.has_value());
  // 170 frames at 20 fps: 8.45 s of motion, plus ramps.
  EXPECT_GT(t.turns[0].motion_s, 8.4);
  EXPECT_EQ(t.turns[0].motion->num_joints(), Humanoid58().num_positions());
}

// random_seed seeds the genetic search of retargeting: the same seed replays the same motion,
// another seed searches differently.
TEST(TimelineTest, RandomSeedDrivesTheRetargetingSearch) {
  const std::string npy = std::string(REHEARSE_SHARED_DATA_DIR) + "/motions/humanml3d/012314.npy";
  if (!std::filesystem::exists(npy)) GTEST_SKIP() << "no shared data at " << npy;
  const auto motion = [&](int seed) {
    const Scenario s = LoadScenario(WriteScenario(
        "seed" + std::to_string(seed),
        "robots: [humanoid58]\ncondition: GMVF\nrandom_seed: " + std::to_string(seed) +
            "\nturns:\n  - motion: {file: " + npy + "}\n"));
    const ClipLibrary library(s.clip_dir);
    return ResolveTurnMotion(s, 0, Humanoid58(), library).value().positions;
  };
  const Eigen::MatrixXd a = motion(1);
  EXPECT_EQ(a, motion(1));
  const Eigen::MatrixXd b = motion(2);
  ASSERT_EQ(a.rows(), b.rows());
  EXPECT_GT((a - b).cwiseAbs().maxCoeff(), 1e-9);
}

}  // namespace
}  // namespace rehearse::core
