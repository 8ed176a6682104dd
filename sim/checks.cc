#include "sim/checks.h"

#include <stdexcept>

#include "core/safety/gate.h"
#include "core/safety/joint_checks.h"
#include "sim/kinematic_checks.h"
#include "sim/link_hulls.h"
#include "sim/physics_replay.h"

namespace rehearse::sim {

std::vector<std::unique_ptr<core::Check>> MakeAllChecks(const core::SafetyConfig& config) {
  std::vector<std::unique_ptr<core::Check>> checks = core::MakeKinematicChecks(config);
  checks.push_back(std::make_unique<GroundCheck>(config.ground));
  checks.push_back(std::make_unique<BalanceCheck>(config.balance, config.ground.foot_links));
  checks.push_back(std::make_unique<SelfCollisionCheck>(config.self_collision));
  checks.push_back(
      std::make_unique<PhysicsReplayCheck>(config.physics_replay, config.ground.foot_links));
  return checks;
}

void ValidateSafetyConfig(const core::SafetyConfig& config, const core::RobotModel& model) {
  core::ValidateJointOverrides(config.joint_velocity.overrides, model, "joint_velocity.overrides");
  core::ValidateJointOverrides(config.joint_acceleration.overrides, model,
                               "joint_acceleration.overrides");
  FindFootLinks(model, LinkHulls(model), config.ground.foot_links);
  ParseLinkPairs(config.self_collision.allowed_pairs, &model);
  if (!(config.balance.zmp_window_s >= 0.0)) {
    throw std::invalid_argument("balance.zmp_window_s: expected a window >= 0 s (0: quasi-static)");
  }
  const auto& replay = config.physics_replay;
  if (!(replay.rate_hz > 0.0)) {
    throw std::invalid_argument("physics_replay.rate_hz: expected a rate > 0 Hz");
  }
  if (!(replay.release_rate_hz > 0.0)) {
    throw std::invalid_argument("physics_replay.release_rate_hz: expected a rate > 0 Hz");
  }
  if (replay.solver_iterations < 1 || replay.assisted_solver_iterations < 1) {
    throw std::invalid_argument(
        "physics_replay.solver_iterations and assisted_solver_iterations: expected at least 1");
  }
  if (!(replay.stiffness_per_effort > 0.0) || replay.damping_s < 0.0) {
    throw std::invalid_argument(
        "physics_replay.stiffness_per_effort must be > 0 and damping_s >= 0");
  }
}

std::vector<std::string> AllCheckNames() {
  return core::Gate(MakeAllChecks(core::SafetyConfig{})).check_names();
}

}  // namespace rehearse::sim
