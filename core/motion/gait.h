#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace rehearse::core {

/// What the legs do over a stretch of motion.
enum class GaitMode { kStanding, kWalking, kTurning };

/// "standing", "walking" or "turning".
std::string_view GaitModeName(GaitMode mode);

/// A stretch of frames [first_frame, last_frame] in one gait mode, with its mean root speed
/// over the floor and mean yaw rate.
struct GaitSegment {
  GaitMode mode = GaitMode::kStanding;
  int first_frame = 0;
  int last_frame = 0;
  double mean_speed_m_s = 0.0;
  double mean_yaw_rate_rad_s = 0.0;
  /// Steps of the gait cycle that land in it (set by Retarget; 0 when standing).
  int steps = 0;
};

/// Thresholds of ClassifyGait (documented in README.md).
struct GaitThresholds {
  /// Root speed over the floor above which a frame is walking (m/s).
  double walk_speed_m_s = 0.15;
  /// |yaw rate| above which a frame is turning (rad/s); turning wins over walking.
  double turn_rate_rad_s = 0.35;
  /// Speeds and yaw rates are averaged over this window before thresholding (s).
  double smoothing_s = 0.25;
  /// Stretches shorter than this join the stretch before them (the first joins the next) (s).
  double min_segment_s = 0.5;
};

/// Splits a root trajectory into standing, walking and turning stretches. `root_xy` holds the
/// root's floor position per frame (m), `yaw_rad` its heading (any branch; unwrapped here),
/// `fps` the frame rate. Throws std::invalid_argument when the sizes differ, there are no
/// frames or fps is not positive.
std::vector<GaitSegment> ClassifyGait(const std::vector<Eigen::Vector2d>& root_xy,
                                      const std::vector<double>& yaw_rad, double fps,
                                      const GaitThresholds& thresholds = {});

}  // namespace rehearse::core
