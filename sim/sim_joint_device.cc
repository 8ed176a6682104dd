#include "sim/sim_joint_device.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sim/robot_builder.h"
#include "sim/world.h"

namespace rehearse::sim {

SimJointDevice::SimJointDevice(const core::RobotModel& model, std::vector<std::string> joint_names,
                               const SimJointDeviceOptions& options,
                               const Eigen::VectorXd& initial_positions) {
  if (!(options.dt_s > 0.0) || !std::isfinite(options.dt_s) || options.solver_iterations < 1 ||
      !(options.stiffness_per_effort > 0.0) || !(options.damping_s >= 0.0)) {
    throw std::invalid_argument(
        "sim joint device: dt_s, solver_iterations and stiffness_per_effort must be positive, "
        "damping_s ≥ 0");
  }
  for (const std::string& name : joint_names) {
    const int k = model.FindPosition(name);
    if (k < 0) {
      throw std::invalid_argument("sim joint device: '" + name +
                                  "' is not a moving joint of robot '" + model.name() + "'");
    }
    q_index_.push_back(k);
  }
  const auto n = static_cast<Eigen::Index>(q_index_.size());
  if (initial_positions.size() != 0 && initial_positions.size() != n) {
    throw std::invalid_argument("sim joint device: " + std::to_string(n) +
                                " initial positions expected, found " +
                                std::to_string(initial_positions.size()));
  }
  WorldOptions world_options;
  world_options.dt_s = options.dt_s;
  world_options.solver_iterations = options.solver_iterations;
  world_options.warm_start_contacts = true;
  world_options.ground = false;
  if (!options.gravity) world_options.gravity_world.setZero();
  world_ = std::make_unique<World>(world_options);
  RobotBuildOptions build;
  build.fixed_base = true;
  build.self_collision = false;
  build.ground_collision = false;
  build.joint_limits = true;
  build.pd_mode = PdMode::kImplicit;
  build.warm_start_implicit_pd = true;
  robot_ = &AddRobot(*world_, model, build);

  Eigen::VectorXd q = model.default_positions();
  for (Eigen::Index i = 0; i < initial_positions.size(); ++i) {
    q[q_index_[static_cast<size_t>(i)]] = initial_positions[i];
  }
  robot_->SetState(Eigen::Isometry3d::Identity(), q);
  default_kp_ = options.stiffness_per_effort * model.effort_limits();
  default_kd_ = options.damping_s * default_kp_;
  effort_limits_ = model.effort_limits();
  kp_ = default_kp_;
  kd_ = default_kd_;
  q_ref_ = q;
  v_ref_ = Eigen::VectorXd::Zero(q.size());
  tau_ff_ = Eigen::VectorXd::Zero(q.size());
  robot_->SetPdGains(kp_, kd_);
  robot_->SetPdTargets(q_ref_, v_ref_, &tau_ff_);
}

SimJointDevice::~SimJointDevice() = default;

double SimJointDevice::step_s() const { return world_->dt_s(); }

double SimJointDevice::time_s() const { return world_->time_s(); }

void SimJointDevice::SetTargets(const core::JointDeviceTargets& targets) {
  const bool gains = targets.kp.size() == num_joints() && targets.kd.size() == num_joints();
  for (size_t i = 0; i < q_index_.size(); ++i) {
    const auto j = static_cast<Eigen::Index>(i);
    const int k = q_index_[i];
    if (j < targets.position.size()) q_ref_[k] = targets.position[j];
    v_ref_[k] = j < targets.velocity.size() ? targets.velocity[j] : 0.0;
    tau_ff_[k] = j < targets.effort.size()
                     ? std::clamp(targets.effort[j], -effort_limits_[k], effort_limits_[k])
                     : 0.0;
    kp_[k] = gains ? std::max(0.0, targets.kp[j]) : default_kp_[k];
    kd_[k] = gains ? std::max(0.0, targets.kd[j]) : default_kd_[k];
  }
  robot_->SetPdGains(kp_, kd_);
  robot_->SetPdTargets(q_ref_, v_ref_, &tau_ff_);
}

bool SimJointDevice::Advance() { return world_->Step() == StepStatus::kOk; }

void SimJointDevice::GetState(Eigen::VectorXd* position, Eigen::VectorXd* velocity,
                              Eigen::VectorXd* effort) const {
  const Eigen::VectorXd q = robot_->JointPositions();
  const Eigen::VectorXd v = robot_->JointVelocities();
  const Eigen::VectorXd& tau = robot_->applied_torques();
  const auto n = static_cast<Eigen::Index>(q_index_.size());
  position->resize(n);
  velocity->resize(n);
  effort->resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const int k = q_index_[static_cast<size_t>(i)];
    (*position)[i] = q[k];
    (*velocity)[i] = v[k];
    (*effort)[i] = tau[k];
  }
}

}  // namespace rehearse::sim
