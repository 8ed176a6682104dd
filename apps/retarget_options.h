#pragma once

// The retargeting flags shared by `rehearse retarget`, `validate` and `play`, and what they
// turn into: the retargeting config, the human motion read, the joint map and the options.

#include <cstdint>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "core/motion/retarget.h"
#include "core/safety/safety_config.h"

namespace rehearse::apps {

/// --retarget-config, --joint-map, --fps, --npy-fps, --sample, --bvh-scale, --no-ga, --seed,
/// --speed-limit: one definition for every subcommand that retargets human motion.
struct RetargetFlags {
  std::string retarget_config;
  std::string joint_map;
  double fps = 0.0;
  double npy_fps = 20.0;
  int sample = 0;
  double bvh_scale = 0.0;
  bool no_ga = false;
  double speed_limit = 0.95;
  std::optional<uint64_t> seed;

  /// Adds the flags to `command`; `prefix` starts every help text (e.g. "For .npy/.bvh
  /// inputs: " where other inputs are taken too).
  void Add(CLI::App* command, const std::string& prefix = "");
  /// The retargeting YAML (--retarget-config, or retarget.yaml beside `robot_path`) with
  /// --no-ga and --seed applied. Throws the loader's std::runtime_error.
  core::RetargetConfig LoadConfig(const std::string& robot_path,
                                  const core::RobotModel& model) const;
  /// Reads a .npy or .bvh human motion with --npy-fps, --sample and --bvh-scale.
  core::HumanMotion ReadMotion(const std::string& path) const;
  /// --joint-map, or the built-in map that fits the skeleton.
  core::JointMap Map(const core::HumanMotion& motion) const;
  /// --fps and --speed-limit, and the safety gate's joint_acceleration limits from `safety`
  /// for the final speed-and-acceleration pass (so the output meets the gate that checks it).
  core::RetargetOptions Options(const core::RobotModel& model,
                                const core::SafetyConfig& safety) const;
};

/// True for the extensions of human motion (.npy, .bvh; any case).
bool IsHumanMotionPath(const std::string& path);

}  // namespace rehearse::apps
