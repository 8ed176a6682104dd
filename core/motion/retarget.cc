#include "core/motion/retarget.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <stdexcept>

#include "core/motion/bvh_reader.h"
#include "core/motion/frame_series.h"
#include "core/motion/gait_cycle.h"
#include "core/motion/genetic_search.h"
#include "core/motion/npy_reader.h"
#include "core/motion/upper_body_ik.h"
#include "core/robot/kinematics.h"

namespace rehearse::core {
namespace {

// A frame whose worst key point misses by more than this is solved again from the default pose.
constexpr double kRestartError_m = 0.05;

int MappedJoint(const HumanMotion& motion, const JointMap& map, const std::string& key) {
  auto it = map.joints.find(key);
  const int joint = it == map.joints.end() ? -1 : motion.skeleton.Find(it->second);
  if (joint < 0) {
    throw std::runtime_error(motion.source + ": joint map '" + map.name + "' gives no joint of " +
                             "this skeleton for '" + key + "'");
  }
  return joint;
}

// Linear resampling of a trajectory (base poses by slerp) onto a new frame rate.
JointTrajectory Resample(const JointTrajectory& in, double fps) {
  JointTrajectory out;
  out.joint_names = in.joint_names;
  out.source = in.source;
  const double duration = in.duration_s();
  const int frames = static_cast<int>(std::floor(duration * fps + 1e-9)) + 1;
  out.positions.resize(frames, in.num_joints());
  if (in.base_poses) out.base_poses.emplace();
  int segment = 0;
  for (int f = 0; f < frames; ++f) {
    const double t = in.times_s.front() + f / fps;
    while (segment + 2 < in.num_frames() && in.times_s[static_cast<size_t>(segment + 1)] <= t) {
      ++segment;
    }
    const int next = std::min(segment + 1, in.num_frames() - 1);
    const double t0 = in.times_s[static_cast<size_t>(segment)];
    const double t1 = in.times_s[static_cast<size_t>(next)];
    const double s = next == segment ? 0.0 : std::clamp((t - t0) / (t1 - t0), 0.0, 1.0);
    out.times_s.push_back(t);
    // a + s (b − a), kept between a and b: rounding must not push a value at a joint limit
    // past it.
    const auto from = in.positions.row(segment).array();
    const auto to = in.positions.row(next).array();
    out.positions.row(f) = (from + s * (to - from)).max(from.min(to)).min(from.max(to)).matrix();
    if (in.base_poses) {
      const BasePose& a = (*in.base_poses)[static_cast<size_t>(segment)];
      const BasePose& b = (*in.base_poses)[static_cast<size_t>(next)];
      BasePose pose;
      pose.position_m = (1 - s) * a.position_m + s * b.position_m;
      pose.orientation = a.orientation.slerp(s, b.orientation);
      out.base_poses->push_back(pose);
    }
  }
  return out;
}

// The heading the base follows: the hips' yaw unwrapped, smoothed over
// options.base_heading_smoothing_s and brought within the base yaw rate and acceleration
// limits (LimitJointMotion). The hip line swings with every step, twist and throw (on
// HumanML3D 012314 it turns at up to ±6.7 rad/s for a tenth of a second while the walker
// throws); the base must not: the whole robot would be yanked around its vertical axis. What
// the base does not turn, the waist takes up (the key points are turned by the difference).
std::vector<double> BaseHeading(const std::vector<double>& yaw, double fps,
                                const RetargetOptions& options, std::vector<std::string>* notes) {
  JointTrajectory track;
  track.joint_names = {"base_yaw"};
  track.positions.resize(static_cast<Eigen::Index>(yaw.size()), 1);
  for (size_t f = 0; f < yaw.size(); ++f) {
    double value = yaw[f];
    if (f > 0) {
      const double previous = track.positions(static_cast<Eigen::Index>(f - 1), 0);
      value = previous + std::remainder(yaw[f] - previous, 2.0 * M_PI);
    }
    track.positions(static_cast<Eigen::Index>(f), 0) = value;
    track.times_s.push_back(static_cast<double>(f) / fps);
  }
  if (options.base_heading_smoothing_s > 0.0) {
    SmoothTrajectory(&track,
                     static_cast<int>(std::lround(0.5 * options.base_heading_smoothing_s * fps)));
  }
  if (options.base_yaw_rate_limit_rad_s > 0.0 && options.base_yaw_acceleration_limit_rad_s2 > 0.0) {
    MotionBounds bounds;
    bounds.lower = Eigen::VectorXd::Constant(1, -std::numeric_limits<double>::infinity());
    bounds.upper = Eigen::VectorXd::Constant(1, std::numeric_limits<double>::infinity());
    bounds.velocity = Eigen::VectorXd::Constant(1, options.base_yaw_rate_limit_rad_s);
    bounds.acceleration = Eigen::VectorXd::Constant(1, options.base_yaw_acceleration_limit_rad_s2);
    const MotionLimitReport report = LimitJointMotion(&track, bounds, 1.0);
    if (!report.joints.empty()) {
      char text[200];
      std::snprintf(text, sizeof(text),
                    "base heading held to %.1f rad/s and %.0f rad/s^2 (the hips turned at up to "
                    "%.1fx and %.1fx that); it moved by up to %.2f rad",
                    options.base_yaw_rate_limit_rad_s, options.base_yaw_acceleration_limit_rad_s2,
                    report.worst_speed_ratio_before, report.worst_acceleration_ratio_before,
                    report.max_change);
      notes->push_back(text);
    }
  }
  return {track.positions.data(), track.positions.data() + track.positions.size()};
}

}  // namespace

HumanMotion ReadHumanMotion(const std::string& path, double npy_fps, int sample, double bvh_scale) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".npy") {
    NpyReadOptions options;
    options.fps = npy_fps;
    options.sample = sample;
    return ReadHumanMl3dNpy(path, options);
  }
  if (ext == ".bvh") {
    BvhReadOptions options;
    options.scale = bvh_scale;
    return ReadBvh(path, options);
  }
  throw std::runtime_error(path + ": expected a .npy (HumanML3D) or .bvh human motion, found '" +
                           ext + "'");
}

RetargetResult Retarget(const HumanMotion& motion, const RobotModel& model,
                        const RetargetConfig& config, const JointMap& map,
                        const RetargetOptions& options) {
  if (motion.num_frames() < 1) throw std::runtime_error(motion.source + ": no frames");
  const std::vector<Eigen::Matrix3Xd> human = HumanKeyPoints(motion, map, config);
  const int left_hip = MappedJoint(motion, map, "left_hip");
  const int right_hip = MappedJoint(motion, map, "right_hip");
  const int root = MappedJoint(motion, map, config.key_points.front().name);

  // The root path over the floor and the heading the hips give.
  const int frames = motion.num_frames();
  std::vector<Eigen::Vector2d> root_xy;
  std::vector<double> yaw;
  for (const Eigen::Matrix3Xd& p : motion.positions_m) {
    root_xy.push_back(p.col(root).head<2>());
    const Eigen::Vector2d left = (p.col(left_hip) - p.col(right_hip)).head<2>();
    yaw.push_back(std::atan2(-left.x(), left.y()));
  }
  RetargetResult result;
  result.segments = ClassifyGait(root_xy, yaw, motion.fps, options.gait);
  const std::vector<double> heading = BaseHeading(yaw, motion.fps, options, &result.notes);

  // Base per frame: held still through a standing segment (a fixed stance), following the
  // pelvis path while walking or turning. A moving segment carries on from where the base
  // stood (the offset from the human path is kept), so a segment change never makes it jump.
  std::vector<BasePose> bases(static_cast<size_t>(frames));
  // Each segment's path is the human's from the segment start, rotated by the heading offset
  // accumulated so far and started where the base stood.
  for (const GaitSegment& segment : result.segments) {
    const auto first = static_cast<size_t>(segment.first_frame);
    Eigen::Vector2d start_xy = root_xy[first];
    double offset_yaw = 0.0;
    if (first > 0) {
      const BasePose& before = bases[first - 1];
      start_xy = before.position_m.head<2>();
      offset_yaw = YawOf(before.orientation.toRotationMatrix()) - heading[first];
    }
    const Eigen::Rotation2Dd turn(offset_yaw);
    for (int f = segment.first_frame; f <= segment.last_frame; ++f) {
      const auto source =
          static_cast<size_t>(segment.mode == GaitMode::kStanding ? segment.first_frame : f);
      BasePose& base = bases[static_cast<size_t>(f)];
      base.position_m << start_xy + turn * (root_xy[source] - root_xy[first]),
          options.standing_root_height_m;
      base.orientation = Eigen::AngleAxisd(heading[source] + offset_yaw, Eigen::Vector3d::UnitZ());
    }
  }

  IkOptions ik_options;
  ik_options.joints = config.ik_joints;
  const UpperBodyIk ik(model, ik_options);
  std::optional<GeneticLocalSearch> ga;
  if (config.ga.enabled) ga.emplace(model, config.ga);
  result.ga.enabled = config.ga.enabled;
  result.ga.seed = config.seed;
  for (const GaStage& stage : config.ga.stages) result.ga.stages.push_back(stage.name);
  result.ga.mean_f_before.assign(config.ga.stages.size(), 0.0);
  result.ga.mean_f_after.assign(config.ga.stages.size(), 0.0);

  const std::vector<double> lengths = RobotSegmentLengths(model, config);
  const int root_marker = config.key_points.front().robot_marker;
  // Where the root key point sits in the root link frame (the waist centre on humanoid58).
  const Eigen::Vector3d p_root_marker = MarkerPosition(
      model, ForwardKinematics(model, Eigen::Isometry3d::Identity(), model.default_positions()),
      root_marker);

  JointTrajectory& out = result.trajectory;
  out.joint_names = model.position_names();
  out.positions.resize(frames, model.num_positions());
  out.source = motion.source;
  Eigen::VectorXd q = model.default_positions();
  std::vector<Eigen::Isometry3d> X_world_link;
  std::vector<std::vector<MarkerTarget>> frame_targets(static_cast<size_t>(frames));
  const double dt = 1.0 / motion.fps;
  std::vector<OrientationTarget> orientations;
  // Every orientation key's target per frame (weight-0 keys too, for the report).
  std::vector<std::vector<OrientationTarget>> frame_orientations(static_cast<size_t>(frames));
  // The skeleton joint whose rotation drives each orientation key, and the link's orientation
  // with the skeleton at its rest pose.
  std::vector<int> orientation_joint;
  std::vector<Eigen::Matrix3d> R_link_rest;
  if (motion.orientations) {
    std::string links;
    for (const OrientationKey& key : config.orientation_keys) {
      orientation_joint.push_back(
          MappedJoint(motion, map, config.key_points[static_cast<size_t>(key.key_point)].name));
      R_link_rest.push_back(RestPoseLinkOrientation(key, config, map));
      if (key.weight > 0.0) links += (links.empty() ? "" : ", ") + model.link(key.link).name;
    }
    if (!links.empty()) {
      result.notes.push_back("orientation targets from the input's joint rotations: " + links);
    }
  }
  // An orientation key on the link of a keep-out segment's end (the hand on the wrist) turns
  // that segment's extension: at q = 0 the hand continues the forearm, so the extension's
  // direction in the link frame is the segment's direction there.
  std::vector<int> keep_out_key(config.orientation_keys.size(), -1);
  std::vector<Eigen::Vector3d> d_link_extension(config.orientation_keys.size(),
                                                Eigen::Vector3d::Zero());
  // Per keep-out segment on each frame: the hand's direction, or zero (along the segment).
  std::vector<Eigen::Vector3d> hand_directions(config.keep_out_segments.size(),
                                               Eigen::Vector3d::Zero());
  {
    const std::vector<Eigen::Isometry3d> X_zero = ForwardKinematics(
        model, Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(model.num_positions()));
    for (size_t o = 0; o < config.orientation_keys.size(); ++o) {
      const OrientationKey& key = config.orientation_keys[o];
      for (size_t s = 0; s < config.keep_out_segments.size(); ++s) {
        const auto [a, b] = config.keep_out_segments[s];
        const int marker_a = config.key_points[static_cast<size_t>(a)].robot_marker;
        const int marker_b = config.key_points[static_cast<size_t>(b)].robot_marker;
        if (b != key.key_point || model.markers()[static_cast<size_t>(marker_b)].link != key.link) {
          continue;
        }
        const Eigen::Vector3d d_world =
            MarkerPosition(model, X_zero, marker_b) - MarkerPosition(model, X_zero, marker_a);
        if (d_world.norm() < 1e-9) continue;
        // In the link frame, so that a target orientation R of the link turns it to R · d_link.
        keep_out_key[o] = static_cast<int>(s);
        d_link_extension[o] =
            X_zero[static_cast<size_t>(key.link)].linear().transpose() * d_world.normalized();
      }
    }
  }
  const Eigen::VectorXd max_step =
      std::max(options.ik_speed_fraction, 1e-6) * dt * model.velocity_limits();
  double ik_sum = 0.0;
  int ik_count = 0;
  double rounds = 0.0;
  auto marker_errors = [&](const Eigen::Isometry3d& X_world_root, const Eigen::VectorXd& config_q,
                           const std::vector<MarkerTarget>& targets, double* sum, double* max) {
    ForwardKinematics(model, X_world_root, config_q, &X_world_link);
    for (const MarkerTarget& target : targets) {
      const double error =
          (MarkerPosition(model, X_world_link, target.marker) - target.p_world).norm();
      *sum += error;
      *max = std::max(*max, error);
    }
  };
  for (int f = 0; f < frames; ++f) {
    const Eigen::Isometry3d X_world_root = bases[static_cast<size_t>(f)].ToIsometry();
    // The human's key points turned about its root by the difference between the base heading
    // and the human's (the base holds its heading while standing), so the upper body keeps its
    // pose relative to the pelvis.
    const Eigen::Matrix3d R_base = bases[static_cast<size_t>(f)].orientation.toRotationMatrix();
    const double heading_offset = YawOf(R_base) - yaw[static_cast<size_t>(f)];
    const Eigen::Matrix3Xd& p_human = human[static_cast<size_t>(f)];
    const Eigen::Vector3d p_human_root = p_human.col(0);
    const Eigen::Matrix3Xd turned =
        (Eigen::AngleAxisd(heading_offset, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
         (p_human.colwise() - p_human_root))
            .colwise() +
        p_human_root;
    Eigen::Matrix3Xd adapted = AdaptShape(turned, config, lengths, X_world_root * p_root_marker);
    // Head and hand orientations from the input's joint rotations: the reader gives M · R_bvh;
    // M · R_bvh · Mᵀ is the rotation from the rest pose in the robot frame. Keys of weight 0
    // are only measured.
    orientations.clear();
    std::fill(hand_directions.begin(), hand_directions.end(), Eigen::Vector3d::Zero());
    if (motion.orientations) {
      const std::vector<Eigen::Quaterniond>& R_joint =
          (*motion.orientations)[static_cast<size_t>(f)];
      const Eigen::Matrix3d turn =
          Eigen::AngleAxisd(heading_offset, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      for (size_t o = 0; o < config.orientation_keys.size(); ++o) {
        const OrientationKey& key = config.orientation_keys[o];
        const Eigen::Matrix3d R = turn * R_joint[static_cast<size_t>(orientation_joint[o])] *
                                  YUpToRobotFrame().transpose() * R_link_rest[o];
        const OrientationTarget target{key.link, Eigen::Quaterniond(R), key.weight};
        frame_orientations[static_cast<size_t>(f)].push_back(target);
        if (key.weight > 0.0) orientations.push_back(target);
        if (key.weight > 0.0 && keep_out_key[o] >= 0) {
          hand_directions[static_cast<size_t>(keep_out_key[o])] = R * d_link_extension[o];
        }
      }
    }
    if (!config.keep_out_boxes.empty()) {
      // The boxes where the previous frame left the body; a hand whose orientation is a target
      // is kept out along the direction that target gives it (bent at the wrist, it does not
      // continue the forearm).
      ForwardKinematics(model, X_world_root, q, &X_world_link);
      KeepOutOfBoxes(config, X_world_link, &adapted, &hand_directions);
    }
    std::vector<MarkerTarget>& targets = frame_targets[static_cast<size_t>(f)];
    for (size_t k = 0; k < config.key_points.size(); ++k) {
      if (config.key_points[k].weight <= 0.0) continue;
      targets.push_back({config.key_points[k].robot_marker,
                         adapted.col(static_cast<Eigen::Index>(k)), config.key_points[k].weight});
    }
    // Warm-started from the previous frame, and after the first frame no joint moves faster
    // than ik_speed_fraction of its limit. When that lands far off (a local minimum the arm
    // twisted into), a solve from the default pose finds the right basin; the frame then moves
    // toward that solution at the allowed speed instead of jumping to it.
    const Eigen::VectorXd* bound = f > 0 && options.ik_speed_fraction > 0.0 ? &max_step : nullptr;
    IkResult solved = ik.Solve(X_world_root, targets, orientations, q, q, bound);
    if (solved.max_error_m > kRestartError_m) {
      const IkResult fresh =
          ik.Solve(X_world_root, targets, orientations, model.default_positions(), q);
      if (fresh.rms_error_m < solved.rms_error_m) {
        // Moving toward the better basin may cost error for a frame or two; it is taken
        // whenever that basin is better, so the arm does not stay in the worse one.
        solved = bound != nullptr ? ik.Solve(X_world_root, targets, orientations, fresh.q, q, bound)
                                  : fresh;
      }
    }
    marker_errors(X_world_root, solved.q, targets, &ik_sum, &result.ik_max_error_m);
    ik_count += static_cast<int>(targets.size());
    if (ga) {
      const Eigen::VectorXd q_previous = q;
      // One stream per frame, so a frame's search does not depend on how many numbers the
      // frames before it drew.
      const uint64_t frame_seed =
          config.seed ^ (0x9E3779B97F4A7C15ull * static_cast<uint64_t>(f + 1));
      const GaFrameResult refined = ga->Refine(X_world_root, targets, orientations, solved.q,
                                               f > 0 ? &q_previous : nullptr, dt, frame_seed);
      for (size_t s = 0; s < refined.f_before.size(); ++s) {
        result.ga.mean_f_before[s] += refined.f_before[s] / frames;
        result.ga.mean_f_after[s] += refined.f_after[s] / frames;
      }
      result.ga.frames_searched += refined.rounds > 0 ? 1 : 0;
      rounds += refined.rounds;
      result.ga.evaluations += refined.evaluations;
      q = refined.q;
    } else {
      q = solved.q;
    }
    out.positions.row(f) = q.transpose();
    out.times_s.push_back(f / motion.fps);
  }
  result.ik_mean_error_m = ik_count > 0 ? ik_sum / ik_count : 0.0;
  result.ga.mean_rounds = rounds / frames;
  if (options.speed_limit_fraction > 0.0) {
    result.speed_limit =
        LimitJointSpeed(&out, model.velocity_limits(), options.speed_limit_fraction);
    if (result.speed_limit.frames_limited > 0) {
      std::string joints;
      for (const std::string& j : result.speed_limit.joints)
        joints += (joints.empty() ? "" : ", ") + j;
      char text[160];
      std::snprintf(text, sizeof(text),
                    "joint-speed pass held back %d value(s) in %d frame(s) (worst step %.1fx the "
                    "allowed speed): ",
                    result.speed_limit.values_limited, result.speed_limit.frames_limited,
                    result.speed_limit.worst_ratio);
      result.notes.push_back(text + joints);
    }
  }

  if (options.smoothing_s > 0.0) {
    SmoothTrajectory(&out, static_cast<int>(std::lround(0.5 * options.smoothing_s * motion.fps)));
  }
  const auto upper_body_bases = bases;
  // Lower body: the robot's gait for each segment (core/motion/gait_cycle.h). Standing keeps
  // the stance; walking and turning get the gait cycle's legs and base, the pelvis path kept.
  // It runs after the upper body, whose joints do not depend on where the base stands.
  bool moving = false;
  for (const GaitSegment& segment : result.segments) moving |= segment.mode != GaitMode::kStanding;
  const bool balance_standing = config.gait.sway && config.gait.balance_standing;
  if (!moving && !balance_standing) {
    result.notes.push_back("legs hold the standing stance");
  } else {
    // The robot walks the pelvis path at its own pace: behind the human where the path is
    // faster than the gait, catching up where the human slows or stands.
    PathRetimeLimits limits;
    limits.max_speed_m_s = config.gait.max_speed_m_s;
    limits.max_side_speed_m_s = config.gait.max_side_speed_m_s;
    limits.max_yaw_rate_rad_s = config.gait.max_yaw_rate_rad_s;
    limits.catch_up_rate = config.gait.catch_up_rate;
    limits.hold_s = config.gait.transition_s;
    limits.smoothing_s = config.gait.step_duration_s;
    result.retiming = RetimeBasePath(result.segments, motion.fps, limits, &bases);
    const PathRetiming& timing = result.retiming;
    if (timing.retimed) {
      // A changing pace turns the heading's speed changes into new ones: held to the same
      // limits again.
      std::vector<double> robot_yaw;
      for (const BasePose& base : bases) {
        robot_yaw.push_back(YawOf(base.orientation.toRotationMatrix()));
      }
      RetargetOptions limit_only = options;
      limit_only.base_heading_smoothing_s = 0.0;
      std::vector<std::string> unused;
      robot_yaw = BaseHeading(robot_yaw, motion.fps, limit_only, &unused);
      for (size_t f = 0; f < bases.size(); ++f) {
        bases[f].orientation = Eigen::AngleAxisd(robot_yaw[f], Eigen::Vector3d::UnitZ());
      }
    }
    char text[240];
    if (timing.retimed) {
      std::snprintf(text, sizeof(text),
                    "base path re-timed to the gait's %.2f m/s and %.2f rad/s (the path asked up "
                    "to %.1fx that): the robot walks up to %.2f s / %.2f m behind the human and "
                    "ends %.2f s / %.2f m short of it",
                    limits.max_speed_m_s, limits.max_yaw_rate_rad_s, timing.worst_demand,
                    timing.max_lag_s, timing.max_lag_m, timing.end_lag_s, timing.end_short_m);
      result.notes.push_back(text);
    }
    try {
      const GaitCycleResult gait =
          ApplyGaitCycle(model, config.gait, timing.segments, motion.fps, &bases, &out.positions);
      for (size_t s = 0; s < timing.segments.size(); ++s) {
        const int source = timing.source_segment[s];
        if (source >= 0)
          result.segments[static_cast<size_t>(source)].steps += gait.steps_per_segment[s];
      }
      if (moving) {
        std::snprintf(text, sizeof(text),
                      "gait cycle in walking and turning segments: %zu steps (%d foothold(s) "
                      "kept from crossing the stance foot), longest %.2f m, worst sole error "
                      "%.1f mm / %.2f rad",
                      gait.steps.size(), gait.footholds_moved, gait.longest_step_m,
                      1000.0 * gait.max_sole_error_m, gait.max_sole_error_rad);
        result.notes.push_back(text);
      }
      if (balance_standing) {
        std::snprintf(text, sizeof(text),
                      "standing balance: the base moved up to %.0f mm over the still feet to keep "
                      "the zero-moment point of the upper body's motion between them",
                      1000.0 * gait.max_standing_shift_m);
        result.notes.push_back(text);
      }
      result.notes.insert(result.notes.end(), gait.notes.begin(), gait.notes.end());
      // Footholds out of reach (a path faster than the gait) can snap a leg: the same speed
      // pass as the upper body's keeps it within the limits (the foot slips there).
      if (options.speed_limit_fraction > 0.0) {
        const SpeedLimitReport legs =
            LimitJointSpeed(&out, model.velocity_limits(), options.speed_limit_fraction);
        // a + (b − a) can round past b: keep the limits exact.
        for (Eigen::Index f = 0; f < out.positions.rows(); ++f) {
          out.positions.row(f) = out.positions.row(f)
                                     .cwiseMax(model.lower_limits().transpose())
                                     .cwiseMin(model.upper_limits().transpose());
        }
        if (legs.frames_limited > 0) {
          std::snprintf(text, sizeof(text),
                        "gait: joint-speed pass held back %d leg value(s) in %d frame(s) (worst "
                        "step %.1fx the allowed speed)",
                        legs.values_limited, legs.frames_limited, legs.worst_ratio);
          result.notes.push_back(text);
        }
      }
    } catch (const std::runtime_error& e) {
      result.notes.push_back(std::string("no gait cycle (") + e.what() +
                             "): the legs hold the standing stance and the base follows the "
                             "pelvis path (assisted in the replay)");
    }
  }
  // The acceleration pass last, over every joint: the legs of the gait cycle too.
  if (options.acceleration_limits.size() > 0) {
    if (options.acceleration_limits.size() != model.num_positions()) {
      throw std::invalid_argument(
          "Retarget: " + std::to_string(model.num_positions()) + " coordinates but " +
          std::to_string(options.acceleration_limits.size()) + " acceleration limits");
    }
    MotionBounds bounds{model.lower_limits(), model.upper_limits(), model.velocity_limits(),
                        options.acceleration_limits};
    result.motion_limit = LimitJointMotion(&out, bounds, options.motion_limit_fraction);
    result.motion_limit_run = true;
    const MotionLimitReport& limited = result.motion_limit;
    if (!limited.joints.empty()) {
      std::string joints;
      for (const std::string& j : limited.joints) joints += (joints.empty() ? "" : ", ") + j;
      char text[240];
      std::snprintf(text, sizeof(text),
                    "acceleration pass re-solved %zu joint track(s), %d frame(s) changed by up "
                    "to %.3f rad: worst acceleration %.2f -> %.2f x the limit, speed %.2f -> "
                    "%.2f x: ",
                    limited.joints.size(), limited.frames_changed, limited.max_change,
                    limited.worst_acceleration_ratio_before, limited.worst_acceleration_ratio_after,
                    limited.worst_speed_ratio_before, limited.worst_speed_ratio_after);
      result.notes.push_back(text + joints);
    }
  }

  // Marker errors of the output as written, against the base the upper body was solved on
  // (the gait's sway and crouch move the whole body, not the pose relative to the pelvis).
  double sum_error = 0.0;
  int count_error = 0;
  for (int f = 0; f < frames; ++f) {
    const std::vector<MarkerTarget>& targets = frame_targets[static_cast<size_t>(f)];
    double frame_sum = 0.0;
    marker_errors(upper_body_bases[static_cast<size_t>(f)].ToIsometry(),
                  out.positions.row(f).transpose(), targets, &frame_sum, &result.max_error_m);
    result.frame_error_m.push_back(
        targets.empty() ? 0.0 : frame_sum / static_cast<double>(targets.size()));
    sum_error += frame_sum;
    count_error += static_cast<int>(targets.size());
  }
  result.mean_error_m = count_error > 0 ? sum_error / count_error : 0.0;
  // Orientation errors of the output as written, on the same bases.
  if (motion.orientations) {
    for (const OrientationKey& key : config.orientation_keys) {
      result.orientation_errors.push_back(
          {model.link(key.link).name, config.key_points[static_cast<size_t>(key.key_point)].name,
           key.weight, 0.0, 0.0});
    }
    for (int f = 0; f < frames; ++f) {
      ForwardKinematics(model, upper_body_bases[static_cast<size_t>(f)].ToIsometry(),
                        out.positions.row(f).transpose(), &X_world_link);
      const std::vector<OrientationTarget>& targets = frame_orientations[static_cast<size_t>(f)];
      for (size_t o = 0; o < targets.size(); ++o) {
        const Eigen::Matrix3d R_link = X_world_link[static_cast<size_t>(targets[o].link)].linear();
        const double angle_deg =
            Eigen::AngleAxisd(R_link *
                              targets[o].R_world.normalized().toRotationMatrix().transpose())
                .angle() *
            180.0 / M_PI;
        OrientationError& error = result.orientation_errors[o];
        error.mean_deg += angle_deg / frames;
        error.max_deg = std::max(error.max_deg, angle_deg);
      }
    }
  }

  out.base_poses = std::move(bases);
  if (options.fps > 0.0 && std::abs(options.fps - motion.fps) > 1e-9) {
    out = Resample(out, options.fps);
    if (result.motion_limit_run) {
      // Linear interpolation turns speed changes into steps at the input frames: the output
      // rate needs its own pass.
      MotionBounds bounds{model.lower_limits(), model.upper_limits(), model.velocity_limits(),
                          options.acceleration_limits};
      const MotionLimitReport resampled =
          LimitJointMotion(&out, bounds, options.motion_limit_fraction);
      if (!resampled.joints.empty()) {
        char text[160];
        std::snprintf(text, sizeof(text),
                      "acceleration pass at the output rate re-solved %zu joint track(s): worst "
                      "acceleration %.2f -> %.2f x the limit",
                      resampled.joints.size(), resampled.worst_acceleration_ratio_before,
                      resampled.worst_acceleration_ratio_after);
        result.notes.push_back(text);
      }
    }
  }
  return result;
}

}  // namespace rehearse::core
