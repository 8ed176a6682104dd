#include "sim/physics_replay.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include <BulletDynamics/Featherstone/btMultiBody.h>

#include "core/robot/kinematics.h"
#include "sim/link_hulls.h"
#include "sim/robot_builder.h"
#include "sim/world.h"

namespace rehearse::sim {
namespace {

// The motion's command at time t: linear interpolation of q and of the base pose, with the
// segment's finite-difference velocities.
struct Command {
  Eigen::VectorXd q;
  Eigen::VectorXd v;
  Eigen::Isometry3d X_world_root = Eigen::Isometry3d::Identity();
  Eigen::Vector3d v_world_root = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_world_root = Eigen::Vector3d::Zero();
  // The motion frame nearest to t, for reports.
  int frame = 0;
};

class Interpolator {
 public:
  Interpolator(const core::BoundTrajectory& motion, const std::vector<Eigen::Isometry3d>& bases)
      : motion_(motion), bases_(bases) {}

  // Fills `out` for time t (clamped to the motion); holds still before the first frame.
  void At(double t, bool hold_first, Command* out) {
    const std::vector<double>& times = motion_.times_s;
    const int last = motion_.num_frames() - 1;
    if (hold_first || last == 0 || t <= times.front()) {
      out->q = motion_.q.row(0).transpose();
      out->v.setZero(out->q.size());
      out->X_world_root = bases_.front();
      out->v_world_root.setZero();
      out->w_world_root.setZero();
      out->frame = 0;
      return;
    }
    if (t >= times.back()) {
      out->q = motion_.q.row(last).transpose();
      out->v.setZero(out->q.size());
      out->X_world_root = bases_.back();
      out->v_world_root.setZero();
      out->w_world_root.setZero();
      out->frame = last;
      return;
    }
    while (segment_ + 1 < last && times[static_cast<size_t>(segment_ + 1)] <= t) ++segment_;
    const int i = segment_;
    const double t0 = times[static_cast<size_t>(i)];
    const double t1 = times[static_cast<size_t>(i + 1)];
    const double h = t1 - t0;
    const double s = (t - t0) / h;
    out->q = (1.0 - s) * motion_.q.row(i).transpose() + s * motion_.q.row(i + 1).transpose();
    out->v = (motion_.q.row(i + 1) - motion_.q.row(i)).transpose() / h;
    const Eigen::Isometry3d& A = bases_[static_cast<size_t>(i)];
    const Eigen::Isometry3d& B = bases_[static_cast<size_t>(i + 1)];
    const Eigen::Quaterniond qa(A.linear());
    const Eigen::Quaterniond qb(B.linear());
    out->X_world_root = Eigen::Isometry3d::Identity();
    out->X_world_root.translation() = (1.0 - s) * A.translation() + s * B.translation();
    out->X_world_root.linear() = qa.slerp(s, qb).toRotationMatrix();
    out->v_world_root = (B.translation() - A.translation()) / h;
    const Eigen::AngleAxisd delta(B.linear() * A.linear().transpose());
    out->w_world_root = delta.axis() * delta.angle() / h;
    out->frame = s < 0.5 ? i : i + 1;
  }

 private:
  const core::BoundTrajectory& motion_;
  const std::vector<Eigen::Isometry3d>& bases_;
  int segment_ = 0;
};

// Rotation vector taking orientation `from` to `to`, in the world frame.
Eigen::Vector3d RotationError(const Eigen::Matrix3d& to, const Eigen::Matrix3d& from) {
  const Eigen::AngleAxisd error(to * from.transpose());
  return error.axis() * error.angle();
}

}  // namespace

std::vector<std::string> FingerJoints(const core::RobotModel& model) {
  std::vector<std::string> fingers;
  for (const core::Joint& joint : model.joints()) {
    if (joint.q_index >= 0 && (joint.name.rfind("L_", 0) == 0 || joint.name.rfind("R_", 0) == 0)) {
      fingers.push_back(joint.name);
    }
  }
  return fingers;
}

PhysicsReplayCheck::PhysicsReplayCheck(core::SafetyConfig::PhysicsReplay params,
                                       std::vector<std::string> foot_links)
    : params_(params), foot_links_(std::move(foot_links)) {}

core::CheckOutcome PhysicsReplayCheck::Run(const core::MotionInput& input) const {
  const core::RobotModel& model = input.model;
  const core::BoundTrajectory& motion = input.motion;
  const LinkHulls hulls(model);
  const std::vector<int> feet = FindFootLinks(model, hulls, foot_links_);
  const std::vector<Eigen::Isometry3d> bases = MotionBasePoses(model, hulls, feet, motion);
  const bool assisted = motion.base_poses.has_value();

  WorldOptions world_options;
  world_options.dt_s = 1.0 / params_.rate_hz;
  world_options.solver_iterations =
      assisted ? params_.assisted_solver_iterations : params_.solver_iterations;
  world_options.warm_start_contacts = true;
  if (!assisted) {
    world_options.release_substeps =
        std::max(1, static_cast<int>(std::ceil(params_.release_rate_hz / params_.rate_hz - 1e-9)));
  }
  World world(world_options);
  RobotBuildOptions build;
  build.fixed_base = false;
  build.self_collision = false;  // the self_collision check covers it, kinematically
  build.joint_limits = false;    // the joint_position check covers limits; here: dynamics
  // Explicit PD torques stiff enough to hold 55 kg on two ankles diverge on the light links
  // at this step. A robot standing free gets the contact-aware stable PD: it predicts the end
  // of the step with the mass matrix and the stance feet held (sim/contact_stable_pd.h), so
  // Bullet only solves the contacts. Its prediction knows nothing of the assisting base
  // wrench, so an assisted replay solves the same PD law as warm-started constraint rows.
  if (assisted) {
    build.pd_mode = PdMode::kImplicit;
    build.warm_start_implicit_pd = true;
  } else {
    build.pd_mode = PdMode::kStableContact;
    build.hold_supports = params_.hold_stance;
    for (int link : feet) build.support_links.push_back(model.link(link).name);
  }
  std::vector<bool> tracked(static_cast<size_t>(model.num_positions()), true);
  if (params_.lock_fingers) {
    for (const std::string& finger : FingerJoints(model)) {
      const int k = model.FindPosition(finger);
      build.locked_joints[finger] = motion.q(0, k);
      tracked[static_cast<size_t>(k)] = false;
    }
  }
  SimRobot& robot = AddRobot(world, model, build);
  const Eigen::VectorXd q0 = motion.q.row(0).transpose();
  const Eigen::VectorXd kp = params_.stiffness_per_effort * model.effort_limits();
  robot.SetPdGains(kp, params_.damping_s * kp);
  // A commanded pose that starts inside the floor would be thrown out of it by the contact
  // solver: start lifted just clear of the floor instead and let the replay settle it.
  Eigen::Isometry3d X_start = bases.front();
  {
    const std::vector<Eigen::Isometry3d> X_world_link = core::ForwardKinematics(model, X_start, q0);
    double lowest = std::numeric_limits<double>::infinity();
    for (size_t l = 0; l < X_world_link.size(); ++l) {
      lowest = std::min(lowest, hulls.LowestZ(static_cast<int>(l), X_world_link[l]));
    }
    if (std::isfinite(lowest) && lowest < 0.0) X_start.translation().z() -= lowest;
  }
  robot.SetState(X_start, q0);

  std::vector<bool> is_foot(model.links().size(), false);
  for (int link : feet) is_foot[static_cast<size_t>(link)] = true;

  core::ViolationCollector collector(std::string(name()), "");
  Interpolator interpolator(motion, bases);
  Command command;
  const double t_start = motion.times_s.front();
  const double settle_s = std::max(0.0, params_.settle_s);
  const double total_s = settle_s + (motion.times_s.back() - t_start);
  const auto steps = static_cast<int64_t>(std::ceil(total_s * params_.rate_hz - 1e-9));
  btMultiBody* multibody = robot.bullet_multibody();

  double max_tracking = 0.0;
  double max_force = 0.0;
  double max_torque = 0.0;
  double sum_force = 0.0;
  int64_t played = 0;
  int64_t executed = 0;
  std::string fall;
  robot.ResetSaturationCounts();
  for (int64_t step = 0; step < steps; ++step) {
    const double t_sim = static_cast<double>(step) / params_.rate_hz;
    const bool settling = t_sim < settle_s;
    const double t_motion = t_start + std::max(0.0, t_sim - settle_s);
    interpolator.At(t_motion, settling, &command);
    robot.SetPdTargets(command.q, command.v);

    const Eigen::Isometry3d X_world_root = robot.BasePose();
    if (assisted) {
      const BaseVelocity velocity = robot.BaseVelocityWorld();
      const Eigen::Vector3d force =
          params_.assist_linear_stiffness *
              (command.X_world_root.translation() - X_world_root.translation()) +
          params_.assist_linear_damping * (command.v_world_root - velocity.v_world_root);
      const Eigen::Vector3d torque =
          params_.assist_angular_stiffness *
              RotationError(command.X_world_root.linear(), X_world_root.linear()) +
          params_.assist_angular_damping * (command.w_world_root - velocity.w_world_root);
      multibody->addBaseForce(btVector3(force.x(), force.y(), force.z()));
      multibody->addBaseTorque(btVector3(torque.x(), torque.y(), torque.z()));
      if (!settling) {
        max_force = std::max(max_force, force.norm());
        max_torque = std::max(max_torque, torque.norm());
        sum_force += force.norm();
      }
    }
    if (world.Step() != StepStatus::kOk) {
      collector.Add(model.link(0).name, command.frame,
                    motion.times_s[static_cast<size_t>(command.frame)],
                    std::numeric_limits<double>::quiet_NaN(), 0.0, 1.0, "",
                    "simulation diverged (non-finite state)");
      fall = "diverged";
      break;
    }
    ++executed;
    if (!settling) ++played;

    // Fall and tracking, measured against the command of this step.
    const int frame = command.frame;
    const double t_report = motion.times_s[static_cast<size_t>(frame)];
    const Eigen::Isometry3d X_after = robot.BasePose();
    const double drop = command.X_world_root.translation().z() - X_after.translation().z();
    if (drop > params_.max_pelvis_drop_m) {
      collector.Add(model.link(0).name, frame, t_report, drop, params_.max_pelvis_drop_m, drop, "m",
                    "fall: root link dropped");
      fall = "root link dropped";
    }
    const double tilt =
        Eigen::AngleAxisd(X_after.linear() * command.X_world_root.linear().transpose()).angle();
    if (tilt > params_.max_tilt_rad) {
      collector.Add(model.link(0).name, frame, t_report, tilt, params_.max_tilt_rad, tilt, "rad",
                    "fall: root link tilted");
      fall = "root link tilted";
    }
    if (params_.fail_on_non_foot_contact) {
      for (const Contact& contact : robot.GroundContacts()) {
        if (contact.link_a >= 0 && !is_foot[static_cast<size_t>(contact.link_a)]) {
          collector.Add(model.link(contact.link_a).name, frame, t_report, contact.distance_m, 0.0,
                        1.0, "m", "fall: non-foot link on the floor");
          fall = "non-foot link on the floor";
        }
      }
    }
    const Eigen::VectorXd error = (robot.JointPositions() - command.q).cwiseAbs();
    for (int k = 0; k < model.num_positions(); ++k) {
      if (!tracked[static_cast<size_t>(k)]) continue;
      max_tracking = std::max(max_tracking, error[k]);
      if (error[k] > params_.max_tracking_error_rad) {
        const bool prismatic = model.joint(model.joint_of_q(k)).type == core::JointType::kPrismatic;
        collector.Add(model.joint(model.joint_of_q(k)).name, frame, t_report, error[k],
                      params_.max_tracking_error_rad, error[k], prismatic ? "m" : "rad",
                      "tracking error");
      }
    }
    if (!fall.empty()) break;
  }

  core::CheckOutcome outcome;
  outcome.check = std::string(name());
  outcome.violations = collector.Finish();
  outcome.passed = outcome.violations.empty();
  outcome.figures["sim_steps"] = static_cast<double>(played);
  outcome.figures["max_tracking_error_rad"] = max_tracking;
  if (!assisted) {
    outcome.figures["held_stance_fraction"] =
        executed > 0 ? static_cast<double>(robot.held_steps()) / static_cast<double>(executed)
                     : 0.0;
  }
  if (assisted) {
    outcome.figures["max_assist_force_n"] = max_force;
    outcome.figures["max_assist_torque_nm"] = max_torque;
    outcome.figures["mean_assist_force_n"] =
        played > 0 ? sum_force / static_cast<double>(played) : 0.0;
    outcome.notes.push_back("base held to the motion's base trajectory by a soft constraint");
  } else {
    outcome.notes.push_back("base free: the robot stands on its own");
  }
  if (!fall.empty()) {
    char line[160];
    std::snprintf(line, sizeof(line), "replay stopped at t = %.3f s: %s",
                  static_cast<double>(played) / params_.rate_hz + t_start, fall.c_str());
    outcome.notes.push_back(line);
  }
  const Eigen::VectorXi& saturation = robot.saturation_counts();
  for (int k = 0; k < model.num_positions(); ++k) {
    if (saturation[k] == 0) continue;
    char line[200];
    std::snprintf(line, sizeof(line), "%s at its effort limit in %d of %lld steps",
                  model.joint(model.joint_of_q(k)).name.c_str(), saturation[k],
                  static_cast<long long>(executed));
    outcome.notes.push_back(line);
  }
  return outcome;
}

}  // namespace rehearse::sim
