#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/safety/check.h"
#include "core/safety/safety_config.h"

namespace rehearse::core {

/// The safety gate: a set of checks run in order of cost on one motion at a time.
class Gate {
 public:
  /// Takes ownership of the checks; orders them by cost (ties keep the given order).
  explicit Gate(std::vector<std::unique_ptr<Check>> checks);

  /// Runs every check on the motion. Thread-safe: concurrent calls on different motions are
  /// fine (checks are stateless).
  Verdict Run(const MotionInput& input) const;

  /// Check names in the order they run.
  std::vector<std::string> check_names() const;

 private:
  std::vector<std::unique_ptr<Check>> checks_;
};

/// The checks that need no physics: joint_position, joint_velocity, joint_acceleration.
std::vector<std::unique_ptr<Check>> MakeKinematicChecks(const SafetyConfig& config);

/// Keeps the checks named in `names` (all when empty). Throws std::invalid_argument naming an
/// unknown check and listing the known ones.
std::vector<std::unique_ptr<Check>> SelectChecks(std::vector<std::unique_ptr<Check>> checks,
                                                 const std::vector<std::string>& names);

}  // namespace rehearse::core
