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

}  // namespace rehearse::apps
