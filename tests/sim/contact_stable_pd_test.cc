// Contact-aware stable PD (PdMode::kStableContact): the dynamics it predicts with must match the
// model (mass matrix, gravity), and the physics-replay configuration of humanoid58 (fingers
// locked, no self-collision, kp = 20 × effort limit, kd = 0.05 × kp, 240 Hz, warm-started
// contacts, feet as supports) must stand, squat, clamp at the effort limits and be
// deterministic with Bullet solving only the contacts.

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "core/robot/kinematics.h"
#include "core/robot/urdf_loader.h"
#include "sim/contact_stable_pd.h"
#include "sim/link_hulls.h"
#include "sim/pd_gains.h"
#include "sim/robot_builder.h"
#include "sim/world.h"
#include "tests/sim/sim_test_util.h"

namespace rehearse::sim {
namespace {

constexpr double kRateHz = 240.0;
constexpr double kSettleS = 0.5;
// Contact solver iterations of the acceptance runs: the count recommended for the physics
// replay (the acceptance also holds at 2, not at 1).
constexpr int kIterations = 5;

double Ramp(double t, double t0, double t1) {
  return t <= t0 ? 0.0 : t >= t1 ? 1.0 : 0.5 - 0.5 * std::cos(M_PI * (t - t0) / (t1 - t0));
}

// The model's links as a tree (one body per link), root at X_world_root.
std::vector<TreeBody> ModelTree(const core::RobotModel& model,
                                const Eigen::Isometry3d& X_world_root, const Eigen::VectorXd& q) {
  const auto X_world_link = core::ForwardKinematics(model, X_world_root, q);
  std::vector<TreeBody> tree(model.links().size());
  for (size_t l = 0; l < tree.size(); ++l) {
    const core::Link& link = model.link(static_cast<int>(l));
    const Eigen::Isometry3d& X = X_world_link[l];
    TreeBody& body = tree[l];
    body.mass_kg = link.inertial.mass_kg;
    body.p_world_com = X * link.inertial.p_link_com;
    body.I_world_com = X.linear() * link.inertial.I_com_link * X.linear().transpose();
    if (l == 0) continue;
    const core::Joint& joint = model.joint(link.parent_joint);
    body.parent = joint.parent_link;
    body.coordinate = joint.q_index;
    body.prismatic = joint.type == core::JointType::kPrismatic;
    body.axis_world = X.linear() * joint.axis.normalized();
    body.p_world_joint = X.translation();
  }
  return tree;
}

double PotentialEnergy(const core::RobotModel& model, const Eigen::VectorXd& q) {
  const auto X_world_link = core::ForwardKinematics(model, Eigen::Isometry3d::Identity(), q);
  double energy = 0.0;
  for (size_t l = 0; l < X_world_link.size(); ++l) {
    const core::Inertial& inertial = model.link(static_cast<int>(l)).inertial;
    energy += inertial.mass_kg * 9.81 * (X_world_link[l] * inertial.p_link_com).z();
  }
  return energy;
}

class ContactStablePdDynamicsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (testing::Humanoid58Path().empty()) GTEST_SKIP() << "humanoid58 asset absent";
    loaded_ = core::LoadRobotModel(testing::Humanoid58Path());
  }
  core::LoadedRobot loaded_;
};

TEST_F(ContactStablePdDynamicsTest, MassMatrixMatchesTheModel) {
  const core::RobotModel& model = *loaded_.model;
  std::mt19937 rng(7);
  const Eigen::VectorXd q = testing::RandomConfiguration(model, &rng);
  ContactStablePd spd;
  spd.ComputeDynamics(ModelTree(model, Eigen::Isometry3d::Identity(), q), model.num_positions(),
                      Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, -9.81));
  // JointSpaceMassMatrix orders the base [v; ω], ContactStablePd [ω; v]; both at the root origin.
  const Eigen::MatrixXd expected = JointSpaceMassMatrix(model, q, /*floating_base=*/true);
  Eigen::VectorXi order(6 + model.num_positions());
  for (int i = 0; i < order.size(); ++i) order[i] = i < 3 ? i + 3 : i < 6 ? i - 3 : i;
  const Eigen::PermutationMatrix<Eigen::Dynamic> P(order);
  const Eigen::MatrixXd actual = P.transpose() * spd.mass_matrix() * P;
  EXPECT_LT((actual - expected).cwiseAbs().maxCoeff(), 1e-9 * expected.cwiseAbs().maxCoeff())
      << (actual - expected).cwiseAbs().maxCoeff();
  EXPECT_NEAR(spd.mass_matrix()(3, 3), model.total_mass_kg(), 1e-9);
}

TEST_F(ContactStablePdDynamicsTest, GravityTermIsTheGradientOfThePotential) {
  const core::RobotModel& model = *loaded_.model;
  std::mt19937 rng(11);
  const Eigen::VectorXd q = testing::RandomConfiguration(model, &rng);
  ContactStablePd spd;
  spd.ComputeDynamics(ModelTree(model, Eigen::Isometry3d::Identity(), q), model.num_positions(),
                      Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, -9.81));
  EXPECT_NEAR(spd.bias()[5], 9.81 * model.total_mass_kg(), 1e-9);
  constexpr double kStep = 1e-6;
  for (int k = 0; k < model.num_positions(); ++k) {
    Eigen::VectorXd plus = q, minus = q;
    plus[k] += kStep;
    minus[k] -= kStep;
    const double gradient =
        (PotentialEnergy(model, plus) - PotentialEnergy(model, minus)) / (2 * kStep);
    EXPECT_NEAR(spd.bias()[6 + k], gradient, 1e-6)
        << model.position_names()[static_cast<size_t>(k)];
  }
}

TEST(ContactStablePdTest, HeldSupportTakesTheLoadOffTheJoint) {
  // A 1-kg point on a 1-m massless arm, pinned to a floating base of 1 kg at its revolute joint.
  // Free-floating, the base recoils and the PD torque needed is small; with the base held as a
  // support the joint carries the arm's full inertia, so the stable-PD torque is the one of a
  // fixed-base pendulum.
  std::vector<TreeBody> tree(2);
  tree[0].mass_kg = 1.0;
  tree[0].I_world_com = 0.01 * Eigen::Matrix3d::Identity();
  tree[1].parent = 0;
  tree[1].coordinate = 0;
  tree[1].mass_kg = 1.0;
  tree[1].p_world_com = Eigen::Vector3d(1, 0, 0);
  tree[1].axis_world = Eigen::Vector3d::UnitZ();
  const Eigen::VectorXd kp = Eigen::VectorXd::Constant(1, 1000.0);
  const Eigen::VectorXd kd = Eigen::VectorXd::Constant(1, 50.0);
  const Eigen::VectorXd error = Eigen::VectorXd::Constant(1, 0.1);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(1);
  constexpr double kDt = 1.0 / 240.0;
  ContactStablePd spd;
  spd.ComputeDynamics(tree, 1, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  const Eigen::Matrix<double, 6, 1> still = Eigen::Matrix<double, 6, 1>::Zero();
  const double held = spd.Torques(tree, {0}, kp, kd, error, zero, zero, zero, still, kDt)[0];
  const double free = spd.Torques(tree, {}, kp, kd, error, zero, zero, zero, still, kDt)[0];
  // Held: (1 + dt kd + dt² kp) q̈ = τ₀ with inertia 1 kg·m².
  const double D = kDt * 50.0 + kDt * kDt * 1000.0;
  EXPECT_NEAR(held, 100.0 * (1.0 - D / (1.0 + D)), 1e-6);
  EXPECT_LT(free, held);
}

struct Figures {
  double max_pelvis_error_m = 0.0;  // |z − commanded z| after settling
  double max_tilt_rad = 0.0;
  double max_ankle_error_rad = 0.0;
  double max_tracking_error_rad = 0.0;  // every tracked joint
  int non_foot_contacts = 0;
  int saturated_steps = 0;
  double max_abs_torque_over_limit = 0.0;  // max |τ| / effort limit over tracked joints
  Eigen::VectorXd q_end;
};

class StableContactPdTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (testing::Humanoid58Path().empty()) GTEST_SKIP() << "humanoid58 asset absent";
    loaded_ = core::LoadRobotModel(testing::Humanoid58Path());
  }
  const core::RobotModel& model() const { return *loaded_.model; }
  int Q(const std::string& joint) const { return model().FindPosition(joint); }

  // Plays `pose` (joint targets at motion time t, 30 fps) for `seconds` after a settle, as the
  // physics replay does, and measures the standing figures.
  Figures Run(double seconds, const std::function<void(double, Eigen::VectorXd*)>& pose,
              std::vector<std::string> supports = {"left_ankle_roll_link",
                                                   "right_ankle_roll_link"}) const {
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
    build.pd_mode = PdMode::kStableContact;
    build.support_links = std::move(supports);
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
        figures.max_tracking_error_rad = std::max(figures.max_tracking_error_rad, error[k]);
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
    RecordProperty("max_pelvis_error_m", std::to_string(figures.max_pelvis_error_m));
    RecordProperty("max_tilt_rad", std::to_string(figures.max_tilt_rad));
    RecordProperty("max_ankle_error_rad", std::to_string(figures.max_ankle_error_rad));
    RecordProperty("max_tracking_error_rad", std::to_string(figures.max_tracking_error_rad));
  }

  core::LoadedRobot loaded_;
};

TEST_F(StableContactPdTest, StandsStillForTenSeconds) {
  ExpectStands(Run(10.0, [](double, Eigen::VectorXd*) {}));
}

TEST_F(StableContactPdTest, FallsWhenTheFeetAreNotHeldInThePrediction) {
  // Plain stable PD with the free-floating mass matrix: the ankles see only the feet and get a
  // few per cent of the torque they need (the pelvis never touches the floor before the fall).
  const Figures figures = Run(10.0, [](double, Eigen::VectorXd*) {}, {"pelvis"});
  EXPECT_GT(figures.max_tilt_rad, 0.5);
}

TEST_F(StableContactPdTest, RejectsAnUnknownSupportLink) {
  World world;
  RobotBuildOptions build;
  build.pd_mode = PdMode::kStableContact;
  build.support_links = {"left_foot_typo"};
  EXPECT_THROW(AddRobot(world, model(), build), std::invalid_argument);
}

TEST_F(StableContactPdTest, StandsWithAnElbowBent) {
  const int elbow = Q("right_elbow_pitch_joint");
  ExpectStands(
      Run(10.0, [elbow](double t, Eigen::VectorXd* q) { (*q)[elbow] = -0.5 * Ramp(t, 0.0, 1.0); }));
}

TEST_F(StableContactPdTest, SquatsSlowlyOnFlatFeet) {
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

TEST_F(StableContactPdTest, TorquesStayWithinTheEffortLimitAndSaturationIsReported) {
  // A 1.5-rad elbow step asks 20 × 1.5 = 30 times the 30 N·m limit.
  const int elbow = Q("right_elbow_pitch_joint");
  const Figures figures =
      Run(1.0, [elbow](double t, Eigen::VectorXd* q) { (*q)[elbow] = t >= 0.2 ? -1.5 : 0.0; });
  EXPECT_GT(figures.saturated_steps, 0);
  EXPECT_LE(figures.max_abs_torque_over_limit, 1.0 + 1e-12);
}

TEST_F(StableContactPdTest, IsDeterministic) {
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
