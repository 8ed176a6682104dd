#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/robot/urdf_loader.h"

namespace rehearse::apps {

/// The built-in robot, used when --robot is not given.
std::string DefaultRobotPath();

/// The flags every robot-using subcommand shares: --package NAME=DIR (repeatable).
struct RobotFlags {
  std::vector<std::string> packages;

  void Add(CLI::App* command);
  /// Loads the URDF with the package map; throws with the loader's message.
  core::LoadedRobot Load(const std::string& urdf_path) const;
};

/// Runs `body` and turns a thrown exception into "rehearse: MESSAGE" on stderr and exit code 2.
int ReportErrors(const std::function<int()>& body);

/// Registers the function that runs when this subcommand was chosen.
void SetSelected(std::function<int()> run);

/// The convention of ROS/Gazebo URDFs: a root link named `world` fixes the robot in place.
bool IsFixedBase(const core::RobotModel& model);

/// The checks to run on `model`: `requested` (empty: all), except that a fixed-base robot stands
/// on no floor, so ground, balance and the floating-base physics replay are left out of the
/// default and refused (std::runtime_error naming the check) when requested.
std::vector<std::string> ChecksForRobot(const core::RobotModel& model,
                                        const std::vector<std::string>& requested);

}  // namespace rehearse::apps
