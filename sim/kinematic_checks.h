#pragma once

#include "core/safety/check.h"
#include "core/safety/safety_config.h"

namespace rehearse::sim {

/// Parses "link_a|link_b" pairs (self_collision.allowed_pairs). With a model, both names must
/// be links of it. Throws std::invalid_argument naming the key and the pair.
std::vector<std::pair<std::string, std::string>> ParseLinkPairs(
    const std::vector<std::string>& pairs, const core::RobotModel* model = nullptr);

/// `self_collision`: replays the motion kinematically in Bullet (no dynamics) and reports
/// every pair of links whose penetration exceeds the tolerance. Pairs where one link is the
/// nearest ancestor with geometry of the other never count (sim/robot_builder.h), nor the
/// configured allowed pairs.
class SelfCollisionCheck final : public core::Check {
 public:
  explicit SelfCollisionCheck(core::SafetyConfig::SelfCollision params);
  std::string_view name() const override { return "self_collision"; }
  int cost() const override { return 3; }
  core::CheckOutcome Run(const core::MotionInput& input) const override;

 private:
  core::SafetyConfig::SelfCollision params_;
  std::vector<std::pair<std::string, std::string>> allowed_;
};

/// `ground`: with the base placed as sim::MotionBasePoses does, no link may reach more than
/// the tolerance below the floor, and no link other than the feet may touch it.
class GroundCheck final : public core::Check {
 public:
  explicit GroundCheck(core::SafetyConfig::Ground params) : params_(std::move(params)) {}
  std::string_view name() const override { return "ground"; }
  int cost() const override { return 2; }
  core::CheckOutcome Run(const core::MotionInput& input) const override;

 private:
  core::SafetyConfig::Ground params_;
};

/// `balance`: at every frame a point must lie inside the convex hull of the foot points touching
/// the floor (by the margin); a frame where no foot touches the floor fails too. The point is
/// the centre of mass projected on the floor (quasi-static balance) for a motion without a base
/// trajectory; a motion with one (walking, turning) is judged dynamically, by the cart-table
/// zero-moment point of its centre of mass (SafetyConfig::Balance::zmp_window_s), so a gait
/// whose centre of mass swings over the support foot passes single support while leaning out
/// over one foot, or lifting a foot with the centre of mass elsewhere, still fails.
class BalanceCheck final : public core::Check {
 public:
  BalanceCheck(core::SafetyConfig::Balance params, std::vector<std::string> foot_links)
      : params_(params), foot_links_(std::move(foot_links)) {}
  std::string_view name() const override { return "balance"; }
  int cost() const override { return 2; }
  core::CheckOutcome Run(const core::MotionInput& input) const override;

 private:
  core::SafetyConfig::Balance params_;
  std::vector<std::string> foot_links_;
};

}  // namespace rehearse::sim
