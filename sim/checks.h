#pragma once

#include <memory>
#include <vector>

#include "core/safety/check.h"
#include "core/safety/safety_config.h"

namespace rehearse::sim {

/// Every check of the gate, kinematic (core) and physical (sim), configured from `config`:
/// joint_position, joint_velocity, joint_acceleration, ground, balance, self_collision,
/// physics_replay. Throws std::invalid_argument on a malformed allowed pair.
std::vector<std::unique_ptr<core::Check>> MakeAllChecks(const core::SafetyConfig& config);

/// Checks `config` against `model` before a batch starts, so a bad parameter stops the run
/// at once instead of failing every motion: joint overrides and foot links must name parts of
/// the robot, allowed pairs must be "link_a|link_b" of its links, physics rate and iterations
/// positive. Throws std::invalid_argument naming the key ("ground.foot_links: ...").
void ValidateSafetyConfig(const core::SafetyConfig& config, const core::RobotModel& model);

/// Names of MakeAllChecks' checks in the order the gate runs them.
std::vector<std::string> AllCheckNames();

}  // namespace rehearse::sim
