#include "apps/robot_options.h"

#include <functional>
#include <iostream>

#include "apps/commands.h"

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

}  // namespace rehearse::apps
