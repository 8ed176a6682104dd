#include "hardware/emulators/joint_first_order_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rehearse::hardware {

JointFirstOrderModel::JointFirstOrderModel(const core::RobotModel& model,
                                           const std::vector<std::string>& joint_names,
                                           double time_constant_s, double step_s,
                                           const Eigen::VectorXd& initial_positions)
    : time_constant_s_(time_constant_s), step_s_(step_s) {
  if (!(time_constant_s > 0.0) || !(step_s > 0.0) || !std::isfinite(time_constant_s) ||
      !std::isfinite(step_s)) {
    throw std::invalid_argument("first-order joint model: time constant and step must be > 0");
  }
  const auto n = static_cast<Eigen::Index>(joint_names.size());
  if (initial_positions.size() != 0 && initial_positions.size() != n) {
    throw std::invalid_argument("first-order joint model: " + std::to_string(n) +
                                " initial positions expected");
  }
  lower_.resize(n);
  upper_.resize(n);
  velocity_limit_.resize(n);
  effort_limit_.resize(n);
  q_.resize(n);
  const Eigen::VectorXd defaults = model.default_positions();
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::string& name = joint_names[static_cast<size_t>(i)];
    const int k = model.FindPosition(name);
    if (k < 0) {
      throw std::invalid_argument("first-order joint model: '" + name +
                                  "' is not a moving joint of robot '" + model.name() + "'");
    }
    const core::Joint& joint = model.joint(model.joint_of_q(k));
    lower_[i] = joint.lower;
    upper_[i] = joint.upper;
    velocity_limit_[i] = joint.velocity_limit;
    effort_limit_[i] = joint.effort_limit;
    q_[i] = initial_positions.size() ? initial_positions[i] : defaults[k];
  }
  kp_default_ = 20.0 * effort_limit_;
  kp_ = kp_default_;
  kd_ = 0.05 * kp_default_;
  v_ = Eigen::VectorXd::Zero(n);
  effort_ = Eigen::VectorXd::Zero(n);
  q_ref_ = q_;
  v_ref_ = Eigen::VectorXd::Zero(n);
  effort_ff_ = Eigen::VectorXd::Zero(n);
}

void JointFirstOrderModel::SetTargets(const core::JointDeviceTargets& targets) {
  const Eigen::Index n = q_.size();
  if (targets.position.size() == n) q_ref_ = targets.position;
  v_ref_ = targets.velocity.size() == n ? targets.velocity : Eigen::VectorXd::Zero(n);
  effort_ff_ = targets.effort.size() == n ? targets.effort : Eigen::VectorXd::Zero(n);
  if (targets.kp.size() == n && targets.kd.size() == n) {
    kp_ = targets.kp;
    kd_ = targets.kd;
  }
}

bool JointFirstOrderModel::Advance() {
  for (Eigen::Index i = 0; i < q_.size(); ++i) {
    const double error = q_ref_[i] - q_[i];
    const double v =
        std::clamp(error / time_constant_s_ + v_ref_[i], -velocity_limit_[i], velocity_limit_[i]);
    // Exact step of the first-order lag when v is not clamped, so a coarse step cannot overshoot.
    const double alpha = 1.0 - std::exp(-step_s_ / time_constant_s_);
    const double dq =
        std::abs(v) < velocity_limit_[i] ? alpha * error + v_ref_[i] * step_s_ : v * step_s_;
    const double q_new = std::clamp(q_[i] + dq, lower_[i], upper_[i]);
    v_[i] = (q_new - q_[i]) / step_s_;
    q_[i] = q_new;
    effort_[i] = std::clamp(kp_[i] * (q_ref_[i] - q_[i]) - kd_[i] * v_[i] + effort_ff_[i],
                            -effort_limit_[i], effort_limit_[i]);
  }
  return q_.allFinite() && v_.allFinite();
}

void JointFirstOrderModel::GetState(Eigen::VectorXd* position, Eigen::VectorXd* velocity,
                                    Eigen::VectorXd* effort) const {
  *position = q_;
  *velocity = v_;
  *effort = effort_;
}

}  // namespace rehearse::hardware
