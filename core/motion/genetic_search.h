#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/motion/upper_body_ik.h"
#include "core/robot/robot_model.h"

namespace rehearse::core {

/// One stage of the genetic local search: the joints it varies and the fitness threshold F_i
/// below which it counts as converged.
struct GaStage {
  std::string name;
  /// Joint names (moving joints of the robot) the stage encodes as genes.
  std::vector<std::string> joints;
  /// F_i: the stage is done when its fitness f_i ≤ threshold (dimensionless, see GaFitness).
  double threshold = 0.001;
};

/// Settings of the genetic local search (`ga:` in retarget.yaml; defaults documented there).
struct GaOptions {
  /// Off: Retarget keeps the IK result.
  bool enabled = true;
  /// The stages, run in order in every round (default: GA_body, GA_elbow, GA_wrist of the
  /// paper's Algorithm 1 for a GR1-named humanoid, DefaultGaStages()).
  std::vector<GaStage> stages;
  /// Individuals per generation (≥ 4) and generations per stage (≥ 1).
  int population = 16;
  int generations = 8;
  /// Largest number of rounds of all stages (Algorithm 1's repeat loop; ≥ 1).
  int max_rounds = 2;
  /// Standard deviation of a gene mutation at the first generation (rad); it shrinks linearly
  /// to a tenth of this by the last generation.
  double mutation_rad = 0.04;
  /// Genes stay within this distance of the IK result (rad), and within the joint limits.
  double search_radius_rad = 0.25;
  /// Genes also stay within speed_fraction · velocity limit · dt of the previous frame's value
  /// (the range is widened to include the IK result itself), so the search never adds a
  /// velocity spike.
  double speed_fraction = 0.8;
  /// Pull toward the previous frame: smoothness_weight · Σ (q − q_prev)² (per rad²) is added
  /// to the fitness the GA minimises (not to the f compared with the thresholds).
  double smoothness_weight = 0.01;
  /// How an orientation error counts in f: as a marker error of orientation_m_per_rad metres
  /// per radian.
  double orientation_m_per_rad = 0.1;
};

/// The three stages of Algorithm 1 for a GR1-named humanoid: body (waist 3 + head 3),
/// shoulders (3 per arm), elbows and wrists (elbow + 3 wrist joints per arm).
std::vector<GaStage> DefaultGaStages();

/// Fitness of the paper's Eq. 4 extended with orientations:
/// f = 1 − (1/(N+M)) [Σ_j exp(−‖p_j − p̂_j‖) + Σ_m exp(−orientation_m_per_rad · θ_m)], with
/// positions in metres and θ_m the rotation angle between link m and its target (rad).
/// 0 means every target is met; for small errors f ≈ the mean error in metres.
double GaFitness(const std::vector<Eigen::Vector3d>& p_marker,
                 const std::vector<MarkerTarget>& markers,
                 const std::vector<double>& orientation_error_rad, double orientation_m_per_rad);

/// What the search did to one frame.
struct GaFrameResult {
  /// The refined configuration (within the joint limits).
  Eigen::VectorXd q;
  /// Per stage: f before the stage first ran and after its last run.
  std::vector<double> f_before;
  std::vector<double> f_after;
  /// Rounds run (0 when the IK result already met every threshold) and fitness evaluations.
  int rounds = 0;
  int evaluations = 0;
};

/// Genetic local search (the paper's Algorithm 1) after the per-frame IK: the stages run in
/// order, each a real-coded GA over its joints (elitist, tournament selection, blend
/// crossover, Gaussian mutation) seeded with the current configuration, so a stage never
/// makes f worse; rounds repeat until every stage's f is below its threshold or max_rounds.
/// Keeps a reference to `model`. Not thread-safe (one per thread). Deterministic: the same
/// inputs and `seed` give bit-identical results (own random number generation, not the
/// standard library's distributions).
class GeneticLocalSearch {
 public:
  /// Throws std::invalid_argument naming the joint when a stage joint is not a moving joint of
  /// the model, and naming the option when one is out of range.
  GeneticLocalSearch(const RobotModel& model, GaOptions options);

  /// Refines `q_ik` (size num_positions(), within the limits) for one frame with the root held
  /// at X_world_root. `q_previous` is the previous output frame, or null on the first frame;
  /// `dt_s` the time since it (> 0). `seed` drives this frame's random numbers.
  GaFrameResult Refine(const Eigen::Isometry3d& X_world_root,
                       const std::vector<MarkerTarget>& markers,
                       const std::vector<OrientationTarget>& orientations,
                       const Eigen::VectorXd& q_ik, const Eigen::VectorXd* q_previous, double dt_s,
                       uint64_t seed) const;

  const GaOptions& options() const { return options_; }

 private:
  const RobotModel& model_;
  GaOptions options_;
  /// Coordinates of q per stage.
  std::vector<std::vector<int>> stage_coordinates_;
  mutable std::vector<Eigen::Isometry3d> X_world_link_;
};

}  // namespace rehearse::core
