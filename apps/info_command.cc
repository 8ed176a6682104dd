// `rehearse info`: prints what the loader made of a URDF.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "apps/commands.h"
#include "apps/robot_options.h"
#include "core/robot/kinematics.h"

namespace rehearse::apps {
namespace {

struct InfoArgs {
  std::string urdf;
  RobotFlags robot;
};

std::string Limit(double v) {
  if (std::isinf(v)) return v < 0 ? "-inf" : "inf";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.3f", v);
  return buffer;
}

int RunInfo(const InfoArgs& args) {
  const core::LoadedRobot loaded = args.robot.Load(args.urdf);
  const core::RobotModel& model = *loaded.model;
  const auto poses =
      core::ForwardKinematics(model, Eigen::Isometry3d::Identity(), model.default_positions());
  const Eigen::AlignedBox3d bounds = core::CollisionBounds(model, poses);
  const Eigen::Vector3d com = core::CenterOfMass(model, poses);

  std::printf("robot     %s (%s)\n", model.name().c_str(), model.source_path().c_str());
  std::printf("links     %zu, joints %zu, degrees of freedom %d\n", model.links().size(),
              model.joints().size(), model.num_positions());
  std::printf("mass      %.2f kg\n", model.total_mass_kg());
  std::printf("height    %.3f m (collision geometry at the default pose; meshes not counted)\n",
              bounds.sizes().z());
  std::printf("com       %.3f %.3f %.3f m above the root origin at the default pose\n", com.x(),
              com.y(), com.z());
  std::printf("\n%-34s %-10s %9s %9s %9s %9s  %s\n", "joint", "type", "lower", "upper", "velocity",
              "effort", "parent -> child");
  for (const core::Joint& joint : model.joints()) {
    const bool moving = joint.type != core::JointType::kFixed;
    std::printf(
        "%-34s %-10s %9s %9s %8s%s %8s%s  %s -> %s\n", joint.name.c_str(),
        std::string(core::JointTypeName(joint.type)).c_str(),
        moving ? Limit(joint.lower).c_str() : "-", moving ? Limit(joint.upper).c_str() : "-",
        moving ? Limit(joint.velocity_limit).c_str() : "-", joint.velocity_defaulted ? "*" : " ",
        moving ? Limit(joint.effort_limit).c_str() : "-", joint.effort_defaulted ? "*" : " ",
        model.link(joint.parent_link).name.c_str(), model.link(joint.child_link).name.c_str());
  }
  std::printf("(rad, rad/s, N*m; m, m/s, N for prismatic joints; * = defaulted)\n");
  if (!model.markers().empty()) {
    std::printf("\nmarkers   ");
    for (const core::Marker& marker : model.markers()) std::printf("%s ", marker.name.c_str());
    std::printf("\n");
  }
  std::printf("\nloader defaulted %zu limit(s)%s\n", loaded.report.defaulted.size(),
              loaded.report.defaulted.empty() ? "" : ":");
  for (const std::string& line : loaded.report.defaulted) std::printf("  %s\n", line.c_str());
  for (const std::string& line : loaded.report.notes) std::printf("note: %s\n", line.c_str());
  return 0;
}

}  // namespace

void AddInfoCommand(CLI::App& app) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* command = app.add_subcommand(
      "info", "Print a robot's joint table, mass and height, and what the loader defaulted");
  command->add_option("ROBOT", args->urdf, "URDF file (default: the built-in humanoid58)")
      ->default_str(DefaultRobotPath());
  args->urdf = DefaultRobotPath();
  args->robot.Add(command);
  command->callback(
      [args] { SetSelected([args] { return ReportErrors([args] { return RunInfo(*args); }); }); });
}

}  // namespace rehearse::apps
