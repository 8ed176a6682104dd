// The PD modes the physics replay uses must make humanoid58 stand, squat, clamp at the effort
// limits and replay bit-identically: the contact-aware stable PD with the stance held by its
// own prediction at 120 Hz (robot standing free; released steps in two 240-Hz substeps), the
// same on Bullet's contacts alone at 240 Hz (5 solver iterations), and warm-started implicit PD
// rows (assisted base, 20 iterations).

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/robot/urdf_loader.h"
#include "tests/sim/sim_test_util.h"
#include "tests/sim/standing_harness.h"

namespace rehearse::sim {
namespace {

using testing::ExpectStands;
using testing::Ramp;
using testing::RunStanding;
using testing::StandingFigures;

struct ModeCase {
  std::string name;
  int iterations;
  std::function<void(RobotBuildOptions*)> configure;
  std::function<void(WorldOptions*)> configure_world = nullptr;
};

class PdModeStandingTest : public ::testing::TestWithParam<ModeCase> {
 protected:
  void SetUp() override {
    if (testing::Humanoid58Path().empty()) GTEST_SKIP() << "humanoid58 asset absent";
    loaded_ = core::LoadRobotModel(testing::Humanoid58Path());
  }
  const core::RobotModel& model() const { return *loaded_.model; }
  int Q(const std::string& joint) const { return model().FindPosition(joint); }
  StandingFigures Run(double seconds,
                      const std::function<void(double, Eigen::VectorXd*)>& pose) const {
    return RunStanding(model(), seconds, pose, GetParam().iterations, GetParam().configure,
                       GetParam().configure_world);
  }

  core::LoadedRobot loaded_;
};

TEST_P(PdModeStandingTest, StandsStillForTenSeconds) {
  ExpectStands(Run(10.0, [](double, Eigen::VectorXd*) {}));
}

TEST_P(PdModeStandingTest, StandsWithAnElbowBent) {
  const int elbow = Q("right_elbow_pitch_joint");
  ExpectStands(
      Run(10.0, [elbow](double t, Eigen::VectorXd* q) { (*q)[elbow] = -0.5 * Ramp(t, 0.0, 1.0); }));
}

TEST_P(PdModeStandingTest, SquatsSlowlyOnFlatFeet) {
  std::vector<int> hips, knees, ankles;
  for (const std::string side : {"left", "right"}) {
    hips.push_back(Q(side + "_hip_pitch_joint"));
    knees.push_back(Q(side + "_knee_pitch_joint"));
    ankles.push_back(Q(side + "_ankle_pitch_joint"));
  }
  ExpectStands(Run(10.0, [&](double t, Eigen::VectorXd* q) {
    const double s = Ramp(t, 0.0, 5.0);
    for (size_t i = 0; i < hips.size(); ++i) {
      (*q)[hips[i]] = -0.7 * s;
      (*q)[knees[i]] = 1.4 * s;
      (*q)[ankles[i]] = -0.7 * s;
    }
  }));
}

TEST_P(PdModeStandingTest, TorquesStayWithinTheEffortLimitAndSaturationIsReported) {
  // A 1.5-rad elbow step asks 20 × 1.5 = 30 times the 30 N·m limit.
  const int elbow = Q("right_elbow_pitch_joint");
  const StandingFigures figures =
      Run(1.0, [elbow](double t, Eigen::VectorXd* q) { (*q)[elbow] = t >= 0.2 ? -1.5 : 0.0; });
  EXPECT_GT(figures.saturated_steps, 0);
  EXPECT_LE(figures.max_abs_torque_over_limit, 1.0 + 1e-9);
}

TEST_P(PdModeStandingTest, IsDeterministic) {
  const int waist = Q("waist_yaw_joint");
  auto pose = [waist](double t, Eigen::VectorXd* q) {
    (*q)[waist] = 0.5 * std::sin(2 * M_PI * 0.5 * t);
  };
  const StandingFigures a = Run(2.0, pose);
  const StandingFigures b = Run(2.0, pose);
  EXPECT_EQ(a.q_end, b.q_end);  // bit-identical
  EXPECT_EQ(a.max_ankle_error_rad, b.max_ankle_error_rad);
}

INSTANTIATE_TEST_SUITE_P(
    ReplayModes, PdModeStandingTest,
    ::testing::Values(
        ModeCase{"StableContactHeld120", 5,
                 [](RobotBuildOptions* build) {
                   build->pd_mode = PdMode::kStableContact;
                   build->hold_supports = true;
                   build->support_links = {"left_ankle_roll_link", "right_ankle_roll_link"};
                 },
                 [](WorldOptions* world) {
                   world->dt_s = 1.0 / 120.0;
                   world->release_substeps = 2;
                 }},
        ModeCase{"StableContact5", 5,
                 [](RobotBuildOptions* build) {
                   build->pd_mode = PdMode::kStableContact;
                   build->support_links = {"left_ankle_roll_link", "right_ankle_roll_link"};
                 }},
        ModeCase{"ImplicitWarmStarted20", 20,
                 [](RobotBuildOptions* build) {
                   build->pd_mode = PdMode::kImplicit;
                   build->warm_start_implicit_pd = true;
                 }}),
    [](const ::testing::TestParamInfo<ModeCase>& param) { return param.param.name; });

}  // namespace
}  // namespace rehearse::sim
