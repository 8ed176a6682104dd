#pragma once

#include <string>

#include "core/motion/human_motion.h"

namespace rehearse::core {

/// Options for ReadBvh.
struct BvhReadOptions {
  /// Metres per file unit. 0: detect from the rest skeleton's height (see ReadBvh).
  double scale = 0.0;
};

/// What ReadBvh decided about the file.
struct BvhReadReport {
  /// Metres per file unit used, and how it was chosen ("metres", "centimetres", "inches",
  /// "CMU units (1/0.45 inch)", or "--bvh-scale").
  double scale = 1.0;
  std::string unit;
  /// Height of the rest skeleton in file units (vertical extent of its joints and end sites).
  double rest_height = 0.0;
};

/// Reads a BVH file: any hierarchy, any order of position and rotation channels (degrees),
/// the frame time from the file. Evaluates every frame to world joint positions and rotations
/// and converts them to the robot frame (BVH is y-up and, by convention, faces +z). End sites
/// become joints named "<parent>_end".
///
/// Units: with options.scale 0, the rest skeleton's height H decides: the first of metres,
/// centimetres, inches and CMU units (1/0.45 inch, as CMU's ASF files use) that makes H a human
/// height (1.2–2.3 m); failing all, the file is refused and --bvh-scale must say.
///
/// Throws std::runtime_error "FILE:LINE: ..." on: a missing HIERARCHY or MOTION block, unknown
/// keywords or channel names, a bad channel count, a non-positive frame time, a row with the
/// wrong number of values, text or NaN/Inf values, fewer or more frame rows than `Frames:`.
HumanMotion ReadBvh(const std::string& path, const BvhReadOptions& options = {},
                    BvhReadReport* report = nullptr);

}  // namespace rehearse::core
