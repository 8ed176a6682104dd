#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace rehearse::core {

class Governor;

/// Outcome of a backend or governor call on the control path (never an exception there).
enum class [[nodiscard]] BackendStatus{
    kOk,
    /// Configure() has not succeeded yet.
    kNotConfigured,
    /// A write (or activation-only call) while the backend is not active.
    kNotActive,
    /// A lifecycle call in the wrong state (e.g. Configure() while active).
    kWrongState,
    /// A command or state of the wrong size, or with values the backend cannot send.
    kBadCommand,
    /// The device could not be opened, or a send / receive failed.
    kIoError,
    /// The device did not answer in time.
    kTimeout,
    /// The device reports a fault (its fault flags are in JointState::fault_flags).
    kDeviceFault,
    /// The device speaks another protocol, version or joint count.
    kProtocolMismatch,
    /// The governor refused: a motion whose verdict failed, without force.
    kRefused,
    /// The measured start pose lies outside the position limits.
    kOutOfLimits,
};

/// "ok", "not configured", ... for messages.
std::string_view BackendStatusName(BackendStatus status);

/// The kinds of interface every joint has, ros2_control style: a joint `knee` has the state
/// interfaces `knee/position`, `knee/velocity`, `knee/effort` and the same command interfaces.
enum class InterfaceKind { kPosition, kVelocity, kEffort };

/// "position", "velocity" or "effort".
std::string_view InterfaceKindName(InterfaceKind kind);

/// `<joint>/<kind>` for every joint and kind, joint-major: j0/position, j0/velocity,
/// j0/effort, j1/position, ...
std::vector<std::string> InterfaceNames(const std::vector<std::string>& joint_names);

/// What a backend measured at one read. Vectors are in the backend's joint order; units are SI
/// (rad or m, rad/s or m/s, N·m or N).
struct JointState {
  Eigen::VectorXd position;
  Eigen::VectorXd velocity;
  Eigen::VectorXd effort;
  /// True when this read brought state newer than the previous read (a reply arrived, the
  /// simulation stepped). The governor's watchdog trips when state stays stale too long.
  bool fresh = false;
  /// Device fault flags (0: none). Their meaning is the device's; any bit stops the governor.
  uint32_t fault_flags = 0;

  /// Resizes every vector to n joints, zeroed.
  void Resize(int n);
  /// The value of a state interface by name (`knee/position`), given the backend's joint
  /// names; false when no such interface exists.
  bool Lookup(const std::vector<std::string>& joint_names, std::string_view interface,
              double* value) const;
};

/// A command that left a Governor: positions within the limits (with margin), velocities and
/// accelerations within theirs. Only a Governor can make one, so every command a backend
/// receives has passed it; there is no other way to call Backend::Write.
class GovernedCommand {
 public:
  /// Position targets (rad or m), one per joint.
  const Eigen::VectorXd& position() const { return position_; }
  /// Velocity of the command (rad/s or m/s): the feed-forward velocity of the target.
  const Eigen::VectorXd& velocity() const { return velocity_; }
  /// Feed-forward effort (N·m or N), within the effort limits.
  const Eigen::VectorXd& effort() const { return effort_; }
  /// Per-joint PD gains for the device, when the governor was given some (else empty: the
  /// device keeps its own). kp in N·m/rad or N/m, kd in N·m·s/rad or N·s/m.
  const Eigen::VectorXd& kp() const { return kp_; }
  const Eigen::VectorXd& kd() const { return kd_; }
  bool has_gains() const { return kp_.size() > 0; }
  int num_joints() const { return static_cast<int>(position_.size()); }

 private:
  friend class Governor;
  GovernedCommand() = default;
  GovernedCommand(const GovernedCommand&) = default;
  GovernedCommand& operator=(const GovernedCommand&) = default;

  Eigen::VectorXd position_;
  Eigen::VectorXd velocity_;
  Eigen::VectorXd effort_;
  Eigen::VectorXd kp_;
  Eigen::VectorXd kd_;
};

/// Where a backend is in its lifecycle (ros2_control's hardware component states).
enum class Lifecycle { kUnconfigured, kInactive, kActive };

/// A device that plays joint commands: the Bullet simulation, a joint controller over UDP, a
/// servo board. ros2_control meaning: Configure() (open the device, check it speaks our
/// protocol and has our joints) → Activate(time) (start; latches the measured positions) →
/// Read(time, period) / Write(time, period) at a fixed rate → Deactivate().
///
/// Control path: no call throws; failures come back as BackendStatus and, where there is more
/// to say, last_error(). Reads work when inactive or active; writes are refused unless active.
/// Writes take only a GovernedCommand, so commands reach a device only through a Governor.
///
/// Time is passed in (s, on the caller's monotonic clock); backends never read a clock to
/// decide what to send. Not thread-safe: one control loop owns a backend.
class Backend {
 public:
  /// A backend for these joints, in this order (the order of every state and command vector).
  explicit Backend(std::vector<std::string> joint_names);
  virtual ~Backend();
  Backend(const Backend&) = delete;
  Backend& operator=(const Backend&) = delete;

  /// Joint names, in the order of every vector.
  const std::vector<std::string>& joint_names() const { return joint_names_; }
  int num_joints() const { return static_cast<int>(joint_names_.size()); }
  /// State and command interface names (`<joint>/position` ...), see InterfaceNames.
  std::vector<std::string> state_interfaces() const { return InterfaceNames(joint_names_); }
  std::vector<std::string> command_interfaces() const { return InterfaceNames(joint_names_); }
  /// A short description for messages ("sim", "udp://127.0.0.1:9000").
  virtual std::string description() const = 0;

  Lifecycle lifecycle() const { return lifecycle_; }
  /// Unconfigured → inactive: opens the device. kWrongState unless unconfigured.
  BackendStatus Configure();
  /// Inactive → active: starts the device and reads it once; the positions read are latched
  /// (latched_positions) so motion starts from where the joints are. kWrongState unless
  /// inactive; a failed read fails the activation (the backend stays inactive).
  BackendStatus Activate(double time_s);
  /// Active → inactive: stops commanding (the device holds or goes passive as it does when its
  /// host is silent). kWrongState unless active.
  BackendStatus Deactivate();

  /// Reads the latest state into `state` (resized to num_joints()). kNotConfigured when
  /// unconfigured.
  BackendStatus Read(double time_s, double period_s, JointState* state);
  /// Sends a command. kNotActive unless active; kBadCommand when its size is wrong.
  BackendStatus Write(double time_s, double period_s, const GovernedCommand& command);

  /// Positions read at activation (empty before the first activation).
  const Eigen::VectorXd& latched_positions() const { return latched_positions_; }
  /// More about the last failure (empty when none was recorded).
  const std::string& last_error() const { return last_error_; }

 protected:
  /// Implementations: open / start / stop the device and move data. Called only in the right
  /// lifecycle state with correctly sized arguments.
  virtual BackendStatus OnConfigure() = 0;
  virtual BackendStatus OnActivate(double time_s) = 0;
  virtual BackendStatus OnDeactivate() = 0;
  virtual BackendStatus OnRead(double time_s, double period_s, JointState* state) = 0;
  virtual BackendStatus OnWrite(double time_s, double period_s, const GovernedCommand& command) = 0;
  /// Records a message for last_error().
  void SetError(std::string message) { last_error_ = std::move(message); }

 private:
  std::vector<std::string> joint_names_;
  Lifecycle lifecycle_ = Lifecycle::kUnconfigured;
  Eigen::VectorXd latched_positions_;
  std::string last_error_;
};

}  // namespace rehearse::core
