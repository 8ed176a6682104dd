#pragma once

// A standing-robot harness shared by the PD-mode tests: plays a motion on humanoid58 the way
// the physics replay does (fingers locked, no self-collision, kp = 20 × effort limit,
// kd = 0.05 × kp, 240 Hz unless the world options say otherwise, a 0.5-s settle) and measures
// how well it stands.

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/robot/robot_model.h"
#include "core/trajectory/joint_trajectory.h"
#include "sim/link_hulls.h"
#include "sim/robot_builder.h"
#include "sim/world.h"

namespace rehearse::sim::testing {

inline constexpr double kRateHz = 240.0;
inline constexpr double kSettleS = 0.5;

inline double Ramp(double t, double t0, double t1) {
  return t <= t0 ? 0.0 : t >= t1 ? 1.0 : 0.5 - 0.5 * std::cos(M_PI * (t - t0) / (t1 - t0));
}

/// What RunStanding measured after the settle.
struct StandingFigures {
  double max_pelvis_error_m = 0.0;  // |z − commanded z|
  double max_tilt_rad = 0.0;
  double max_ankle_error_rad = 0.0;
  double max_tracking_error_rad = 0.0;  // every tracked joint
  int non_foot_contacts = 0;
  int saturated_steps = 0;
  double max_abs_torque_over_limit = 0.0;  // max |τ| / effort limit over tracked joints
  Eigen::VectorXd q_end;
  int64_t held_steps = 0;   // steps with the supports held (RobotBuildOptions::hold_supports)
  int64_t split_steps = 0;  // steps taken in substeps (WorldOptions::release_substeps)
  int64_t steps = 0;        // all steps, the settle included
};

/// Plays `pose` (joint targets at motion time t, 30 fps) for `seconds` after the settle with
/// `iterations` solver iterations; `configure` chooses the PD mode on the build options and
/// `configure_world` (when set) the world options (time step, substeps).
inline StandingFigures RunStanding(
    const core::RobotModel& robot_model, double seconds,
    const std::function<void(double, Eigen::VectorXd*)>& pose, int iterations,
    const std::function<void(RobotBuildOptions*)>& configure,
    const std::function<void(WorldOptions*)>& configure_world = nullptr) {
  const int nq = robot_model.num_positions();
  core::BoundTrajectory motion;
  const int frames = static_cast<int>(std::round(seconds * 30)) + 1;
  motion.q.resize(frames, nq);
  for (int f = 0; f < frames; ++f) {
    motion.times_s.push_back(f / 30.0);
    Eigen::VectorXd q = robot_model.default_positions();
    pose(f / 30.0, &q);
    motion.q.row(f) = q.transpose();
  }
  const LinkHulls hulls(robot_model);
  const std::vector<int> feet = FindFootLinks(robot_model, hulls, {});
  const std::vector<Eigen::Isometry3d> bases = MotionBasePoses(robot_model, hulls, feet, motion);

  WorldOptions world_options;
  world_options.dt_s = 1.0 / kRateHz;
  world_options.solver_iterations = iterations;
  world_options.warm_start_contacts = true;
  if (configure_world) configure_world(&world_options);
  const double rate_hz = 1.0 / world_options.dt_s;
  World world(world_options);
  RobotBuildOptions build;
  build.self_collision = false;
  build.joint_limits = false;
  configure(&build);
  std::vector<bool> tracked(static_cast<size_t>(nq), true);
  for (int k = 0; k < nq; ++k) {
    const std::string& name = robot_model.joint(robot_model.joint_of_q(k)).name;
    if (name.rfind("L_", 0) == 0 || name.rfind("R_", 0) == 0) {
      build.locked_joints[name] = 0.0;
      tracked[static_cast<size_t>(k)] = false;
    }
  }
  SimRobot& robot = AddRobot(world, robot_model, build);
  const Eigen::VectorXd kp = 20.0 * robot_model.effort_limits();
  robot.SetPdGains(kp, 0.05 * kp);
  Eigen::Isometry3d X_start = bases.front();
  X_start.translation().z() += 1e-3;  // clear of the floor; the settle puts it down
  robot.SetState(X_start, motion.q.row(0).transpose());

  const int ankles[] = {robot_model.FindPosition("left_ankle_pitch_joint"),
                        robot_model.FindPosition("right_ankle_pitch_joint"),
                        robot_model.FindPosition("left_ankle_roll_joint"),
                        robot_model.FindPosition("right_ankle_roll_joint")};
  const Eigen::VectorXd effort = robot_model.effort_limits();
  StandingFigures figures;
  const auto steps = static_cast<int>(std::ceil((kSettleS + seconds) * rate_hz - 1e-9));
  size_t segment = 0;
  for (int step = 0; step < steps; ++step) {
    const double t_sim = step / rate_hz;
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
  figures.held_steps = robot.held_steps();
  figures.split_steps = world.num_split_steps();
  figures.steps = world.num_steps();
  return figures;
}

/// The standing criteria: pelvis within 2 cm, tilt under 0.05 rad, ankles within 0.03 rad,
/// only the feet on the floor.
inline void ExpectStands(const StandingFigures& figures) {
  EXPECT_LT(figures.max_pelvis_error_m, 0.02);
  EXPECT_LT(figures.max_tilt_rad, 0.05);
  EXPECT_LT(figures.max_ankle_error_rad, 0.03);
  EXPECT_EQ(figures.non_foot_contacts, 0);
}

}  // namespace rehearse::sim::testing
