#include "sim/checks.h"

#include "core/safety/gate.h"
#include "sim/kinematic_checks.h"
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

std::vector<std::string> AllCheckNames() {
  return core::Gate(MakeAllChecks(core::SafetyConfig{})).check_names();
}

}  // namespace rehearse::sim
