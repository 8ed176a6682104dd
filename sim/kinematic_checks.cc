#include "sim/kinematic_checks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "core/robot/kinematics.h"
#include "core/safety/support_polygon.h"
#include "sim/link_hulls.h"
#include "sim/robot_builder.h"
#include "sim/world.h"

namespace rehearse::sim {
namespace {

double FrameTime(const core::BoundTrajectory& motion, int f) {
  return motion.times_s[static_cast<size_t>(f)];
}

core::CheckOutcome Finish(std::string_view name, core::ViolationCollector* collector) {
  core::CheckOutcome outcome;
  outcome.check = std::string(name);
  outcome.violations = collector->Finish();
  outcome.passed = outcome.violations.empty();
  return outcome;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> ParseLinkPairs(
    const std::vector<std::string>& pairs, const core::RobotModel* model) {
  std::vector<std::pair<std::string, std::string>> parsed;
  for (const std::string& pair : pairs) {
    const size_t bar = pair.find('|');
    if (bar == std::string::npos || bar == 0 || bar + 1 == pair.size()) {
      throw std::invalid_argument(
          "self_collision.allowed_pairs: expected 'link_a|link_b', found '" + pair + "'");
    }
    parsed.emplace_back(pair.substr(0, bar), pair.substr(bar + 1));
    for (const std::string& link : {parsed.back().first, parsed.back().second}) {
      if (model != nullptr && model->FindLink(link) < 0) {
        throw std::invalid_argument("self_collision.allowed_pairs: '" + link +
                                    "' is not a link of robot '" + model->name() + "'");
      }
    }
  }
  return parsed;
}

SelfCollisionCheck::SelfCollisionCheck(core::SafetyConfig::SelfCollision params)
    : params_(std::move(params)), allowed_(ParseLinkPairs(params_.allowed_pairs)) {}

core::CheckOutcome SelfCollisionCheck::Run(const core::MotionInput& input) const {
  const core::RobotModel& model = input.model;
  const core::BoundTrajectory& motion = input.motion;
  ParseLinkPairs(params_.allowed_pairs, &model);
  WorldOptions world_options;
  world_options.ground = false;
  World world(world_options);
  RobotBuildOptions options;
  options.fixed_base = true;
  options.ground_collision = false;
  options.joint_limits = false;
  options.excluded_collision_pairs = allowed_;
  SimRobot& robot = AddRobot(world, model, options);

  // Self-collision does not depend on where the robot stands: replay at the origin.
  core::ViolationCollector collector(std::string(name()), "m");
  for (int f = 0; f < motion.num_frames(); ++f) {
    robot.SetState(Eigen::Isometry3d::Identity(), motion.q.row(f).transpose());
    for (const Contact& contact : robot.QueryContacts(-params_.penetration_tolerance_m)) {
      if (contact.link_b == kEnvironment) continue;
      const std::string subject =
          model.link(contact.link_a).name + "|" + model.link(contact.link_b).name;
      const double depth = -contact.distance_m;
      collector.Add(subject, f, FrameTime(motion, f), depth, params_.penetration_tolerance_m, depth,
                    "m", "links interpenetrate");
    }
  }
  return Finish(name(), &collector);
}

core::CheckOutcome GroundCheck::Run(const core::MotionInput& input) const {
  const core::RobotModel& model = input.model;
  const core::BoundTrajectory& motion = input.motion;
  const LinkHulls hulls(model);
  const std::vector<int> feet = FindFootLinks(model, hulls, params_.foot_links);
  std::vector<bool> is_foot(model.links().size(), false);
  for (int link : feet) is_foot[static_cast<size_t>(link)] = true;
  const std::vector<Eigen::Isometry3d> bases = MotionBasePoses(model, hulls, feet, motion);

  core::ViolationCollector collector(std::string(name()), "m");
  std::vector<Eigen::Isometry3d> X_world_link;
  for (int f = 0; f < motion.num_frames(); ++f) {
    core::ForwardKinematics(model, bases[static_cast<size_t>(f)], motion.q.row(f).transpose(),
                            &X_world_link);
    for (size_t l = 0; l < model.links().size(); ++l) {
      const double z = hulls.LowestZ(static_cast<int>(l), X_world_link[l]);
      if (!std::isfinite(z)) continue;
      const std::string& link = model.links()[l].name;
      if (z < -params_.penetration_tolerance_m) {
        collector.Add(link, f, FrameTime(motion, f), z, -params_.penetration_tolerance_m, -z, "m",
                      "below the floor");
      } else if (!is_foot[l] && z < params_.contact_distance_m) {
        collector.Add(link, f, FrameTime(motion, f), z, params_.contact_distance_m,
                      params_.contact_distance_m - z, "m", "non-foot link touches the floor");
      }
    }
  }
  core::CheckOutcome outcome = Finish(name(), &collector);
  std::string names;
  for (int link : feet) names += (names.empty() ? "" : ", ") + model.link(link).name;
  outcome.notes.push_back("foot links: " + (names.empty() ? std::string("none found") : names));
  outcome.notes.push_back(motion.base_poses ? "base: the motion's own trajectory"
                                            : "base: upright, feet resting on the floor");
  return outcome;
}

core::CheckOutcome BalanceCheck::Run(const core::MotionInput& input) const {
  const core::RobotModel& model = input.model;
  const core::BoundTrajectory& motion = input.motion;
  const LinkHulls hulls(model);
  const std::vector<int> feet = FindFootLinks(model, hulls, foot_links_);
  const std::vector<Eigen::Isometry3d> bases = MotionBasePoses(model, hulls, feet, motion);
  const int frames = motion.num_frames();

  std::vector<Eigen::Isometry3d> X_world_link;
  std::vector<Eigen::Vector3d> com(static_cast<size_t>(frames));
  for (int f = 0; f < frames; ++f) {
    core::ForwardKinematics(model, bases[static_cast<size_t>(f)], motion.q.row(f).transpose(),
                            &X_world_link);
    com[static_cast<size_t>(f)] = core::CenterOfMass(model, X_world_link);
  }
  // The point that must lie over the support: the cart-table zero-moment point for a motion
  // that carries its own base trajectory (its centre of mass accelerates), the centre of mass
  // otherwise. The second difference spans ±m frames; frames outside the motion repeat its
  // first or last (the robot holds them, as the physics replay does).
  const bool dynamic = motion.base_poses.has_value() && params_.zmp_window_s > 0.0 && frames > 1;
  const double dt =
      frames > 1 ? (motion.times_s.back() - motion.times_s.front()) / (frames - 1) : 1.0;
  const int m = std::max(1, static_cast<int>(std::lround(0.5 * params_.zmp_window_s / dt)));
  constexpr double kGravity = 9.81;
  auto tested_point = [&](int f) -> Eigen::Vector2d {
    const Eigen::Vector3d& c = com[static_cast<size_t>(f)];
    if (!dynamic) return c.head<2>();
    const Eigen::Vector3d& before = com[static_cast<size_t>(std::max(0, f - m))];
    const Eigen::Vector3d& after = com[static_cast<size_t>(std::min(frames - 1, f + m))];
    const double h = m * dt;
    const Eigen::Vector3d acceleration = (after - 2.0 * c + before) / (h * h);
    // Height over the floor (z = 0).
    return c.head<2>() - c.z() * acceleration.head<2>() / (kGravity + acceleration.z());
  };

  core::ViolationCollector collector(std::string(name()), "m");
  std::vector<Eigen::Vector2d> support;
  double min_distance = std::numeric_limits<double>::infinity();
  for (int f = 0; f < frames; ++f) {
    core::ForwardKinematics(model, bases[static_cast<size_t>(f)], motion.q.row(f).transpose(),
                            &X_world_link);
    support.clear();
    for (int link : feet) {
      hulls.FloorPoints(link, X_world_link[static_cast<size_t>(link)], params_.contact_distance_m,
                        &support);
    }
    const double t = FrameTime(motion, f);
    if (support.empty()) {
      double lowest = std::numeric_limits<double>::infinity();
      for (int link : feet) {
        lowest = std::min(lowest, hulls.LowestZ(link, X_world_link[static_cast<size_t>(link)]));
      }
      collector.Add("feet", f, t, lowest, params_.contact_distance_m, lowest, "m",
                    "no foot touches the floor");
      continue;
    }
    const double distance =
        core::SignedDistanceToHull(core::ConvexHull2d(support), tested_point(f));
    min_distance = std::min(min_distance, distance);
    if (distance < params_.margin_m) {
      collector.Add(dynamic ? "zero_moment_point" : "center_of_mass", f, t, distance,
                    params_.margin_m, params_.margin_m - distance, "m",
                    dynamic ? "zero-moment point outside the support polygon"
                            : "centre of mass outside the support polygon");
    }
  }
  core::CheckOutcome outcome = Finish(name(), &collector);
  if (std::isfinite(min_distance)) outcome.figures["min_support_margin_m"] = min_distance;
  char note[160];
  if (dynamic) {
    std::snprintf(note, sizeof(note),
                  "dynamic: cart-table zero-moment point from the centre-of-mass acceleration "
                  "over +/-%d frame(s)",
                  m);
  } else {
    std::snprintf(note, sizeof(note), "quasi-static: centre of mass over the support");
  }
  outcome.notes.push_back(note);
  return outcome;
}

}  // namespace rehearse::sim
