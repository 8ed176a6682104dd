#pragma once

#include <string>

#include "core/motion/human_motion.h"

namespace rehearse::core {

/// The HumanML3D skeleton: 22 joints in the dataset's order (0 pelvis ... 21 right_wrist) with
/// parents from its kinematic chains.
HumanSkeleton HumanMl3dSkeleton();

/// Options for ReadHumanMl3dNpy.
struct NpyReadOptions {
  /// Frame rate of the file (HumanML3D: 20 fps).
  double fps = 20.0;
  /// For a (B, 22, 3, T) batch as MDM writes it: which sample to take (0-based).
  int sample = 0;
};

/// Reads HumanML3D joint positions from a NumPy `.npy` file (format versions 1, 2 and 3;
/// little-endian float32 or float64; C order): shape (T, 22, 3), or (B, 22, 3, T) for a batch.
/// Positions are y-up, facing +z, in metres; they come back in the robot frame.
///
/// Throws std::runtime_error naming the file and what was wrong: not an .npy file, an
/// unsupported version, dtype or memory order, a pickled object array, a wrong shape, a sample
/// outside the batch, a truncated data block, NaN/Inf (with frame and joint).
HumanMotion ReadHumanMl3dNpy(const std::string& path, const NpyReadOptions& options = {});

}  // namespace rehearse::core
