#include "apps/robot_options.h"

#include <functional>
#include <iostream>
#include <stdexcept>

#include "apps/commands.h"
#include "sim/checks.h"

namespace rehearse::apps {
namespace {
std::function<int()>& Selected() {
  static std::function<int()> selected;
  return selected;
}
}  // namespace

std::string DefaultRobotPath() {
  return std::string(REHEARSE_ASSET_DIR) + "/robots/humanoid58/humanoid58.urdf";
}

void RobotFlags::Add(CLI::App* command) {
  command
      ->add_option("--package", packages,
                   "Resolve package://NAME/... meshes in DIR (NAME=DIR, repeatable)")
      ->allow_extra_args(false);
}

core::LoadedRobot RobotFlags::Load(const std::string& urdf_path) const {
  core::UrdfLoadOptions options;
  for (const std::string& mapping : packages)
    options.packages.insert(core::ParsePackageMapping(mapping));
  return core::LoadRobotModel(urdf_path, options);
}

int ReportErrors(const std::function<int()>& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    std::cerr << "rehearse: " << e.what() << "\n";
    return 2;
  }
}

void SetSelected(std::function<int()> run) { Selected() = std::move(run); }

int RunSelected() { return Selected() ? Selected()() : 2; }

bool IsFixedBase(const core::RobotModel& model) { return model.links().front().name == "world"; }

std::vector<std::string> ChecksForRobot(const core::RobotModel& model,
                                        const std::vector<std::string>& requested) {
  if (!IsFixedBase(model)) return requested;
  const auto floating_base_only = [](const std::string& name) {
    return name == "ground" || name == "balance" || name == "physics_replay";
  };
  for (const std::string& name : requested) {
    if (floating_base_only(name)) {
      throw std::runtime_error("--checks: '" + name + "' does not apply to fixed-base robot '" +
                               model.name() + "' (root link 'world')");
    }
  }
  if (!requested.empty()) return requested;
  std::vector<std::string> names;
  for (const std::string& name : sim::AllCheckNames()) {
    if (!floating_base_only(name)) names.push_back(name);
  }
  return names;
}

}  // namespace rehearse::apps
