#include "core/motion/genetic_search.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <utility>

#include "core/robot/kinematics.h"

namespace rehearse::core {
namespace {

// SplitMix64 with uniform and normal draws computed here, so the numbers are the same on every
// standard library.
class Random {
 public:
  explicit Random(uint64_t seed) : state_(seed) {}

  uint64_t Next() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1).
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }
  // Standard normal (Box–Muller).
  double Normal() {
    const double u1 = 1.0 - Uniform();
    const double u2 = Uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
  int Index(int n) { return static_cast<int>(Uniform() * n); }

 private:
  uint64_t state_;
};

struct Individual {
  Eigen::VectorXd genes;
  double cost = 0.0;  // f + smoothness penalty
  double f = 0.0;
};

}  // namespace

std::vector<GaStage> DefaultGaStages() {
  return {
      {"body",
       {"waist_yaw_joint", "waist_pitch_joint", "waist_roll_joint", "head_yaw_joint",
        "head_roll_joint", "head_pitch_joint"},
       0.001},
      {"elbow",
       {"left_shoulder_pitch_joint", "left_shoulder_roll_joint", "left_shoulder_yaw_joint",
        "right_shoulder_pitch_joint", "right_shoulder_roll_joint", "right_shoulder_yaw_joint"},
       0.001},
      {"wrist",
       {"left_elbow_pitch_joint", "left_wrist_yaw_joint", "left_wrist_roll_joint",
        "left_wrist_pitch_joint", "right_elbow_pitch_joint", "right_wrist_yaw_joint",
        "right_wrist_roll_joint", "right_wrist_pitch_joint"},
       0.001},
  };
}

double GaFitness(const std::vector<Eigen::Vector3d>& p_marker,
                 const std::vector<MarkerTarget>& markers,
                 const std::vector<double>& orientation_error_rad, double orientation_m_per_rad) {
  const size_t n = markers.size() + orientation_error_rad.size();
  if (n == 0) return 0.0;
  double sum = 0.0;
  for (size_t j = 0; j < markers.size(); ++j) {
    sum += std::exp(-(p_marker[j] - markers[j].p_world).norm());
  }
  for (const double angle : orientation_error_rad) {
    sum += std::exp(-orientation_m_per_rad * angle);
  }
  return 1.0 - sum / static_cast<double>(n);
}

GeneticLocalSearch::GeneticLocalSearch(const RobotModel& model, GaOptions options)
    : model_(model), options_(std::move(options)) {
  if (options_.stages.empty()) options_.stages = DefaultGaStages();
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("genetic search: " + what);
  };
  require(options_.population >= 4, "population must be >= 4");
  require(options_.generations >= 1, "generations must be >= 1");
  require(options_.max_rounds >= 1, "max_rounds must be >= 1");
  require(options_.mutation_rad > 0.0, "mutation_rad must be > 0");
  require(options_.search_radius_rad > 0.0, "search_radius_rad must be > 0");
  require(options_.speed_fraction > 0.0, "speed_fraction must be > 0");
  require(options_.smoothness_weight >= 0.0, "smoothness_weight must be >= 0");
  require(options_.orientation_m_per_rad >= 0.0, "orientation_m_per_rad must be >= 0");
  for (const GaStage& stage : options_.stages) {
    require(!stage.joints.empty(), "stage '" + stage.name + "' has no joints");
    require(stage.threshold >= 0.0, "stage '" + stage.name + "': threshold must be >= 0");
    std::vector<int> coordinates;
    for (const std::string& joint : stage.joints) {
      const int k = model_.FindPosition(joint);
      require(k >= 0, "stage '" + stage.name + "': '" + joint + "' is not a moving joint of '" +
                          model_.name() + "'");
      coordinates.push_back(k);
    }
    stage_coordinates_.push_back(std::move(coordinates));
  }
}

GaFrameResult GeneticLocalSearch::Refine(const Eigen::Isometry3d& X_world_root,
                                         const std::vector<MarkerTarget>& markers,
                                         const std::vector<OrientationTarget>& orientations,
                                         const Eigen::VectorXd& q_ik,
                                         const Eigen::VectorXd* q_previous, double dt_s,
                                         uint64_t seed) const {
  const size_t num_stages = options_.stages.size();
  GaFrameResult result;
  result.q = q_ik;
  result.f_before.assign(num_stages, 0.0);
  result.f_after.assign(num_stages, 0.0);

  std::vector<Eigen::Vector3d> p_marker(markers.size());
  std::vector<double> angle(orientations.size());
  std::vector<Eigen::Quaterniond> R_target;
  for (const OrientationTarget& o : orientations) R_target.push_back(o.R_world.normalized());
  Eigen::VectorXd q = q_ik;
  // Fitness f of q, and the cost the search minimises (f plus the pull toward q_previous over
  // the coordinates of `coordinates`).
  auto evaluate = [&](const Eigen::VectorXd& config, const std::vector<int>* coordinates,
                      double* f) {
    ForwardKinematics(model_, X_world_root, config, &X_world_link_);
    for (size_t j = 0; j < markers.size(); ++j) {
      p_marker[j] = MarkerPosition(model_, X_world_link_, markers[j].marker);
    }
    for (size_t m = 0; m < orientations.size(); ++m) {
      const Eigen::Quaterniond R_link(
          X_world_link_[static_cast<size_t>(orientations[m].link)].linear());
      angle[m] = R_link.angularDistance(R_target[m]);
    }
    ++result.evaluations;
    *f = GaFitness(p_marker, markers, angle, options_.orientation_m_per_rad);
    double penalty = 0.0;
    if (q_previous != nullptr && coordinates != nullptr) {
      for (const int k : *coordinates) {
        const double d = config[k] - (*q_previous)[k];
        penalty += d * d;
      }
    }
    return *f + options_.smoothness_weight * penalty;
  };

  double f = 0.0;
  evaluate(q, nullptr, &f);
  bool done = true;
  for (size_t s = 0; s < num_stages; ++s) {
    result.f_before[s] = result.f_after[s] = f;
    done = done && f <= options_.stages[s].threshold;
  }
  if (done) return result;

  const Eigen::VectorXd lower = model_.lower_limits();
  const Eigen::VectorXd upper = model_.upper_limits();
  const Eigen::VectorXd velocity = model_.velocity_limits();
  Random random(seed);
  const int population = options_.population;
  const int elites = 2;
  std::vector<Individual> current(static_cast<size_t>(population));
  std::vector<Individual> next(static_cast<size_t>(population));
  Eigen::VectorXd trial = q;

  for (int round = 0; round < options_.max_rounds; ++round) {
    const double f_round_start = f;
    for (size_t s = 0; s < num_stages; ++s) {
      const std::vector<int>& coordinates = stage_coordinates_[s];
      const auto n = static_cast<Eigen::Index>(coordinates.size());
      // Bounds of each gene: joint limits, the search radius around the IK result and the
      // speed budget from the previous frame, widened to keep the current value feasible.
      Eigen::VectorXd lo(n), hi(n);
      for (Eigen::Index i = 0; i < n; ++i) {
        const int k = coordinates[static_cast<size_t>(i)];
        lo[i] = std::max(lower[k], q_ik[k] - options_.search_radius_rad);
        hi[i] = std::min(upper[k], q_ik[k] + options_.search_radius_rad);
        if (q_previous != nullptr) {
          const double step = options_.speed_fraction * velocity[k] * dt_s;
          lo[i] = std::max(lo[i], (*q_previous)[k] - step);
          hi[i] = std::min(hi[i], (*q_previous)[k] + step);
        }
        lo[i] = std::min(lo[i], q[k]);
        hi[i] = std::max(hi[i], q[k]);
      }
      auto score = [&](Individual* ind) {
        trial = q;
        for (Eigen::Index i = 0; i < n; ++i)
          trial[coordinates[static_cast<size_t>(i)]] = ind->genes[i];
        ind->cost = evaluate(trial, &coordinates, &ind->f);
      };
      auto by_cost = [](const Individual& a, const Individual& b) { return a.cost < b.cost; };

      // Generation 0: the current configuration and mutants of it.
      for (int p = 0; p < population; ++p) {
        Individual& ind = current[static_cast<size_t>(p)];
        ind.genes.resize(n);
        for (Eigen::Index i = 0; i < n; ++i) {
          const double value = q[coordinates[static_cast<size_t>(i)]];
          ind.genes[i] =
              p == 0 ? value
                     : std::clamp(value + options_.mutation_rad * random.Normal(), lo[i], hi[i]);
        }
        score(&ind);
      }
      std::stable_sort(current.begin(), current.end(), by_cost);
      for (int g = 1; g < options_.generations; ++g) {
        const double sigma =
            options_.mutation_rad *
            (1.0 - 0.9 * g / std::max(1.0, static_cast<double>(options_.generations - 1)));
        auto tournament = [&]() -> const Individual& {
          const Individual& a = current[static_cast<size_t>(random.Index(population))];
          const Individual& b = current[static_cast<size_t>(random.Index(population))];
          return a.cost <= b.cost ? a : b;
        };
        for (int p = 0; p < population; ++p) {
          Individual& child = next[static_cast<size_t>(p)];
          if (p < elites) {
            child = current[static_cast<size_t>(p)];
            continue;
          }
          const Individual& a = tournament();
          const Individual& b = tournament();
          child.genes.resize(n);
          for (Eigen::Index i = 0; i < n; ++i) {
            // Blend crossover (BLX-0.25), then a Gaussian mutation of some genes.
            const double u = -0.25 + 1.5 * random.Uniform();
            double value = a.genes[i] + u * (b.genes[i] - a.genes[i]);
            if (random.Uniform() < 0.35) value += sigma * random.Normal();
            child.genes[i] = std::clamp(value, lo[i], hi[i]);
          }
          score(&child);
        }
        std::swap(current, next);
        std::stable_sort(current.begin(), current.end(), by_cost);
      }
      const Individual& best = current.front();
      for (Eigen::Index i = 0; i < n; ++i) q[coordinates[static_cast<size_t>(i)]] = best.genes[i];
      f = best.f;
      result.f_after[s] = f;
    }
    result.rounds = round + 1;
    bool converged = true;
    for (size_t s = 0; s < num_stages; ++s) {
      converged = converged && result.f_after[s] <= options_.stages[s].threshold;
    }
    if (converged || f_round_start - f < 1e-7) break;
  }
  result.q = q;
  return result;
}

}  // namespace rehearse::core
