#include "core/face/face_solver.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace rehearse::core {
namespace {

/// A bound this close counts as active (normalised units).
constexpr double kActiveTolerance = 1e-9;

Eigen::VectorXd PerServoLimit(const std::vector<double>& limits, const ServoMap& map,
                              const char* what) {
  if (limits.empty()) return {};
  if (static_cast<int>(limits.size()) != map.num_servos()) {
    throw std::invalid_argument(std::string(what) + ": expected one limit per servo (" +
                                std::to_string(map.num_servos()) + "), found " +
                                std::to_string(limits.size()));
  }
  Eigen::VectorXd u(map.num_servos());
  for (int j = 0; j < map.num_servos(); ++j) {
    if (!(limits[static_cast<size_t>(j)] > 0.0)) {
      throw std::invalid_argument(std::string(what) + " of '" + map.joints[static_cast<size_t>(j)] +
                                  "' must be > 0");
    }
    u(j) = limits[static_cast<size_t>(j)] / std::abs(map.scale(j));
  }
  return u;
}

}  // namespace

std::string_view ServoBoundName(ServoBound bound) {
  switch (bound) {
    case ServoBound::kNone:
      return "none";
    case ServoBound::kRange:
      return "range";
    case ServoBound::kVelocity:
      return "velocity";
    case ServoBound::kAcceleration:
      return "acceleration";
  }
  return "none";
}

FaceSolver::FaceSolver(const ServoMap& map, FaceSolverOptions options)
    : map_(map), options_(std::move(options)) {
  const int n = map.num_servos();
  if (!(options_.limit_fraction > 0.0) || options_.smoothness < 0.0 || options_.symmetry < 0.0 ||
      !(options_.symmetry_tolerance > 0.0)) {
    throw std::invalid_argument(
        "face solver: expected smoothness >= 0, symmetry >= 0, symmetry_tolerance > 0 and "
        "limit_fraction > 0");
  }
  u_velocity_limit_ = PerServoLimit(options_.velocity_limits, map, "velocity limit");
  u_acceleration_limit_ = PerServoLimit(options_.acceleration_limits, map, "acceleration limit");
  target_ = Eigen::VectorXd::Zero(n);
  u_ = u_prev_ = u_prev2_ = lo_ = hi_ = Eigen::VectorXd::Zero(n);
  positions_ = map.neutral;
  lo_bound_.assign(static_cast<size_t>(n), ServoBound::kRange);
  hi_bound_.assign(static_cast<size_t>(n), ServoBound::kRange);
  bound_.assign(static_cast<size_t>(n), ServoBound::kNone);
  in_pair_.assign(static_cast<size_t>(n), false);
  for (const auto& [a, b] : map.symmetric_pairs) {
    in_pair_[static_cast<size_t>(a)] = true;
    in_pair_[static_cast<size_t>(b)] = true;
  }
}

void FaceSolver::Reset() { frames_ = 0; }

void FaceSolver::SolveSingle(int j, double lambda) {
  const double u = (target_(j) + lambda * u_prev_(j)) / (1.0 + lambda);
  u_(j) = std::clamp(u, lo_(j), hi_(j));
}

void FaceSolver::SolvePair(int a, int b, double lambda, double w) {
  // f(u) = h (ua² + ub²) + w (ua − ub)² − 2 ga ua − 2 gb ub, h = 1 + lambda.
  const double h = 1.0 + lambda;
  const double ga = target_(a) + lambda * u_prev_(a);
  const double gb = target_(b) + lambda * u_prev_(b);
  const auto cost = [&](double ua, double ub) {
    const double d = ua - ub;
    return h * (ua * ua + ub * ub) + w * d * d - 2.0 * ga * ua - 2.0 * gb * ub;
  };
  // Unconstrained: [[h + w, −w], [−w, h + w]] u = g.
  const double det = (h + w) * (h + w) - w * w;
  const double ua = ((h + w) * ga + w * gb) / det;
  const double ub = (w * ga + (h + w) * gb) / det;
  if (ua >= lo_(a) && ua <= hi_(a) && ub >= lo_(b) && ub <= hi_(b)) {
    u_(a) = ua;
    u_(b) = ub;
    return;
  }
  // On the boundary: one variable at a bound, the other minimised over its interval.
  double best = std::numeric_limits<double>::infinity();
  for (int edge = 0; edge < 4; ++edge) {
    double xa = 0.0, xb = 0.0;
    if (edge < 2) {
      xa = edge == 0 ? lo_(a) : hi_(a);
      xb = std::clamp((gb + w * xa) / (h + w), lo_(b), hi_(b));
    } else {
      xb = edge == 2 ? lo_(b) : hi_(b);
      xa = std::clamp((ga + w * xb) / (h + w), lo_(a), hi_(a));
    }
    const double c = cost(xa, xb);
    if (c < best) {
      best = c;
      u_(a) = xa;
      u_(b) = xb;
    }
  }
}

const Eigen::VectorXd& FaceSolver::Solve(const Eigen::Ref<const Eigen::VectorXd>& x,
                                         double time_s) {
  const int n = map_.num_servos();
  target_.noalias() = map_.signed_weights * x;
  const double lambda = frames_ > 0 ? options_.smoothness : 0.0;
  const double dt = time_s - time_prev_;
  for (int j = 0; j < n; ++j) {
    const size_t k = static_cast<size_t>(j);
    double lo = map_.u_lower(j), hi = map_.u_upper(j);
    lo_bound_[k] = hi_bound_[k] = ServoBound::kRange;
    if (frames_ >= 1 && u_velocity_limit_.size() > 0 && dt > 0.0) {
      const double step = options_.limit_fraction * u_velocity_limit_(j) * dt;
      if (u_prev_(j) - step > lo) lo = u_prev_(j) - step, lo_bound_[k] = ServoBound::kVelocity;
      if (u_prev_(j) + step < hi) hi = u_prev_(j) + step, hi_bound_[k] = ServoBound::kVelocity;
    }
    if (frames_ >= 1 && u_acceleration_limit_.size() > 0 && dt > 0.0) {
      // Never so fast toward a range end that the servo could not brake before it: speed v
      // with v² ≤ 2 a_b d, d the distance left after this step, at half the limit for margin.
      const double a_b = 0.5 * options_.limit_fraction * u_acceleration_limit_(j);
      const auto max_speed = [&](double distance) {
        return -a_b * dt + std::sqrt(a_b * a_b * dt * dt + 2.0 * a_b * std::max(0.0, distance));
      };
      const double brake_lo = u_prev_(j) - max_speed(u_prev_(j) - map_.u_lower(j)) * dt;
      const double brake_hi = u_prev_(j) + max_speed(map_.u_upper(j) - u_prev_(j)) * dt;
      if (brake_lo > lo) lo = std::min(brake_lo, hi), lo_bound_[k] = ServoBound::kAcceleration;
      if (brake_hi < hi) hi = std::max(brake_hi, lo), hi_bound_[k] = ServoBound::kAcceleration;
    }
    if (frames_ >= 2 && u_acceleration_limit_.size() > 0 && dt > 0.0) {
      // The gate's second difference: 2 (v − v_prev) / (dt_prev + dt).
      const double v_prev = (u_prev_(j) - u_prev2_(j)) / dt_prev_;
      const double centre = u_prev_(j) + v_prev * dt;
      const double window =
          options_.limit_fraction * u_acceleration_limit_(j) * 0.5 * (dt_prev_ + dt) * dt;
      const double a_lo = std::clamp(centre - window, lo, hi);
      const double a_hi = std::clamp(centre + window, lo, hi);
      if (a_lo > lo) lo = a_lo, lo_bound_[k] = ServoBound::kAcceleration;
      if (a_hi < hi) hi = a_hi, hi_bound_[k] = ServoBound::kAcceleration;
    }
    lo_(j) = lo;
    hi_(j) = hi;
  }
  for (const auto& [a, b] : map_.symmetric_pairs) {
    const double asymmetry = std::abs(target_(a) - target_(b));
    const double w =
        options_.symmetry * std::max(0.0, 1.0 - asymmetry / options_.symmetry_tolerance);
    SolvePair(a, b, lambda, w);
  }
  for (int j = 0; j < n; ++j) {
    if (!in_pair_[static_cast<size_t>(j)]) SolveSingle(j, lambda);
  }
  for (int j = 0; j < n; ++j) {
    const size_t k = static_cast<size_t>(j);
    bound_[k] = ServoBound::kNone;
    if (u_(j) <= lo_(j) + kActiveTolerance && target_(j) < u_(j) - kActiveTolerance) {
      bound_[k] = lo_bound_[k];
    } else if (u_(j) >= hi_(j) - kActiveTolerance && target_(j) > u_(j) + kActiveTolerance) {
      bound_[k] = hi_bound_[k];
    }
  }
  if (frames_ >= 1) dt_prev_ = dt;
  u_prev2_ = u_prev_;
  u_prev_ = u_;
  time_prev_ = time_s;
  ++frames_;
  positions_.noalias() = map_.neutral + map_.scale.cwiseProduct(u_);
  return positions_;
}

FaceMapResult MapFaceTrack(const ServoMap& map, const BlendshapeTrack& track,
                           const FaceSolverOptions& options, double min_shortfall) {
  const int n = map.num_servos();
  const int frames = track.num_frames();
  FaceSolver solver(map, options);
  FaceMapResult result;
  result.servos.times_s = track.times_s;
  result.servos.joint_names = map.joints;
  result.servos.positions.resize(frames, n);
  result.servos.source = track.source;
  result.reconstructed.times_s = track.times_s;
  result.reconstructed.values.resize(frames, kNumFaceInputs);
  result.reconstructed.eye_angles_rad = track.eye_angles_rad;
  result.reconstructed.source = track.source + " (reconstructed from the servos)";
  result.usage.assign(static_cast<size_t>(n), ServoUsage{});
  std::vector<int> open(static_cast<size_t>(n), -1);  // index of the servo's open event
  Eigen::VectorXd x(kNumFaceInputs);
  for (int f = 0; f < frames; ++f) {
    x = track.values.row(f).transpose();
    const Eigen::VectorXd& s = solver.Solve(x, track.times_s[static_cast<size_t>(f)]);
    result.servos.positions.row(f) = s.transpose();
    result.reconstructed.values.row(f) = map.Reconstruct(s).transpose();
    for (int j = 0; j < n; ++j) {
      const size_t k = static_cast<size_t>(j);
      ServoUsage& usage = result.usage[k];
      usage.min = f == 0 ? s(j) : std::min(usage.min, s(j));
      usage.max = f == 0 ? s(j) : std::max(usage.max, s(j));
      const ServoBound bound = solver.bounds()[k];
      const double shortfall = std::abs(solver.target()(j) - solver.normalised()(j));
      const bool held = bound != ServoBound::kNone && shortfall > min_shortfall;
      if (held) ++usage.saturated_frames;
      SaturationEvent* event =
          open[k] >= 0 ? &result.events[static_cast<size_t>(open[k])] : nullptr;
      if (event != nullptr && (!held || event->bound != bound || event->last_frame != f - 1)) {
        open[k] = -1;
        event = nullptr;
      }
      if (!held) continue;
      const double shortfall_joint = shortfall * std::abs(map.scale(j));
      if (event == nullptr) {
        open[k] = static_cast<int>(result.events.size());
        result.events.push_back({j, map.joints[k], bound, f, f, f, 0.0, 0.0, 0.0, -1.0});
        event = &result.events.back();
      }
      event->last_frame = f;
      if (shortfall_joint > event->shortfall) {
        event->worst_frame = f;
        event->worst_time_s = track.times_s[static_cast<size_t>(f)];
        event->requested = map.neutral(j) + map.scale(j) * solver.target()(j);
        event->reached = s(j);
        event->shortfall = shortfall_joint;
      }
    }
  }
  for (int j = 0; j < n; ++j) {
    ServoUsage& usage = result.usage[static_cast<size_t>(j)];
    usage.range_fraction = (usage.max - usage.min) / (map.upper(j) - map.lower(j));
  }
  std::sort(result.events.begin(), result.events.end(),
            [](const SaturationEvent& a, const SaturationEvent& b) {
              return a.first_frame != b.first_frame ? a.first_frame < b.first_frame
                                                    : a.servo < b.servo;
            });
  return result;
}

void SetServoRateLimits(const ServoSpec& spec, const RobotModel& head, const SafetyConfig& safety,
                        FaceSolverOptions* options) {
  options->velocity_limits.clear();
  options->acceleration_limits.clear();
  for (const Servo& servo : spec.servos) {
    const int index = head.FindJoint(servo.joint);
    if (index < 0) {
      throw std::invalid_argument("servo " + std::to_string(servo.id) + ": joint '" + servo.joint +
                                  "' is not in " + head.name());
    }
    const Joint& joint = head.joint(index);
    options->velocity_limits.push_back(joint.velocity_limit);
    options->acceleration_limits.push_back(joint.type == JointType::kPrismatic
                                               ? safety.joint_acceleration.default_limit_m_s2
                                               : safety.joint_acceleration.default_limit_rad_s2);
  }
}

}  // namespace rehearse::core
