#include "core/backend/governor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace rehearse::core {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The largest speed toward a limit `distance` away that still lets the joint stop before it
// when it moves one more period at that speed and then brakes at `acceleration`:
// v·dt + v²/(2a) ≤ d. The discrete braking sum never exceeds that bound, and a joint obeying
// it at one cycle can obey it at the next while decelerating by at most a·dt, so the position
// band never forces a velocity jump.
double BrakingSpeed(double distance, double acceleration, double dt) {
  if (!(distance > 0.0)) return 0.0;
  if (std::isinf(distance)) return kInf;
  return acceleration * (-dt + std::sqrt(dt * dt + 2.0 * distance / acceleration));
}

void Require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("governor: " + what);
}

}  // namespace

std::string_view GovernorStateName(GovernorState state) {
  switch (state) {
    case GovernorState::kIdle:
      return "idle";
    case GovernorState::kRampIn:
      return "ramp-in";
    case GovernorState::kTracking:
      return "tracking";
    case GovernorState::kStopping:
      return "stopping";
    case GovernorState::kStopped:
      return "stopped";
  }
  return "unknown";
}

std::string_view StopCauseName(StopCause cause) {
  switch (cause) {
    case StopCause::kNone:
      return "none";
    case StopCause::kRequested:
      return "requested";
    case StopCause::kWatchdog:
      return "watchdog";
    case StopCause::kDeviceFault:
      return "device fault";
    case StopCause::kClockFault:
      return "clock fault";
  }
  return "unknown";
}

JointLimits JointLimitsFromModel(const RobotModel& model,
                                 const std::vector<std::string>& joint_names,
                                 const SafetyConfig& config) {
  const auto n = static_cast<Eigen::Index>(joint_names.size());
  JointLimits limits;
  limits.lower.resize(n);
  limits.upper.resize(n);
  limits.velocity.resize(n);
  limits.acceleration.resize(n);
  limits.effort.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::string& name = joint_names[static_cast<size_t>(i)];
    const int k = model.FindPosition(name);
    if (k < 0) {
      throw std::invalid_argument("joint '" + name + "' is not a moving joint of robot '" +
                                  model.name() + "'");
    }
    const Joint& joint = model.joint(model.joint_of_q(k));
    limits.lower[i] = joint.lower;
    limits.upper[i] = joint.upper;
    const auto& vo = config.joint_velocity.overrides;
    auto v = vo.find(name);
    limits.velocity[i] =
        v != vo.end() ? v->second : config.joint_velocity.limit_scale * joint.velocity_limit;
    const auto& ao = config.joint_acceleration.overrides;
    auto a = ao.find(name);
    const double default_a = joint.type == JointType::kPrismatic
                                 ? config.joint_acceleration.default_limit_m_s2
                                 : config.joint_acceleration.default_limit_rad_s2;
    limits.acceleration[i] = a != ao.end() ? a->second : default_a;
    limits.effort[i] = joint.effort_limit;
  }
  return limits;
}

Governor::Governor(Backend& backend, JointLimits limits, GovernorOptions options)
    : backend_(backend), limits_(std::move(limits)), options_(std::move(options)) {
  const Eigen::Index n = backend_.num_joints();
  Require(limits_.lower.size() == n && limits_.upper.size() == n && limits_.velocity.size() == n &&
              limits_.acceleration.size() == n && limits_.effort.size() == n,
          "limits need one entry per backend joint (" + std::to_string(n) + ")");
  Require(options_.kp.size() == options_.kd.size() &&
              (options_.kp.size() == 0 || options_.kp.size() == n),
          "kp and kd need one entry per backend joint or none");
  Require(std::isfinite(options_.period_s) && options_.period_s > 0.0,
          "period_s must be positive and finite");
  Require(std::isfinite(options_.position_margin) && options_.position_margin >= 0.0,
          "position_margin must be ≥ 0");
  Require(options_.velocity_scale > 0.0 && options_.velocity_scale <= 1.0 &&
              options_.acceleration_scale > 0.0 && options_.acceleration_scale <= 1.0 &&
              options_.ramp_in_velocity_scale > 0.0 && options_.ramp_in_velocity_scale <= 1.0,
          "velocity, acceleration and ramp-in scales must lie in (0, 1]");
  Require(std::isfinite(options_.watchdog_timeout_s) && options_.watchdog_timeout_s > 0.0,
          "watchdog_timeout_s must be positive and finite");
  Require(std::isfinite(options_.ramp_in_tolerance) && options_.ramp_in_tolerance > 0.0,
          "ramp_in_tolerance must be positive and finite");
  band_lower_.resize(n);
  band_upper_.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::string& name = backend_.joint_names()[static_cast<size_t>(i)];
    const double lo = limits_.lower[i];
    const double hi = limits_.upper[i];
    Require(!std::isnan(lo) && !std::isnan(hi) && lo <= hi && lo < kInf && hi > -kInf,
            "joint '" + name + "': position limits must satisfy lower ≤ upper");
    Require(std::isfinite(limits_.velocity[i]) && limits_.velocity[i] > 0.0,
            "joint '" + name + "': velocity limit must be positive and finite");
    Require(std::isfinite(limits_.acceleration[i]) && limits_.acceleration[i] > 0.0,
            "joint '" + name + "': acceleration limit must be positive and finite");
    Require(!std::isnan(limits_.effort[i]) && limits_.effort[i] >= 0.0,
            "joint '" + name + "': effort limit must be ≥ 0");
    double band_lo = lo + options_.position_margin;
    double band_hi = hi - options_.position_margin;
    if (band_lo > band_hi) band_lo = band_hi = 0.5 * (lo + hi);
    band_lower_[i] = band_lo;
    band_upper_[i] = band_hi;
  }
  velocity_max_ = limits_.velocity * options_.velocity_scale;
  acceleration_max_ = limits_.acceleration * options_.acceleration_scale;
  command_.position_ = Eigen::VectorXd::Zero(n);
  command_.velocity_ = Eigen::VectorXd::Zero(n);
  command_.effort_ = Eigen::VectorXd::Zero(n);
  command_.kp_ = options_.kp;
  command_.kd_ = options_.kd;
  target_ = Eigen::VectorXd::Zero(n);
  state_read_.Resize(static_cast<int>(n));
}

BackendStatus Governor::Admit(bool verdict_passed, bool force) {
  admitted_ = verdict_passed || force;
  return admitted_ ? BackendStatus::kOk : BackendStatus::kRefused;
}

BackendStatus Governor::Start(double time_s) {
  error_.clear();
  if (!admitted_) {
    error_ = "the motion failed the safety gate (force it to play anyway)";
    return BackendStatus::kRefused;
  }
  if (state_ != GovernorState::kIdle) return BackendStatus::kWrongState;
  if (!std::isfinite(time_s)) return BackendStatus::kBadCommand;
  if (backend_.lifecycle() == Lifecycle::kUnconfigured) {
    const BackendStatus status = backend_.Configure();
    if (status != BackendStatus::kOk) {
      error_ = backend_.last_error();
      return status;
    }
  }
  BackendStatus status = backend_.Activate(time_s);
  if (status != BackendStatus::kOk) {
    error_ = backend_.last_error();
    return status;
  }
  // A joint measured at its limit may read a hair beyond it (encoder noise, float32): only a
  // position further out than the margin is refused.
  const Eigen::VectorXd& latched = backend_.latched_positions();
  const double tolerance = std::max(options_.position_margin, 1e-6);
  for (Eigen::Index i = 0; i < latched.size(); ++i) {
    if (!(latched[i] >= limits_.lower[i] - tolerance &&
          latched[i] <= limits_.upper[i] + tolerance)) {
      error_ = "joint '" + backend_.joint_names()[static_cast<size_t>(i)] + "' is at " +
               std::to_string(latched[i]) + ", outside its limits [" +
               std::to_string(limits_.lower[i]) + ", " + std::to_string(limits_.upper[i]) + "]";
      (void)backend_.Deactivate();
      return BackendStatus::kOutOfLimits;
    }
  }
  command_.position_ = latched.cwiseMax(band_lower_).cwiseMin(band_upper_);
  command_.velocity_.setZero();
  command_.effort_.setZero();
  stats_ = GovernorStats{};
  stop_cause_ = StopCause::kNone;
  last_time_s_ = time_s;
  last_fresh_time_s_ = time_s;
  state_ = GovernorState::kRampIn;
  return BackendStatus::kOk;
}

void Governor::RequestStop(StopCause cause) {
  if (state_ == GovernorState::kIdle || stopping_or_stopped()) return;
  state_ = GovernorState::kStopping;
  stop_cause_ = cause;
  ++stats_.safe_stops;
}

BackendStatus Governor::Cycle(double time_s, const Eigen::VectorXd& target) {
  if (state_ == GovernorState::kIdle) return BackendStatus::kNotActive;
  ++stats_.cycles;
  const double period_s = options_.period_s;
  if (!std::isfinite(time_s) || time_s <= last_time_s_) {
    RequestStop(StopCause::kClockFault);
  } else {
    last_time_s_ = time_s;
  }

  const BackendStatus read = backend_.Read(last_time_s_, period_s, &state_read_);
  if (read == BackendStatus::kDeviceFault ||
      (read == BackendStatus::kOk && state_read_.fault_flags != 0)) {
    ++stats_.fault_reads;
    RequestStop(StopCause::kDeviceFault);
  } else if (read != BackendStatus::kOk) {
    ++stats_.read_failures;
  }
  if (read == BackendStatus::kOk && state_read_.fresh) {
    last_fresh_time_s_ = last_time_s_;
  } else {
    ++stats_.stale_reads;
  }
  const double age_s = last_time_s_ - last_fresh_time_s_;
  stats_.max_state_age_s = std::max(stats_.max_state_age_s, age_s);
  if (age_s > options_.watchdog_timeout_s) RequestStop(StopCause::kWatchdog);

  BackendStatus result = BackendStatus::kOk;
  if (target.size() != target_.size()) {
    ++stats_.bad_targets;
    target_ = command_.position_;
    result = BackendStatus::kBadCommand;
  } else {
    for (Eigen::Index i = 0; i < target.size(); ++i) {
      if (std::isfinite(target[i])) {
        target_[i] = target[i];
      } else {
        ++stats_.nonfinite_targets;
        target_[i] = command_.position_[i];
      }
    }
  }
  Limit(target_);

  const BackendStatus write = backend_.Write(last_time_s_, period_s, command_);
  if (write == BackendStatus::kOk) {
    ++stats_.commands_sent;
  } else {
    ++stats_.write_failures;
    if (write == BackendStatus::kDeviceFault) RequestStop(StopCause::kDeviceFault);
  }
  return result != BackendStatus::kOk ? result : write;
}

void Governor::Limit(const Eigen::VectorXd& target) {
  const double dt = options_.period_s;
  const bool stopping = stopping_or_stopped();
  const double speed_scale =
      state_ == GovernorState::kRampIn ? options_.ramp_in_velocity_scale : 1.0;
  bool moving = false;
  for (Eigen::Index i = 0; i < target.size(); ++i) {
    const double p = command_.position_[i];
    const double v = command_.velocity_[i];
    const double lo = band_lower_[i];
    const double hi = band_upper_[i];
    const double vmax = velocity_max_[i] * speed_scale;
    const double amax = acceleration_max_[i];

    double v_desired = 0.0;
    if (!stopping) {
      double x = target[i];
      if (x < lo || x > hi) {
        ++stats_.position_clamps;
        x = std::clamp(x, lo, hi);
      }
      const double gap = x - p;
      // Aim to arrive at the target able to stop there (no overshoot on a step).
      v_desired = std::clamp(gap / dt, -BrakingSpeed(-gap, amax, dt), BrakingSpeed(gap, amax, dt));
    }
    if (std::abs(v_desired) > vmax) ++stats_.velocity_limited;
    const double v_low = std::max({v - amax * dt, -vmax, -BrakingSpeed(p - lo, amax, dt)});
    const double v_high = std::min({v + amax * dt, vmax, BrakingSpeed(hi - p, amax, dt)});
    if (!stopping &&
        (v_desired < std::max(v - amax * dt, -vmax) || v_desired > std::min(v + amax * dt, vmax))) {
      ++stats_.acceleration_limited;
    }
    const double v_new = std::min(std::max(v_desired, v_low), v_high);
    const double p_new = std::clamp(p + v_new * dt, lo, hi);
    command_.position_[i] = p_new;
    command_.velocity_[i] = (p_new - p) / dt;
    if (command_.velocity_[i] != 0.0) moving = true;
  }
  if (state_ == GovernorState::kStopping && !moving) state_ = GovernorState::kStopped;
  if (state_ == GovernorState::kRampIn) {
    double remaining = 0.0;
    for (Eigen::Index i = 0; i < target.size(); ++i) {
      remaining = std::max(
          remaining,
          std::abs(std::clamp(target[i], band_lower_[i], band_upper_[i]) - command_.position_[i]));
    }
    if (remaining <= options_.ramp_in_tolerance) state_ = GovernorState::kTracking;
  }
}

BackendStatus Governor::Finish() {
  if (state_ == GovernorState::kIdle) return BackendStatus::kOk;
  state_ = GovernorState::kIdle;
  admitted_ = false;
  if (backend_.lifecycle() != Lifecycle::kActive) return BackendStatus::kOk;
  return backend_.Deactivate();
}

}  // namespace rehearse::core
