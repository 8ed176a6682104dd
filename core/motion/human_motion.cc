#include "core/motion/human_motion.h"

namespace rehearse::core {

int HumanSkeleton::Find(const std::string& name) const {
  for (size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<int>(i);
  }
  return -1;
}

Eigen::Matrix3d YUpToRobotFrame() {
  Eigen::Matrix3d R;
  // Rows: robot x = source z, robot y = source x, robot z = source y.
  R << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  return R;
}

}  // namespace rehearse::core
