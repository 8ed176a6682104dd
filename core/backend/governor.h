#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/backend/backend.h"
#include "core/robot/robot_model.h"
#include "core/safety/safety_config.h"

namespace rehearse::core {

/// Hard limits per joint of a governor, in the backend's joint order. Position limits may be
/// infinite (continuous joints); the others must be positive and finite.
struct JointLimits {
  /// Position limits (rad or m).
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;
  /// Speed limits (rad/s or m/s).
  Eigen::VectorXd velocity;
  /// Acceleration limits (rad/s² or m/s²).
  Eigen::VectorXd acceleration;
  /// Effort limits (N·m or N), applied to feed-forward effort.
  Eigen::VectorXd effort;

  int size() const { return static_cast<int>(lower.size()); }
};

/// The model's limits for `joint_names` (URDF position, velocity and effort limits; the
/// acceleration limits of the safety config's joint_acceleration check, overrides included;
/// velocity limits scaled and overridden as in its joint_velocity check). Throws
/// std::invalid_argument naming a joint the model does not have as a moving joint.
JointLimits JointLimitsFromModel(const RobotModel& model,
                                 const std::vector<std::string>& joint_names,
                                 const SafetyConfig& config = {});

/// How a Governor limits commands.
struct GovernorOptions {
  /// The fixed control period (s). Velocities and accelerations of the command sequence are
  /// limited over this period whatever the times passed in (a late cycle moves no further).
  double period_s = 1.0 / 500.0;
  /// Commands stay this far inside each position limit (rad or m). A joint whose range is
  /// narrower than twice the margin is held at the middle of its range.
  double position_margin = 0.02;
  /// Fraction of the velocity and acceleration limits the command may use (0, 1].
  double velocity_scale = 1.0;
  double acceleration_scale = 1.0;
  /// While ramping in from the latched pose to the first target, this further fraction of the
  /// velocity limit.
  double ramp_in_velocity_scale = 0.25;
  /// The ramp-in ends when every joint is within this of its target (rad or m).
  double ramp_in_tolerance = 1e-3;
  /// Safe stop when no fresh state arrived for this long (s).
  double watchdog_timeout_s = 0.1;
  /// Optional per-joint PD gains passed to the device with every command (empty: none).
  Eigen::VectorXd kp;
  Eigen::VectorXd kd;
};

/// Where a Governor is.
enum class GovernorState {
  /// Not started: nothing is sent.
  kIdle,
  /// Moving from the latched pose to the first target at reduced speed.
  kRampIn,
  /// Following the targets (limited).
  kTracking,
  /// Decelerating to rest after a stop cause, within the acceleration limits.
  kStopping,
  /// At rest, holding the last command.
  kStopped,
};

/// Why a Governor stopped.
enum class StopCause {
  kNone,
  /// RequestStop() (Ctrl-C, SIGTERM, end of a run).
  kRequested,
  /// No fresh state within GovernorOptions::watchdog_timeout_s.
  kWatchdog,
  /// The device reported a fault.
  kDeviceFault,
  /// The time passed in went backwards, stood still or was not finite.
  kClockFault,
};

/// "idle", "ramp-in", "tracking", "stopping", "stopped".
std::string_view GovernorStateName(GovernorState state);
/// "none", "requested", "watchdog", "device fault", "clock fault".
std::string_view StopCauseName(StopCause cause);

/// Counts of what the governor saw and did since Start().
struct GovernorStats {
  int64_t cycles = 0;
  /// Commands the backend accepted / refused.
  int64_t commands_sent = 0;
  int64_t write_failures = 0;
  /// Reads that failed, and reads that brought no fresh state.
  int64_t read_failures = 0;
  int64_t stale_reads = 0;
  /// Joint-cycles where the target was moved inside the position band, where the velocity or
  /// acceleration limit (or braking before a position limit) shaped the command.
  int64_t position_clamps = 0;
  int64_t velocity_limited = 0;
  int64_t acceleration_limited = 0;
  /// Joint-cycles with a NaN or Inf target (held instead), and cycles whose target had the
  /// wrong size (held).
  int64_t nonfinite_targets = 0;
  int64_t bad_targets = 0;
  /// Cycles whose read reported device faults.
  int64_t fault_reads = 0;
  /// Safe stops begun (0 or 1 per run).
  int64_t safe_stops = 0;
  /// Longest time without fresh state (s).
  double max_state_age_s = 0.0;
};

/// The only way commands reach a backend. Sits between the Player (or any other source) and
/// the backend and guarantees, for every command it sends:
///   - position within [lower + margin, upper − margin],
///   - |Δposition| / period ≤ velocity limit · scale,
///   - |Δvelocity| / period ≤ acceleration limit · scale (velocity = Δposition / period),
/// whatever the targets (NaN, Inf, jumps, huge values, wrong size) and the times (late,
/// repeated, backwards). It keeps the joints able to brake before every position limit, so a
/// limit never forces a jump in velocity. It starts from the positions the backend latched at
/// activation, ramps in at reduced speed, refuses a motion whose safety verdict failed unless
/// forced, and stops safely (decelerates to rest within the limits, then holds) on request, on
/// its watchdog and on a device fault.
///
/// Control path: no method throws after construction; statuses are [[nodiscard]].
class Governor {
 public:
  /// Governs `backend` (not owned; must outlive the governor). Throws std::invalid_argument
  /// when the limits or gains do not have one entry per backend joint, a limit is NaN, a
  /// lower limit exceeds its upper one, a velocity or acceleration limit is not positive and
  /// finite, or an option is out of range.
  Governor(Backend& backend, JointLimits limits, GovernorOptions options = {});

  /// Clears the motion to play against its safety verdict. kRefused when the verdict failed
  /// and `force` is false; Start() is refused until a motion has been cleared.
  BackendStatus Admit(bool verdict_passed, bool force);

  /// Configures the backend if needed and activates it at `time_s`; the first command starts
  /// at the latched positions (clamped into the position band). kRefused before Admit() cleared
  /// a motion; kOutOfLimits when a latched position lies outside the hard limits by more than
  /// the position margin (the backend is deactivated again); the backend's status when it fails.
  BackendStatus Start(double time_s);

  /// One control cycle at `time_s`: reads the backend, runs the watchdog and fault checks,
  /// limits `target` (one position per joint, rad or m) into the next command and writes it.
  /// While stopping or stopped the target is ignored. A target of the wrong size or with
  /// non-finite entries is held (those joints aim at their last command). Returns kNotActive
  /// before Start(), kBadCommand for a target of the wrong size (the cycle still runs), else
  /// the write's status.
  BackendStatus Cycle(double time_s, const Eigen::VectorXd& target);

  /// Begins a safe stop (no effect when already stopping or stopped).
  void RequestStop(StopCause cause = StopCause::kRequested);

  /// Deactivates the backend (no-op when not started).
  BackendStatus Finish();

  GovernorState state() const { return state_; }
  StopCause stop_cause() const { return stop_cause_; }
  bool ramping_in() const { return state_ == GovernorState::kRampIn; }
  bool stopping_or_stopped() const {
    return state_ == GovernorState::kStopping || state_ == GovernorState::kStopped;
  }
  const GovernorStats& stats() const { return stats_; }
  const GovernorOptions& options() const { return options_; }
  const JointLimits& limits() const { return limits_; }
  /// The position band commands stay in: limits shrunk by the margin.
  const Eigen::VectorXd& band_lower() const { return band_lower_; }
  const Eigen::VectorXd& band_upper() const { return band_upper_; }
  /// The last command sent (or prepared, before the first write).
  const GovernedCommand& last_command() const { return command_; }
  /// The last state read.
  const JointState& last_state() const { return state_read_; }
  Backend& backend() { return backend_; }
  int num_joints() const { return backend_.num_joints(); }
  /// What went wrong in the last failed Start() (the backend's last_error() or which joint was
  /// out of limits).
  const std::string& last_error() const { return error_; }

 private:
  void Limit(const Eigen::VectorXd& target);

  Backend& backend_;
  JointLimits limits_;
  GovernorOptions options_;
  Eigen::VectorXd band_lower_, band_upper_, velocity_max_, acceleration_max_;
  GovernorState state_ = GovernorState::kIdle;
  StopCause stop_cause_ = StopCause::kNone;
  bool admitted_ = false;
  double last_time_s_ = 0.0;
  double last_fresh_time_s_ = 0.0;
  GovernedCommand command_;
  JointState state_read_;
  Eigen::VectorXd target_;
  GovernorStats stats_;
  std::string error_;
};

}  // namespace rehearse::core
