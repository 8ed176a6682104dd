#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/backend/governor.h"
#include "core/backend/player.h"
#include "core/trajectory/joint_trajectory.h"

namespace rehearse::core {

/// What a backend reported while a Player played a trajectory through a Governor, stamped with
/// motion time: the state read in cycle k+1 is where the device got to with cycle k's command,
/// so each state is stamped with the motion time of the cycle before (ramp-in cycles, whose
/// motion time stands still, are left out). Feed it every cycle (OnCycle), then Finish().
class PlayedRecording {
 public:
  /// After each Player::Cycle (a control-loop hook).
  void OnCycle(const Player& player, const Governor& governor);

  /// After the loop: the last command's result is read by no further cycle, so a play that
  /// finished holds the last state read to the end of the motion.
  void Finish(const Player& player);

  /// States recorded so far.
  size_t size() const { return times_s_.size(); }

  /// The recorded positions at `times_s` (the first at motion time 0), linearly interpolated
  /// and held past the ends, with `joint_names` as columns (one per governor joint). Throws
  /// std::runtime_error when fewer than two states were recorded and std::invalid_argument when
  /// the names do not match the states' size.
  JointTrajectory ResampledAt(const std::vector<double>& times_s,
                              const std::vector<std::string>& joint_names) const;

 private:
  std::vector<double> times_s_;
  std::vector<Eigen::VectorXd> positions_;
  bool has_previous_ = false;
  double previous_motion_time_s_ = 0.0;
};

}  // namespace rehearse::core
