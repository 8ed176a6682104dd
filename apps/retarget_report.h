#pragma once

// The retargeting figures as `rehearse retarget` prints them and as both `retarget` and
// `validate` write them into their JSON reports.

#include <string>

#include <nlohmann/json.hpp>

#include "core/motion/retarget.h"

namespace rehearse::apps {

/// Prints marker errors (IK alone and the output), the orientation error of each orientation key
/// (mean and max in degrees, when the input has rotations), the genetic search's improvement
/// per stage and what the joint-speed pass did, to stdout.
void PrintRetargetFigures(const core::RetargetResult& result);

/// The figures as JSON: segments, errors (m), orientation_errors [{link, key_point, weight,
/// mean_deg, max_deg}] (empty without input rotations), ga {enabled, seed, stages [{name,
/// mean_f_before, mean_f_after}], frames_searched, mean_rounds, evaluations}, speed_limit,
/// acceleration_limit, notes,
/// output_frames. Per-frame errors are left to the caller.
nlohmann::json RetargetFiguresJson(const core::RetargetResult& result);

/// One short line for a table: "err 1.2/8.0 cm, GA f 0.012->0.010, 3 segs".
std::string RetargetSummary(const core::RetargetResult& result);

}  // namespace rehearse::apps
