#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/robot/robot_model.h"

namespace rehearse::core {

/// Options for LoadRobotModel.
struct UrdfLoadOptions {
  /// `package://NAME/...` resolution: NAME → directory. Searched before the parent folders.
  std::map<std::string, std::string> packages;
  /// When a package is not in `packages`, look for a folder named NAME (or one holding a
  /// `package.xml` that names it) in the URDF's folder and each of its parents.
  bool search_parent_folders = true;
  /// Limits applied where the URDF writes 0 or nothing.
  LimitDefaults limit_defaults;
  /// Markers file (YAML). Empty: use `markers.yaml` beside the URDF when it exists.
  std::string markers_path;
};

/// What the loader did beyond copying the file: defaults it applied, files it resolved.
struct UrdfLoadReport {
  /// One line per defaulted limit, e.g. "L_index_proximal_joint: velocity 0 → default 5 rad/s".
  std::vector<std::string> defaulted;
  /// Other remarks (massless links, mimic joints, markers file used).
  std::vector<std::string> notes;
};

/// Loaded model plus the report of what the loader did.
struct LoadedRobot {
  std::shared_ptr<const RobotModel> model;
  UrdfLoadReport report;
};

/// Parses a URDF file with urdfdom, validates what urdfdom accepts but physics cannot use,
/// resolves mesh paths and builds an immutable RobotModel.
///
/// Refused (std::runtime_error, message "FILE: <element name='...'>: what, found value"):
/// unreadable or malformed XML; floating/planar joints; mass ≤ 0 on a link moved by a joint;
/// an inertia that is not positive definite or breaks the triangle inequality; a zero axis;
/// lower > upper; NaN/Inf anywhere; a mesh that cannot be resolved or does not exist; an
/// unknown package; a mimic joint naming a missing joint; a bad markers file.
LoadedRobot LoadRobotModel(const std::string& urdf_path, const UrdfLoadOptions& options = {});

/// Same, from a URDF held in memory. `source_name` names it in messages and is the folder
/// relative meshes resolve against (its parent directory).
LoadedRobot LoadRobotModelFromString(const std::string& urdf_xml, const std::string& source_name,
                                     const UrdfLoadOptions& options = {});

/// Parses "NAME=DIR" as given to `--package`; throws std::invalid_argument otherwise.
std::pair<std::string, std::string> ParsePackageMapping(const std::string& text);

}  // namespace rehearse::core
