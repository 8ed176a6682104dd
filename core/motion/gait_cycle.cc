#include "core/motion/gait_cycle.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <yaml-cpp/yaml.h>
#include <Eigen/Geometry>
#include <Eigen/Sparse>

#include "core/behaviour/yaml_input.h"
#include "core/motion/frame_series.h"
#include "core/motion/leg_ik.h"
#include "core/robot/kinematics.h"

namespace rehearse::core {
namespace {

constexpr double kGravity_m_s2 = 9.81;
// Weights of the base least-squares problem (metres of error each): along the heading the
// base follows the path closely and the zero-moment point loosely; across it the other way
// round. The jerk weight is per m/s³, scaled by fps³ so that the result does not depend on
// the frame rate.
constexpr double kPathAlong = 1.0;
constexpr double kPathAcross = 0.1;
constexpr double kZmpAlong = 2.0;
constexpr double kZmpAcross = 1.0;
constexpr double kJerk_s3 = 1e-3;
// A walk too short for two steps at min_step_duration_s shortens its transitions to this (s).
constexpr double kShortestTransition_s = 0.1;

double MinJerk(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
}

// 0 at both ends with zero slope and curvature, 1 in the middle.
double Bump(double s) {
  s = std::clamp(s, 0.0, 1.0);
  const double u = s * (1.0 - s);
  return 64.0 * u * u * u;
}

Eigen::Vector2d Rotate(double yaw, const Eigen::Vector2d& v) { return Eigen::Rotation2Dd(yaw) * v; }

struct FootPose {
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
  double yaw = 0.0;
};

// Where a foot is at time t: its start pose, moved by its steps (in time order); `height` is
// the swing lift.
FootPose FootAt(const FootPose& start, const std::vector<const Footstep*>& steps, double t,
                double swing_height, double* height) {
  FootPose pose = start;
  *height = 0.0;
  for (const Footstep* step : steps) {
    if (t <= step->lift_s) return pose;
    if (t < step->land_s) {
      const double s = (t - step->lift_s) / (step->land_s - step->lift_s);
      const double m = MinJerk(s);
      pose.xy = step->from_xy + m * (step->to_xy - step->from_xy);
      pose.yaw = step->from_yaw_rad + m * (step->to_yaw_rad - step->from_yaw_rad);
      *height = swing_height * Bump(s);
      return pose;
    }
    pose.xy = step->to_xy;
    pose.yaw = step->to_yaw_rad;
  }
  return pose;
}

double Check(const std::string& file, const YAML::Node& node, const std::string& key, double min,
             double max, bool min_exclusive) {
  const YamlAt at{file, "gait." + key};
  const double value = YamlNumber(at, node);
  if ((min_exclusive ? !(value > min) : !(value >= min)) || !(value <= max)) {
    char range[96];
    std::snprintf(range, sizeof(range), "a number in %s%g, %g]", min_exclusive ? "(" : "[", min,
                  max);
    YamlFail(at, node, std::string("expected ") + range + ", found " + YamlFound(node));
  }
  return value;
}

}  // namespace

GaitParameters LoadGaitParameters(const std::string& file, const YAML::Node& node,
                                  const RobotModel& model) {
  GaitParameters p;
  const YamlAt at{file, "gait"};
  YamlCheckMap(at, node,
               {"step_length_m", "step_width_m", "step_duration_s", "min_step_duration_s",
                "double_support_fraction", "swing_height_m", "max_turn_per_step_rad", "crouch_m",
                "transition_s", "min_step_width_m", "max_speed_m_s", "max_side_speed_m_s",
                "max_yaw_rate_rad_s", "catch_up_rate", "sway", "balance_standing", "legs"});
  struct Entry {
    const char* key;
    double* value;
    double min;
    double max;
    bool min_exclusive;
  };
  const Entry entries[] = {
      {"step_length_m", &p.step_length_m, 0.0, 1.0, true},
      {"step_width_m", &p.step_width_m, 0.0, 1.0, true},
      {"step_duration_s", &p.step_duration_s, 0.0, 5.0, true},
      {"min_step_duration_s", &p.min_step_duration_s, 0.0, 5.0, true},
      {"double_support_fraction", &p.double_support_fraction, 0.0, 0.6, false},
      {"swing_height_m", &p.swing_height_m, 0.0, 0.5, true},
      {"max_turn_per_step_rad", &p.max_turn_per_step_rad, 0.0, 1.5, true},
      {"crouch_m", &p.crouch_m, 0.0, 0.5, false},
      {"transition_s", &p.transition_s, 0.0, 5.0, true},
      {"min_step_width_m", &p.min_step_width_m, 0.0, 1.0, false},
      {"max_speed_m_s", &p.max_speed_m_s, 0.0, 5.0, true},
      {"max_side_speed_m_s", &p.max_side_speed_m_s, 0.0, 5.0, true},
      {"max_yaw_rate_rad_s", &p.max_yaw_rate_rad_s, 0.0, 10.0, true},
      {"catch_up_rate", &p.catch_up_rate, 1.0, 10.0, false},
  };
  for (const Entry& e : entries) {
    if (node[e.key]) *e.value = Check(file, node[e.key], e.key, e.min, e.max, e.min_exclusive);
  }
  if (p.min_step_duration_s > p.step_duration_s) {
    YamlFail(YamlAt{file, "gait.min_step_duration_s"},
             node["min_step_duration_s"] ? node["min_step_duration_s"] : node,
             "expected at most step_duration_s");
  }
  if (p.min_step_width_m > p.step_width_m) {
    YamlFail(YamlAt{file, "gait.min_step_width_m"},
             node["min_step_width_m"] ? node["min_step_width_m"] : node,
             "expected at most step_width_m");
  }
  // The re-timed path must be one the steps can keep up with.
  const double fastest_walk = p.step_length_m / p.min_step_duration_s;
  const double fastest_turn = p.max_turn_per_step_rad / p.min_step_duration_s;
  if (p.max_speed_m_s > fastest_walk + 1e-12) {
    char text[160];
    std::snprintf(text, sizeof(text),
                  "expected at most step_length_m / min_step_duration_s = %.3f m/s, found %g",
                  fastest_walk, p.max_speed_m_s);
    YamlFail(YamlAt{file, "gait.max_speed_m_s"},
             node["max_speed_m_s"] ? node["max_speed_m_s"] : node, text);
  }
  if (p.max_yaw_rate_rad_s > fastest_turn + 1e-12) {
    char text[160];
    std::snprintf(text, sizeof(text),
                  "expected at most max_turn_per_step_rad / min_step_duration_s = %.3f rad/s, "
                  "found %g",
                  fastest_turn, p.max_yaw_rate_rad_s);
    YamlFail(YamlAt{file, "gait.max_yaw_rate_rad_s"},
             node["max_yaw_rate_rad_s"] ? node["max_yaw_rate_rad_s"] : node, text);
  }
  for (const auto& [key, value] : {std::pair<const char*, bool*>{"sway", &p.sway},
                                   {"balance_standing", &p.balance_standing}}) {
    if (!node[key]) continue;
    if (!node[key].IsScalar() || !YAML::convert<bool>::decode(node[key], *value)) {
      YamlFail(YamlAt{file, std::string("gait.") + key}, node[key],
               "expected true or false, found " + YamlFound(node[key]));
    }
  }
  if (node["legs"]) {
    const YamlAt legs_at = at.Child("legs");
    const YAML::Node legs = node["legs"];
    YamlCheckMap(legs_at, legs, {"left", "right"});
    const char* sides[] = {"left", "right"};
    for (size_t side = 0; side < 2; ++side) {
      const YAML::Node leg = legs[sides[side]];
      if (!leg) continue;
      const YamlAt leg_at = legs_at.Child(sides[side]);
      YamlCheckMap(leg_at, leg, {"foot_marker", "knee"});
      if (leg["foot_marker"]) {
        p.legs[side].foot_marker = YamlString(leg_at.Child("foot_marker"), leg["foot_marker"]);
        if (model.FindMarker(p.legs[side].foot_marker) < 0) {
          YamlFail(leg_at.Child("foot_marker"), leg["foot_marker"],
                   "robot '" + model.name() + "' has no marker '" + p.legs[side].foot_marker + "'");
        }
      }
      if (leg["knee"]) {
        p.legs[side].knee_joint = YamlString(leg_at.Child("knee"), leg["knee"]);
        if (model.FindPosition(p.legs[side].knee_joint) < 0) {
          YamlFail(leg_at.Child("knee"), leg["knee"],
                   "'" + p.legs[side].knee_joint + "' is not a moving joint of robot '" +
                       model.name() + "'");
        }
      }
    }
  }
  // The chains themselves (marker on a leg, knee on it, 6 joints) are checked here too.
  for (const GaitLeg& leg : p.legs) {
    try {
      LegIk(model, leg.foot_marker, leg.knee_joint);
    } catch (const std::runtime_error& e) {
      YamlFail(at.Child("legs"), node["legs"] ? node["legs"] : node, e.what());
    }
  }
  return p;
}

GaitCycleResult ApplyGaitCycle(const RobotModel& model, const GaitParameters& params,
                               const std::vector<GaitSegment>& segments, double fps,
                               std::vector<BasePose>* bases, Eigen::MatrixXd* q) {
  const int frames = static_cast<int>(bases->size());
  if (q->rows() != frames || q->cols() != model.num_positions() || !(fps > 0.0) ||
      segments.empty() || segments.back().last_frame != frames - 1) {
    throw std::invalid_argument(
        "ApplyGaitCycle: expected one base pose and one configuration row per frame, covered by "
        "the segments, and fps > 0");
  }
  GaitCycleResult result;
  result.steps_per_segment.assign(segments.size(), 0);
  const LegIk legs[2] = {LegIk(model, params.legs[0].foot_marker, params.legs[0].knee_joint),
                         LegIk(model, params.legs[1].foot_marker, params.legs[1].knee_joint)};
  const Eigen::VectorXd q_default = model.default_positions();
  // The stance: each sole in the root frame at the default pose.
  Eigen::Isometry3d X_root_stance[2];
  Eigen::Vector2d stance_xy[2];
  double stance_yaw[2];
  Eigen::Matrix3d R_yaw_sole[2];  // the sole orientation with its yaw taken out
  for (int l = 0; l < 2; ++l) {
    X_root_stance[l] = legs[l].SolePose(q_default);
    stance_xy[l] = X_root_stance[l].translation().head<2>();
    stance_yaw[l] = YawOf(X_root_stance[l].linear());
    R_yaw_sole[l] = Eigen::AngleAxisd(-stance_yaw[l], Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                    X_root_stance[l].linear();
  }
  const double dt = 1.0 / fps;
  std::vector<Eigen::Isometry3d> X_world_link;

  // Runs of walking and turning segments: one walk each. The weight shift and crouch before
  // the first step (and the rise after the last) take place in the standing frames next to the
  // walk: a standing segment between two walks lends each half of itself, one at the start or
  // the end of the motion all of it.
  struct Window {
    int a = 0;  // first and last frame, transitions included
    int b = 0;
    int walk_first = 0;  // first and last frame of the walking and turning segments
    int walk_last = 0;
    bool standing = false;
  };
  std::vector<Window> windows;
  const int transition_frames = static_cast<int>(std::lround(params.transition_s * fps));
  for (size_t s0 = 0; s0 < segments.size();) {
    if (segments[s0].mode == GaitMode::kStanding) {
      ++s0;
      continue;
    }
    size_t s1 = s0;
    while (s1 + 1 < segments.size() && segments[s1 + 1].mode != GaitMode::kStanding) ++s1;
    Window w;
    w.walk_first = segments[s0].first_frame;
    w.walk_last = segments[s1].last_frame;
    w.a = w.walk_first;
    w.b = w.walk_last;
    if (s0 > 0) {
      const GaitSegment& before = segments[s0 - 1];
      const int length = before.last_frame - before.first_frame + 1;
      w.a -= std::min(transition_frames, s0 == 1 ? length : length / 2);
    }
    if (s1 + 1 < segments.size()) {
      const GaitSegment& after = segments[s1 + 1];
      const int length = after.last_frame - after.first_frame + 1;
      w.b += std::min(transition_frames, s1 + 2 == segments.size() ? length : length / 2);
    }
    windows.push_back(w);
    s0 = s1 + 1;
  }
  // With sway, the standing frames between (and around) the walks balance too: the feet stay,
  // the base keeps the zero-moment point of the upper body's motion over them.
  if (params.sway && params.balance_standing) {
    std::vector<Window> all;
    int next = 0;
    for (const Window& w : windows) {
      if (w.a > next) all.push_back({next, w.a - 1, next, w.a - 1, true});
      all.push_back(w);
      next = w.b + 1;
    }
    if (next < frames) all.push_back({next, frames - 1, next, frames - 1, true});
    windows = std::move(all);
  }

  for (const Window& window : windows) {
    const int walk_first = window.walk_first;
    const int walk_last = window.walk_last;
    const int a = window.a;
    const int b = window.b;
    const int n_frames = b - a + 1;
    const double t_a = a * dt;
    const double t_b = b * dt;
    const double duration = t_b - t_a;

    // The path and heading over the walk, and their step averages.
    std::vector<Eigen::Vector2d> path;
    std::vector<double> heading;
    for (int f = a; f <= b; ++f) {
      const BasePose& base = (*bases)[static_cast<size_t>(f)];
      path.push_back(base.position_m.head<2>());
      const double yaw = YawOf(base.orientation.toRotationMatrix());
      heading.push_back(heading.empty()
                            ? yaw
                            : heading.back() + std::remainder(yaw - heading.back(), 2.0 * M_PI));
    }
    const int half = std::max(1, static_cast<int>(std::lround(0.5 * params.step_duration_s * fps)));
    const std::vector<Eigen::Vector2d> path_mean = MovingAverage(path, half);
    const std::vector<double> heading_mean = MovingAverage(heading, half);
    double path_length = 0.0;
    double turn = 0.0;
    for (size_t i = 1; i < path_mean.size(); ++i) {
      path_length += (path_mean[i] - path_mean[i - 1]).norm();
      turn += std::abs(heading_mean[i] - heading_mean[i - 1]);
    }

    // Schedule: transition, n steps (single then double support), transition.
    const double f_ds = params.double_support_fraction;
    double transition = params.transition_s;
    auto count_steps = [&](double tau, double step_s) {
      return static_cast<int>(std::floor((duration - 2.0 * tau) / step_s + f_ds + 1e-9));
    };
    int n = std::max({2,
                      static_cast<int>(std::ceil(
                          (duration - 2.0 * transition) / params.step_duration_s + f_ds - 1e-9)),
                      static_cast<int>(std::ceil(path_length / params.step_length_m)) + 1,
                      static_cast<int>(std::ceil(turn / params.max_turn_per_step_rad)) + 1});
    const int n_fit = count_steps(transition, params.min_step_duration_s);
    if (n > n_fit) {
      n = n_fit;
      if (n < 2) {
        // A short walk: shorter transitions, and steps down to half the shortest.
        transition = std::min(transition, kShortestTransition_s);
        n = std::min(2, count_steps(transition, 0.5 * params.min_step_duration_s));
      }
    }
    char note[200];
    if (window.standing) {
      n = 0;
    } else if (n < 2) {
      std::snprintf(note, sizeof(note),
                    "walk at %.2f-%.2f s too short to step: the feet stay where they stood", t_a,
                    t_b);
      result.notes.push_back(note);
      n = 0;
    }
    const double step_s = n > 0 ? (duration - 2.0 * transition) / (n - f_ds) : 0.0;
    const double single_s = (1.0 - f_ds) * step_s;

    // Footholds.
    const BasePose& base_a = (*bases)[static_cast<size_t>(a)];
    const BasePose& base_b = (*bases)[static_cast<size_t>(b)];
    const double yaw_a = YawOf(base_a.orientation.toRotationMatrix());
    const double yaw_b = heading.back();
    FootPose start[2];
    FootPose end[2];
    for (int l = 0; l < 2; ++l) {
      start[l] = {base_a.position_m.head<2>() + Rotate(yaw_a, stance_xy[l]), yaw_a + stance_yaw[l]};
      end[l] = {base_b.position_m.head<2>() + Rotate(yaw_b, stance_xy[l]), yaw_b + stance_yaw[l]};
    }
    // The floor under the stance (z = 0 for a robot whose default pose stands on it).
    const double floor_z = base_a.position_m.z() + 0.5 * (X_root_stance[0].translation().z() +
                                                          X_root_stance[1].translation().z());
    // The foot on the side the walk first goes to (turning or side-stepping) steps first, so
    // that the feet open rather than cross: judged over the first second of the walk.
    const size_t early = std::min(path_mean.size() - 1, static_cast<size_t>(std::lround(fps)));
    const Eigen::Vector2d early_move = path_mean[early] - path_mean.front();
    const double early_side = Rotate(-heading_mean.front(), early_move).y();
    const double early_turn = heading_mean[early] - heading_mean.front();
    const int first_foot = early_turn + early_side / params.step_width_m < -0.1 ? 1 : 0;
    const size_t first_step = result.steps.size();
    FootPose current[2] = {start[0], start[1]};
    for (int k = 1; k <= n; ++k) {
      Footstep step;
      step.foot = (k % 2 == 1) ? first_foot : 1 - first_foot;
      step.lift_s = t_a + transition + (k - 1) * step_s;
      step.land_s = step.lift_s + single_s;
      FootPose to = end[step.foot];
      if (k <= n - 2) {
        // Where the base will be half-way through this foot's own single support.
        const double t_mid = step.land_s + f_ds * step_s + 0.5 * single_s;
        const Eigen::Vector2d p = Interpolate(path_mean, (t_mid - t_a) / dt);
        const double yaw = Interpolate(heading_mean, (t_mid - t_a) / dt);
        const double side = stance_xy[step.foot].y() >= 0.0 ? 0.5 : -0.5;
        to = {
            p + Rotate(yaw, Eigen::Vector2d(stance_xy[step.foot].x(), side * params.step_width_m)),
            yaw + stance_yaw[step.foot]};
      }
      if (k < n) {
        // Never crossing the stance foot: in its frame, the landing foot stays on its own side
        // at least min_step_width_m across and turned at most max_turn_per_step_rad from it.
        // (The last step brings the feet side by side at the end stance.)
        const FootPose& other = current[1 - step.foot];
        const double side = stance_xy[step.foot].y() >= stance_xy[1 - step.foot].y() ? 1.0 : -1.0;
        Eigen::Vector2d local = Rotate(-other.yaw, to.xy - other.xy);
        if (side * local.y() < params.min_step_width_m) {
          local.y() = side * params.min_step_width_m;
          ++result.footholds_moved;
        }
        const double relative = std::remainder(to.yaw - other.yaw, 2.0 * M_PI);
        const double held =
            std::clamp(relative, -params.max_turn_per_step_rad, params.max_turn_per_step_rad);
        if (held != relative) ++result.footholds_moved;
        to = {other.xy + Rotate(other.yaw, local), other.yaw + held};
      }
      step.from_xy = current[step.foot].xy;
      step.from_yaw_rad = current[step.foot].yaw;
      step.to_xy = to.xy;
      // The shorter way round.
      step.to_yaw_rad = step.from_yaw_rad + std::remainder(to.yaw - step.from_yaw_rad, 2.0 * M_PI);
      current[step.foot] = {step.to_xy, step.to_yaw_rad};
      const int land_frame =
          std::clamp(static_cast<int>(std::lround(step.land_s * fps)), walk_first, walk_last);
      for (size_t s = 0; s < segments.size(); ++s) {
        if (land_frame >= segments[s].first_frame && land_frame <= segments[s].last_frame) {
          step.segment = static_cast<int>(s);
        }
      }
      ++result.steps_per_segment[static_cast<size_t>(step.segment)];
      result.steps.push_back(step);
    }
    std::vector<const Footstep*> foot_steps[2];
    double longest = 0.0;
    for (size_t i = first_step; i < result.steps.size(); ++i) {
      const Footstep& step = result.steps[i];
      foot_steps[step.foot].push_back(&step);
    }
    for (size_t i = first_step + 1; i < result.steps.size(); ++i) {
      longest = std::max(longest, (result.steps[i].to_xy - result.steps[i - 1].to_xy).norm());
    }
    result.longest_step_m = std::max(result.longest_step_m, longest);
    if (n > 0 && longest > params.step_length_m + 0.5 * params.step_width_m) {
      std::snprintf(note, sizeof(note),
                    "walk at %.2f-%.2f s: footholds up to %.2f m apart (step_length_m %.2f): the "
                    "path is faster than the gait",
                    t_a, t_b, longest, params.step_length_m);
      result.notes.push_back(note);
    }

    // Feet and base height per frame.
    std::vector<FootPose> feet[2];
    std::vector<double> lift[2];
    std::vector<double> height(static_cast<size_t>(n_frames));
    for (int i = 0; i < n_frames; ++i) {
      const double t = t_a + i * dt;
      for (int l = 0; l < 2; ++l) {
        double h = 0.0;
        feet[l].push_back(FootAt(start[l], foot_steps[l], t, params.swing_height_m, &h));
        lift[l].push_back(h);
      }
      double crouch = 0.0;
      if (n > 0) {
        crouch = std::min(MinJerk((t - t_a) / transition), MinJerk((t_b - t) / transition));
      }
      const double z0 = (*bases)[static_cast<size_t>(a + i)].position_m.z();
      height[static_cast<size_t>(i)] = z0 - params.crouch_m * crouch;
    }

    // The zero-moment point the base aims for: on the stance foot in single support, moving
    // from foot to foot in double support, from and to the middle between the feet at the ends
    // (where standing keeps it).
    const Eigen::Vector2d middle_start = 0.5 * (start[0].xy + start[1].xy);
    const Eigen::Vector2d middle_end = 0.5 * (end[0].xy + end[1].xy);
    auto support_point = [&](double t) {
      if (n == 0) return middle_start;  // no step: between the feet, where they stand
      const Footstep& first = result.steps[first_step];
      const Footstep& last = result.steps.back();
      auto stance = [&](const Footstep& step) {
        double h = 0.0;
        const int other = 1 - step.foot;
        return FootAt(start[other], foot_steps[other], step.lift_s, 0.0, &h).xy;
      };
      if (t <= first.lift_s) {
        const double s = (t - t_a) / (first.lift_s - t_a);
        return Eigen::Vector2d(middle_start + s * (stance(first) - middle_start));
      }
      if (t >= last.land_s) {
        const double s = (t - last.land_s) / std::max(t_b - last.land_s, dt);
        return Eigen::Vector2d(stance(last) + std::min(s, 1.0) * (middle_end - stance(last)));
      }
      for (size_t i = first_step; i < result.steps.size(); ++i) {
        const Footstep& step = result.steps[i];
        if (t <= step.land_s) return stance(step);
        const Footstep& next = result.steps[i + 1];
        if (t < next.lift_s) {
          const double s = (t - step.land_s) / (next.lift_s - step.land_s);
          return Eigen::Vector2d(stance(step) + s * (stance(next) - stance(step)));
        }
      }
      return stance(last);
    };

    // Base poses from the current floor positions, and the legs by IK.
    std::vector<Eigen::Vector2d> base_xy = path;
    // Standing on straight legs, a base moved over the floor is out of reach by a millimetre or
    // two: it is lowered by what the legs miss, and they are solved again.
    constexpr int kReachPasses = 4;
    constexpr double kReached_m = 1e-5;
    auto solve_legs = [&]() {
      for (int i = 0; i < n_frames; ++i) {
        const int f = a + i;
        BasePose& base = (*bases)[static_cast<size_t>(f)];
        base.position_m << base_xy[static_cast<size_t>(i)], height[static_cast<size_t>(i)];
        // Warm start from the frame before (the walk's first frame from the stance).
        const Eigen::VectorXd q_input = q->row(f).transpose();
        const Eigen::VectorXd q_warm = f > 0 ? Eigen::VectorXd(q->row(f - 1).transpose()) : q_input;
        Eigen::VectorXd q_frame = q_input;
        LegIkResult worst;
        for (int pass = 0; pass < (window.standing ? kReachPasses : 1); ++pass) {
          const Eigen::Isometry3d X_world_root_inv = base.ToIsometry().inverse();
          q_frame = q_input;
          worst = LegIkResult{};
          for (int l = 0; l < 2; ++l) {
            for (int k : legs[l].q_indices()) q_frame[k] = q_warm[k];
            const FootPose& foot = feet[l][static_cast<size_t>(i)];
            Eigen::Isometry3d X_world_sole = Eigen::Isometry3d::Identity();
            X_world_sole.linear() =
                Eigen::AngleAxisd(foot.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                R_yaw_sole[l];
            X_world_sole.translation() << foot.xy, floor_z + lift[l][static_cast<size_t>(i)];
            const LegIkResult solved = legs[l].Solve(X_world_root_inv * X_world_sole, &q_frame);
            worst.position_error_m = std::max(worst.position_error_m, solved.position_error_m);
            worst.orientation_error_rad =
                std::max(worst.orientation_error_rad, solved.orientation_error_rad);
          }
          if (worst.position_error_m < kReached_m) break;
          base.position_m.z() -= worst.position_error_m;
        }
        result.max_sole_error_m = std::max(result.max_sole_error_m, worst.position_error_m);
        result.max_sole_error_rad =
            std::max(result.max_sole_error_rad, worst.orientation_error_rad);
        q->row(f) = q_frame.transpose();
      }
    };
    const double errors_before_m = result.max_sole_error_m;
    const double errors_before_rad = result.max_sole_error_rad;
    solve_legs();
    if (!params.sway || n_frames < 3) continue;

    // Base floor positions by least squares, twice: the centre-of-mass offsets of the second
    // pass include the legs the first one put in place.
    const double k_zmp =
        (CenterOfMass(model, ForwardKinematics(model, base_a.ToIsometry(), q_default)).z() -
         floor_z - params.crouch_m) /
        kGravity_m_s2;
    for (int pass = 0; pass < 2; ++pass) {
      // The errors of the walk are those of its last pass.
      result.max_sole_error_m = errors_before_m;
      result.max_sole_error_rad = errors_before_rad;
      // Centre-of-mass offset from the base over the floor, per frame.
      std::vector<Eigen::Vector2d> offset;
      for (int i = 0; i < n_frames; ++i) {
        const int f = a + i;
        ForwardKinematics(model, (*bases)[static_cast<size_t>(f)].ToIsometry(),
                          q->row(f).transpose(), &X_world_link);
        offset.push_back(CenterOfMass(model, X_world_link).head<2>() -
                         (*bases)[static_cast<size_t>(f)].position_m.head<2>());
      }
      // Extended frames e = 0 … M−1 are frames a−2 … b+2; the first three and the last three
      // are held (the base at rest where the neighbours hold it).
      const int M = n_frames + 4;
      const int unknowns = n_frames - 2;
      auto known = [&](int e) { return e <= 2 || e >= M - 3; };
      auto value = [&](int e) { return e <= 2 ? path.front() : path.back(); };
      auto offset_at = [&](int e) {
        return offset[static_cast<size_t>(std::clamp(e - 2, 0, n_frames - 1))];
      };
      auto var = [&](int e) { return 2 * (e - 3); };
      std::vector<Eigen::Triplet<double>> triplets;
      std::vector<double> rhs;
      // One scalar row: w · uᵀ (Σ c_e x_e − target).
      auto add_row = [&](const std::vector<std::pair<int, double>>& terms, const Eigen::Vector2d& u,
                         double w, const Eigen::Vector2d& target) {
        double r = w * u.dot(target);
        const int row = static_cast<int>(rhs.size());
        for (const auto& [e, c] : terms) {
          if (known(e)) {
            r -= w * c * u.dot(value(e));
          } else {
            triplets.emplace_back(row, var(e), w * c * u.x());
            triplets.emplace_back(row, var(e) + 1, w * c * u.y());
          }
        }
        rhs.push_back(r);
      };
      const double K = k_zmp * fps * fps;
      const double w_jerk = kJerk_s3 * fps * fps * fps;
      for (int e = 2; e <= M - 3; ++e) {
        const int i = e - 2;
        const double t = t_a + i * dt;
        const double yaw = heading_mean[static_cast<size_t>(i)];
        const Eigen::Vector2d along(std::cos(yaw), std::sin(yaw));
        const Eigen::Vector2d across(-along.y(), along.x());
        if (!known(e)) {
          add_row({{e, 1.0}}, along, kPathAlong, path_mean[static_cast<size_t>(i)]);
          add_row({{e, 1.0}}, across, kPathAcross, path_mean[static_cast<size_t>(i)]);
        }
        // p = (x + o) − K D²(x + o).
        const Eigen::Vector2d target =
            support_point(t) - offset_at(e) +
            K * (offset_at(e + 1) - 2.0 * offset_at(e) + offset_at(e - 1));
        const std::vector<std::pair<int, double>> zmp = {
            {e - 1, -K}, {e, 1.0 + 2.0 * K}, {e + 1, -K}};
        add_row(zmp, along, kZmpAlong, target);
        add_row(zmp, across, kZmpAcross, target);
      }
      for (int e = 0; e + 3 < M; ++e) {
        const std::vector<std::pair<int, double>> jerk = {
            {e, -1.0}, {e + 1, 3.0}, {e + 2, -3.0}, {e + 3, 1.0}};
        add_row(jerk, Eigen::Vector2d::UnitX(), w_jerk, Eigen::Vector2d::Zero());
        add_row(jerk, Eigen::Vector2d::UnitY(), w_jerk, Eigen::Vector2d::Zero());
      }
      Eigen::SparseMatrix<double> A(static_cast<Eigen::Index>(rhs.size()), 2 * unknowns);
      A.setFromTriplets(triplets.begin(), triplets.end());
      const Eigen::VectorXd r =
          Eigen::Map<const Eigen::VectorXd>(rhs.data(), static_cast<Eigen::Index>(rhs.size()));
      const Eigen::SparseMatrix<double> AtA = A.transpose() * A;
      Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(AtA);
      const Eigen::VectorXd x = solver.solve(A.transpose() * r);
      if (solver.info() != Eigen::Success || !x.allFinite()) break;
      for (int e = 3; e <= M - 4; ++e) {
        base_xy[static_cast<size_t>(e - 2)] = x.segment<2>(var(e));
      }
      base_xy.front() = path.front();
      base_xy.back() = path.back();
      solve_legs();
    }
    if (window.standing) {
      for (int i = 0; i < n_frames; ++i) {
        const auto k = static_cast<size_t>(i);
        result.max_standing_shift_m =
            std::max(result.max_standing_shift_m, (base_xy[k] - path[k]).norm());
      }
    }
  }
  return result;
}

}  // namespace rehearse::core
