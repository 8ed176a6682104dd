#include "core/backend/played_recording.h"

#include <algorithm>
#include <stdexcept>

namespace rehearse::core {

void PlayedRecording::OnCycle(const Player& player, const Governor& governor) {
  if (has_previous_ && (times_s_.empty() || previous_motion_time_s_ > times_s_.back())) {
    times_s_.push_back(previous_motion_time_s_);
    positions_.push_back(governor.last_state().position);
  }
  if (player.phase() != PlayerPhase::kRampIn) {
    previous_motion_time_s_ = player.motion_time_s();
    has_previous_ = true;
  }
}

void PlayedRecording::Finish(const Player& player) {
  if (player.phase() == PlayerPhase::kDone && !times_s_.empty() &&
      times_s_.back() < player.duration_s()) {
    times_s_.push_back(player.duration_s());
    positions_.push_back(positions_.back());
  }
}

JointTrajectory PlayedRecording::ResampledAt(const std::vector<double>& times_s,
                                             const std::vector<std::string>& joint_names) const {
  if (times_s_.size() < 2) throw std::runtime_error("the backend played no motion");
  if (static_cast<Eigen::Index>(joint_names.size()) != positions_.front().size()) {
    throw std::invalid_argument("PlayedRecording: " + std::to_string(joint_names.size()) +
                                " joint names for states of " +
                                std::to_string(positions_.front().size()) + " joints");
  }
  JointTrajectory out;
  out.times_s = times_s;
  out.joint_names = joint_names;
  out.positions.resize(static_cast<Eigen::Index>(times_s.size()),
                       static_cast<Eigen::Index>(joint_names.size()));
  out.source = "played";
  size_t k = 0;
  for (size_t f = 0; f < times_s.size(); ++f) {
    const double t = times_s[f] - times_s.front();
    while (k + 2 < times_s_.size() && times_s_[k + 1] <= t) ++k;
    const double span = times_s_[k + 1] - times_s_[k];
    const double a = std::clamp(span > 0 ? (t - times_s_[k]) / span : 0.0, 0.0, 1.0);
    out.positions.row(static_cast<Eigen::Index>(f)) =
        ((1.0 - a) * positions_[k] + a * positions_[k + 1]).transpose();
  }
  return out;
}

}  // namespace rehearse::core
