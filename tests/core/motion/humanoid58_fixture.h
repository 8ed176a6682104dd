#pragma once

// humanoid58 and its retargeting config, loaded once per test binary.

#include <string>

#include "core/motion/shape_adaptation.h"
#include "core/robot/urdf_loader.h"

namespace rehearse::core::testing {

inline const std::string kHumanoid58Dir = std::string(REHEARSE_ASSET_DIR) + "/robots/humanoid58";

inline const RobotModel& Humanoid58() {
  static const auto loaded = LoadRobotModel(kHumanoid58Dir + "/humanoid58.urdf");
  return *loaded.model;
}

inline const RetargetConfig& Humanoid58RetargetConfig() {
  static const RetargetConfig config =
      LoadRetargetConfig(kHumanoid58Dir + "/retarget.yaml", Humanoid58());
  return config;
}

}  // namespace rehearse::core::testing
