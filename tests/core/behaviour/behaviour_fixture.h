#pragma once

#include <memory>
#include <string>

#include "core/robot/robot_model.h"
#include "core/robot/urdf_loader.h"

namespace rehearse::core {

/// The built-in humanoid, loaded once for all behaviour tests.
inline const RobotModel& Humanoid58() {
  static const std::shared_ptr<const RobotModel> model =
      LoadRobotModel(std::string(REHEARSE_ASSET_DIR) + "/robots/humanoid58/humanoid58.urdf").model;
  return *model;
}

/// A file in this folder's testdata.
inline std::string TestData(const std::string& name) {
  return std::string(REHEARSE_TESTDATA_DIR) + "/" + name;
}

}  // namespace rehearse::core
