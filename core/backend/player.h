#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/backend/governor.h"

namespace rehearse::core {

/// How a Player streams a motion.
struct PlayerOptions {
  /// Control rate (Hz): one Cycle() per period. Must match the governor's period.
  double rate_hz = 500.0;
  /// After the last frame, keep commanding it this long (s) so the joints settle on it.
  double hold_s = 0.5;
  /// A cycle whose period exceeds this many nominal periods counts as late.
  double late_factor = 1.5;
};

/// Timing of the cycles a Player was given, from the times passed to Cycle().
struct PlayerTiming {
  int64_t cycles = 0;
  /// Cycles whose period exceeded late_factor × the nominal period.
  int64_t late_cycles = 0;
  /// Largest |period − nominal period| (s).
  double max_jitter_s = 0.0;
  /// Mean and largest period (s).
  double mean_period_s = 0.0;
  double max_period_s = 0.0;
  /// Sum of squared jitter (s²), for the RMS.
  double jitter_sq_sum_s2 = 0.0;
  /// RMS of (period − nominal) over the cycles after the first (s).
  double rms_jitter_s() const;
};

/// What a Player is doing.
enum class PlayerPhase {
  /// The governor ramps from the latched pose to the first frame; motion time stands still.
  kRampIn,
  /// Streaming frames.
  kPlaying,
  /// Past the last frame, holding it for hold_s.
  kHolding,
  /// Finished normally.
  kDone,
  /// The governor stopped (request, watchdog, fault) and is at rest.
  kStopped,
};

/// Streams a trajectory through a Governor at a fixed control rate, linearly interpolating
/// between frames. The Player never touches a backend: the governor is its only way out.
/// Time is passed in (s, the caller's monotonic clock); the Player never reads a clock.
class Player {
 public:
  /// `times_s` strictly increasing (≥ 1 frame), `positions` one row per frame and one column
  /// per governor joint. Throws std::invalid_argument on sizes that disagree, non-increasing
  /// or non-finite times, or a rate that does not match the governor's period.
  Player(std::vector<double> times_s, Eigen::MatrixXd positions, Governor& governor,
         PlayerOptions options = {});

  /// One control cycle at `now_s`: picks the target for the motion time and hands it to
  /// the governor. Returns the governor's status.
  BackendStatus Cycle(double now_s);

  /// The interpolated frame at motion time t (s from the first frame; clamped to the motion).
  void Sample(double t, Eigen::VectorXd* q) const;

  PlayerPhase phase() const { return phase_; }
  /// True when done or stopped.
  bool finished() const { return phase_ == PlayerPhase::kDone || phase_ == PlayerPhase::kStopped; }
  /// Motion time reached (s from the first frame).
  double motion_time_s() const { return motion_time_s_; }
  double duration_s() const { return times_s_.back() - times_s_.front(); }
  double period_s() const { return 1.0 / options_.rate_hz; }
  const PlayerTiming& timing() const { return timing_; }
  /// The time passed to the last Cycle() (s).
  double last_time_s() const { return last_now_s_; }
  /// Frames (motion rows) passed so far.
  int frames_played() const { return frames_played_; }
  int num_frames() const { return static_cast<int>(times_s_.size()); }

 private:
  std::vector<double> times_s_;
  Eigen::MatrixXd positions_;
  Governor& governor_;
  PlayerOptions options_;
  PlayerPhase phase_ = PlayerPhase::kRampIn;
  double motion_time_s_ = 0.0;
  double last_now_s_ = 0.0;
  double hold_elapsed_s_ = 0.0;
  bool has_last_ = false;
  int frames_played_ = 0;
  Eigen::VectorXd target_;
  PlayerTiming timing_;
};

}  // namespace rehearse::core
