// Warm-started implicit PD (RobotBuildOptions::warm_start_implicit_pd with
// WorldOptions::warm_start_contacts): the physics-replay configuration of humanoid58 (fingers
// locked, no self-collision, kp = 20 × effort limit, kd = 0.05 × kp, 240 Hz) with 20 solver
// iterations instead of 50 must still stand, clamp at the effort limits and be deterministic.

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/robot/urdf_loader.h"
#include "sim/link_hulls.h"
#include "sim/robot_builder.h"
#include "sim/world.h"
#include "tests/sim/sim_test_util.h"

namespace rehearse::sim {
namespace {

constexpr double kRateHz = 240.0;
constexpr int kIterations = 20;
constexpr double kSettleS = 0.5;

double Ramp(double t, double t0, double t1) {
  return t <= t0 ? 0.0 : t >= t1 ? 1.0 : 0.5 - 0.5 * std::cos(M_PI * (t - t0) / (t1 - t0));
}

struct Figures {
  double max_pelvis_error_m = 0.0;  // |z − commanded z| after settling
  double max_tilt_rad = 0.0;
  double max_ankle_error_rad = 0.0;
  int non_foot_contacts = 0;
  int saturated_steps = 0;
  double max_abs_torque_over_limit = 0.0;  // max |τ| / effort limit over tracked joints
  Eigen::VectorXd q_end;
};

class WarmStartedImplicitPdTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (testing::Humanoid58Path().empty()) GTEST_SKIP() << "humanoid58 asset absent";
    loaded_ = core::LoadRobotModel(testing::Humanoid58Path());
  }
  const core::RobotModel& model() const { return *loaded_.model; }
  int Q(const std::string& joint) const { return model().FindPosition(joint); }

  // Plays `pose` (joint targets at motion time t, 30 fps) for `seconds` after a settle, as the
  // physics replay does, and measures the standing figures.
  Figures Run(double seconds, const std::function<void(double, Eigen::VectorXd*)>& pose) const {
    const int nq = model().num_positions();
    core::BoundTrajectory motion;
    const int frames = static_cast<int>(std::round(seconds * 30)) + 1;
    motion.q.resize(frames, nq);
    for (int f = 0; f < frames; ++f) {
      motion.times_s.push_back(f / 30.0);
      Eigen::VectorXd q = model().default_positions();
      pose(f / 30.0, &q);
      motion.q.row(f) = q.transpose();
    }
    const LinkHulls hulls(model());
    const std::vector<int> feet = FindFootLinks(model(), hulls, {});
    const std::vector<Eigen::Isometry3d> bases = MotionBasePoses(model(), hulls, feet, motion);

    WorldOptions world_options;
    world_options.dt_s = 1.0 / kRateHz;
    world_options.solver_iterations = kIterations;
    world_options.warm_start_contacts = true;
    World world(world_options);
    RobotBuildOptions build;
    build.self_collision = false;
    build.joint_limits = false;
    build.pd_mode = PdMode::kImplicit;
    build.warm_start_implicit_pd = true;
    std::vector<bool> tracked(static_cast<size_t>(nq), true);
    for (int k = 0; k < nq; ++k) {
      const std::string& name = model().joint(model().joint_of_q(k)).name;
      if (name.rfind("L_", 0) == 0 || name.rfind("R_", 0) == 0) {
        build.locked_joints[name] = 0.0;
        tracked[static_cast<size_t>(k)] = false;
      }
    }
    SimRobot& robot = AddRobot(world, model(), build);
    const Eigen::VectorXd kp = 20.0 * model().effort_limits();
    robot.SetPdGains(kp, 0.05 * kp);
    Eigen::Isometry3d X_start = bases.front();
    X_start.translation().z() += 1e-3;  // clear of the floor; the settle puts it down
    robot.SetState(X_start, motion.q.row(0).transpose());

    const int ankles[] = {Q("left_ankle_pitch_joint"), Q("right_ankle_pitch_joint"),
                          Q("left_ankle_roll_joint"), Q("right_ankle_roll_joint")};
    const Eigen::VectorXd effort = model().effort_limits();
    Figures figures;
    const auto steps = static_cast<int>(std::ceil((kSettleS + seconds) * kRateHz - 1e-9));
    size_t segment = 0;
    for (int step = 0; step < steps; ++step) {
      const double t_sim = step / kRateHz;
      const bool settling = t_sim < kSettleS;
      const double t = settling ? 0.0 : t_sim - kSettleS;
      while (segment + 2 < motion.times_s.size() && motion.times_s[segment + 1] <= t) ++segment;
      const double s = std::clamp((t - motion.times_s[segment]) * 30.0, 0.0, 1.0);
      const Eigen::VectorXd q_ref = (1.0 - s) * motion.q.row(static_cast<Eigen::Index>(segment)) +
                                    s * motion.q.row(static_cast<Eigen::Index>(segment + 1));
      const Eigen::VectorXd v_ref =
          settling ? Eigen::VectorXd::Zero(nq)
                   : Eigen::VectorXd(30.0 * (motion.q.row(static_cast<Eigen::Index>(segment + 1)) -
                                             motion.q.row(static_cast<Eigen::Index>(segment))));
      robot.SetPdTargets(q_ref, v_ref);
      EXPECT_EQ(world.Step(), StepStatus::kOk);
      if (settling) continue;
      const double z_ref =
          (1.0 - s) * bases[segment].translation().z() + s * bases[segment + 1].translation().z();
      const Eigen::Isometry3d X = robot.BasePose();
      figures.max_pelvis_error_m =
          std::max(figures.max_pelvis_error_m, std::abs(X.translation().z() - z_ref));
      figures.max_tilt_rad = std::max(figures.max_tilt_rad, Eigen::AngleAxisd(X.linear()).angle());
      const Eigen::VectorXd error = (robot.JointPositions() - q_ref).cwiseAbs();
      for (int k : ankles)
        figures.max_ankle_error_rad = std::max(figures.max_ankle_error_rad, error[k]);
      for (int k = 0; k < nq; ++k) {
        if (!tracked[static_cast<size_t>(k)]) continue;
        figures.max_abs_torque_over_limit = std::max(
            figures.max_abs_torque_over_limit, std::abs(robot.applied_torques()[k]) / effort[k]);
      }
      if (robot.saturated().any()) ++figures.saturated_steps;
    }
    for (const Contact& contact : robot.GroundContacts()) {
      if (std::find(feet.begin(), feet.end(), contact.link_a) == feet.end()) {
        ++figures.non_foot_contacts;
      }
    }
    figures.q_end = robot.JointPositions();
    return figures;
  }

  void ExpectStands(const Figures& figures) const {
    EXPECT_LT(figures.max_pelvis_error_m, 0.02);
    EXPECT_LT(figures.max_tilt_rad, 0.05);
    EXPECT_LT(figures.max_ankle_error_rad, 0.03);
    EXPECT_EQ(figures.non_foot_contacts, 0);
  }

  core::LoadedRobot loaded_;
};

TEST_F(WarmStartedImplicitPdTest, StandsStillForTenSeconds) {
  ExpectStands(Run(10.0, [](double, Eigen::VectorXd*) {}));
}

TEST_F(WarmStartedImplicitPdTest, StandsWithAnElbowBent) {
  const int elbow = Q("right_elbow_pitch_joint");
  ExpectStands(
      Run(10.0, [elbow](double t, Eigen::VectorXd* q) { (*q)[elbow] = -0.5 * Ramp(t, 0.0, 1.0); }));
}

TEST_F(WarmStartedImplicitPdTest, SquatsSlowlyOnFlatFeet) {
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

TEST_F(WarmStartedImplicitPdTest, TorquesStayWithinTheEffortLimitAndSaturationIsReported) {
  // A 1.5-rad elbow step asks 20 × 1.5 = 30 times the 30 N·m limit: the warm start must not push
  // the applied torque past the clamp.
  const int elbow = Q("right_elbow_pitch_joint");
  const Figures figures =
      Run(1.0, [elbow](double t, Eigen::VectorXd* q) { (*q)[elbow] = t >= 0.2 ? -1.5 : 0.0; });
  EXPECT_GT(figures.saturated_steps, 0);
  EXPECT_LE(figures.max_abs_torque_over_limit, 1.0 + 1e-9);
}

TEST_F(WarmStartedImplicitPdTest, IsDeterministic) {
  const int waist = Q("waist_yaw_joint");
  auto pose = [waist](double t, Eigen::VectorXd* q) {
    (*q)[waist] = 0.5 * std::sin(2 * M_PI * 0.5 * t);
  };
  const Figures a = Run(2.0, pose);
  const Figures b = Run(2.0, pose);
  EXPECT_EQ(a.q_end, b.q_end);  // bit-identical
  EXPECT_EQ(a.max_ankle_error_rad, b.max_ankle_error_rad);
}

}  // namespace
}  // namespace rehearse::sim
