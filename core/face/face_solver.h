#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/face/blendshape_track.h"
#include "core/face/servo_map.h"
#include "core/robot/robot_model.h"
#include "core/safety/safety_config.h"
#include "core/trajectory/joint_trajectory.h"

namespace rehearse::core {

/// Weights and limits of the per-frame servo solve.
struct FaceSolverOptions {
  /// Weight of (u − u_previous)² against the fit (u − target)², in normalised servo units.
  double smoothness = 0.1;
  /// Weight of (u_left − u_right)² for a mirrored pair whose targets agree ...
  double symmetry = 1.0;
  /// ... fading linearly to 0 as the targets differ by this much (normalised units): the
  /// term keeps a symmetric face symmetric and leaves an asymmetric one alone.
  double symmetry_tolerance = 0.1;
  /// Per-servo speed limit (joint units/s, id order); empty: none. Applied as bounds.
  std::vector<double> velocity_limits;
  /// Per-servo acceleration limit (joint units/s², second difference); empty: none.
  std::vector<double> acceleration_limits;
  /// Fraction of the velocity and acceleration limits the solve may use (margin for the gate).
  double limit_fraction = 0.95;
};

/// Sets `options`' speed and acceleration limits for the servos of `spec` (id order): each
/// servo's joint velocity limit from `head`, and the gate's default acceleration limit from
/// `safety` (rad/s² or m/s² by joint type), so a mapped track passes the gate's rate checks.
/// Throws std::invalid_argument naming a servo whose joint `head` lacks.
void SetServoRateLimits(const ServoSpec& spec, const RobotModel& head, const SafetyConfig& safety,
                        FaceSolverOptions* options);

/// Why a servo could not reach its target in a frame.
enum class ServoBound : std::uint8_t { kNone, kRange, kVelocity, kAcceleration };

/// "none", "range", "velocity" or "acceleration".
std::string_view ServoBoundName(ServoBound bound);

/// The per-frame solve: for a face input x, the servo vector u within its bounds minimising
///   Σ_j (u_j − t_j)² + smoothness Σ_j (u_j − u_prev,j)² + Σ_pairs w_p (u_a − u_b)²,
/// t = signed_weights · x, subject to the range, and to the speed and acceleration limits as
/// bounds around the previous frames. The Hessian is block diagonal (1×1 servos, 2×2 mirrored
/// pairs), so each block is solved exactly: the unconstrained minimum, else the best of the
/// box edges. No allocation per frame. Not thread-safe (holds the previous frames).
class FaceSolver {
 public:
  /// Keeps a reference to `map`, which must outlive the solver. Throws std::invalid_argument
  /// when limit vectors have the wrong size or non-positive entries.
  FaceSolver(const ServoMap& map, FaceSolverOptions options);

  /// Forgets the previous frames (the next frame is solved without smoothness or rate bounds).
  void Reset();

  /// Solves one frame at `time_s` (strictly after the previous frame's) for the face input
  /// `x` (kNumFaceInputs values); returns the servo positions in joint units.
  const Eigen::VectorXd& Solve(const Eigen::Ref<const Eigen::VectorXd>& x, double time_s);

  /// Of the last frame: the normalised targets, the solution, and per servo the bound that
  /// kept it from its target (kNone when it reached it).
  const Eigen::VectorXd& target() const { return target_; }
  const Eigen::VectorXd& normalised() const { return u_; }
  const std::vector<ServoBound>& bounds() const { return bound_; }

 private:
  void SolveSingle(int j, double lambda);
  void SolvePair(int a, int b, double lambda, double w);

  const ServoMap& map_;
  FaceSolverOptions options_;
  Eigen::VectorXd u_velocity_limit_;
  Eigen::VectorXd u_acceleration_limit_;
  Eigen::VectorXd target_, u_, u_prev_, u_prev2_, lo_, hi_, positions_;
  std::vector<ServoBound> lo_bound_, hi_bound_, bound_;
  std::vector<bool> in_pair_;
  int frames_ = 0;
  double time_prev_ = 0.0, dt_prev_ = 0.0;
};

/// Where a servo could not reach what the face asked for: a run of frames with one bound.
struct SaturationEvent {
  int servo = 0;
  std::string joint;
  ServoBound bound = ServoBound::kRange;
  int first_frame = 0;
  int last_frame = 0;
  /// The frame where the shortfall was largest, its time, the position asked for and the
  /// position reached there (joint units), and the shortfall |asked − reached|.
  int worst_frame = 0;
  double worst_time_s = 0.0;
  double requested = 0.0;
  double reached = 0.0;
  double shortfall = 0.0;
};

/// How much of its range a servo used over a track.
struct ServoUsage {
  double min = 0.0;
  double max = 0.0;
  /// (max − min) / (upper − lower).
  double range_fraction = 0.0;
  /// Frames held at a bound (of any kind).
  int saturated_frames = 0;
};

/// A track mapped onto the servos.
struct FaceMapResult {
  /// The servo trajectory: the track's times, one column per servo joint (joint units).
  JointTrajectory servos;
  std::vector<SaturationEvent> events;
  /// Per servo, id order.
  std::vector<ServoUsage> usage;
  /// The face the servos show (ServoMap::Reconstruct), per frame.
  BlendshapeTrack reconstructed;
};

/// Maps every frame of `track` with one FaceSolver; events are runs of consecutive frames where
/// a servo is held by the same bound with a shortfall above `min_shortfall` (normalised units).
FaceMapResult MapFaceTrack(const ServoMap& map, const BlendshapeTrack& track,
                           const FaceSolverOptions& options, double min_shortfall = 1e-3);

}  // namespace rehearse::core
