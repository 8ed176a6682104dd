#pragma once

// The retargeting figures as `rehearse retarget` prints them and as both `retarget` and
// `validate` write them into their JSON reports.

#include <optional>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "core/motion/retarget.h"

namespace rehearse::apps {

/// The robot's first and last frame in input segment `segment`: later than the input's where
/// the base path was re-timed; none when the robot never got to it.
std::optional<std::pair<int, int>> RobotFramesOf(const core::RetargetResult& result,
                                                 size_t segment);

/// Prints marker errors (IK alone and the output), the orientation error of each orientation key
/// (mean and max in degrees, when the input has rotations), the genetic search's improvement
/// per stage and what the joint-speed pass did, to stdout.
void PrintRetargetFigures(const core::RetargetResult& result);

/// The figures as JSON: segments (input frames, the robot's frames, speed, yaw rate, steps),
/// errors (m), orientation_errors [{link, key_point, weight, mean_deg, max_deg}] (empty without
/// input rotations), ga {enabled, seed, stages [{name, mean_f_before, mean_f_after}],
/// frames_searched, mean_rounds, evaluations}, speed_limit, acceleration_limit, path_retiming,
/// notes, output_frames. Per-frame errors are left to the caller.
nlohmann::json RetargetFiguresJson(const core::RetargetResult& result);

/// One short line for a table: "err 1.2/8.0 cm, GA f 0.012->0.010, 3 segs".
std::string RetargetSummary(const core::RetargetResult& result);

}  // namespace rehearse::apps
