#include "core/backend/player.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace rehearse::core {

double PlayerTiming::rms_jitter_s() const {
  return cycles > 1 ? std::sqrt(jitter_sq_sum_s2 / static_cast<double>(cycles - 1)) : 0.0;
}

Player::Player(std::vector<double> times_s, Eigen::MatrixXd positions, Governor& governor,
               PlayerOptions options)
    : times_s_(std::move(times_s)),
      positions_(std::move(positions)),
      governor_(governor),
      options_(options) {
  if (times_s_.empty()) throw std::invalid_argument("player: the motion has no frames");
  if (positions_.rows() != static_cast<Eigen::Index>(times_s_.size()) ||
      positions_.cols() != governor_.num_joints()) {
    throw std::invalid_argument("player: positions must be " + std::to_string(times_s_.size()) +
                                " × " + std::to_string(governor_.num_joints()) + ", found " +
                                std::to_string(positions_.rows()) + " × " +
                                std::to_string(positions_.cols()));
  }
  for (size_t f = 0; f < times_s_.size(); ++f) {
    if (!std::isfinite(times_s_[f]) || (f > 0 && !(times_s_[f] > times_s_[f - 1]))) {
      throw std::invalid_argument("player: frame times must be finite and strictly increasing");
    }
  }
  if (!(options_.rate_hz > 0.0) || !std::isfinite(options_.rate_hz) ||
      std::abs(1.0 / options_.rate_hz - governor_.options().period_s) >
          1e-9 * governor_.options().period_s) {
    throw std::invalid_argument("player: rate_hz must be positive and match the governor period");
  }
  if (!(options_.hold_s >= 0.0) || !(options_.late_factor > 1.0)) {
    throw std::invalid_argument("player: hold_s must be ≥ 0 and late_factor > 1");
  }
  target_ = positions_.row(0).transpose();
}

void Player::Sample(double t, Eigen::VectorXd* q) const {
  const double time = times_s_.front() + std::clamp(t, 0.0, duration_s());
  const auto upper = std::upper_bound(times_s_.begin(), times_s_.end(), time);
  if (upper == times_s_.end()) {
    *q = positions_.row(positions_.rows() - 1).transpose();
    return;
  }
  if (upper == times_s_.begin()) {
    *q = positions_.row(0).transpose();
    return;
  }
  const auto f1 = static_cast<Eigen::Index>(upper - times_s_.begin());
  const Eigen::Index f0 = f1 - 1;
  const double t0 = times_s_[static_cast<size_t>(f0)];
  const double t1 = times_s_[static_cast<size_t>(f1)];
  const double s = (time - t0) / (t1 - t0);
  *q = ((1.0 - s) * positions_.row(f0) + s * positions_.row(f1)).transpose();
}

BackendStatus Player::Cycle(double now_s) {
  const double nominal = period_s();
  if (has_last_) {
    const double period = now_s - last_now_s_;
    const double jitter = period - nominal;
    timing_.max_jitter_s = std::max(timing_.max_jitter_s, std::abs(jitter));
    timing_.max_period_s = std::max(timing_.max_period_s, period);
    timing_.jitter_sq_sum_s2 += jitter * jitter;
    timing_.mean_period_s += (period - timing_.mean_period_s) / static_cast<double>(timing_.cycles);
    if (period > options_.late_factor * nominal) ++timing_.late_cycles;
  }
  ++timing_.cycles;
  has_last_ = true;
  last_now_s_ = now_s;

  // The motion advances by the nominal period per cycle: a late cycle does not skip frames,
  // so what the governor sees is the motion at its own rate.
  switch (phase_) {
    case PlayerPhase::kRampIn:
      if (!governor_.ramping_in()) phase_ = PlayerPhase::kPlaying;
      break;
    case PlayerPhase::kPlaying:
      motion_time_s_ = std::min(motion_time_s_ + nominal, duration_s());
      if (motion_time_s_ >= duration_s()) phase_ = PlayerPhase::kHolding;
      break;
    case PlayerPhase::kHolding:
      hold_elapsed_s_ += nominal;
      if (hold_elapsed_s_ >= options_.hold_s) phase_ = PlayerPhase::kDone;
      break;
    case PlayerPhase::kDone:
    case PlayerPhase::kStopped:
      break;
  }
  if (phase_ == PlayerPhase::kPlaying || phase_ == PlayerPhase::kHolding) {
    Sample(motion_time_s_, &target_);
    const double time = times_s_.front() + motion_time_s_;
    frames_played_ = static_cast<int>(
        std::upper_bound(times_s_.begin(), times_s_.end(), time + 1e-12) - times_s_.begin());
  }
  const BackendStatus status = governor_.Cycle(now_s, target_);
  if (governor_.state() == GovernorState::kStopped) phase_ = PlayerPhase::kStopped;
  return status;
}

}  // namespace rehearse::core
