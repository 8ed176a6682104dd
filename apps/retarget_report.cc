#include "apps/retarget_report.h"

#include <cstdio>

namespace rehearse::apps {
namespace {

// Mean over stages of the last stage's f: the fitness the search ends with.
double FinalF(const std::vector<double>& per_stage) {
  return per_stage.empty() ? 0.0 : per_stage.back();
}

}  // namespace

std::optional<std::pair<int, int>> RobotFramesOf(const core::RetargetResult& result,
                                                 size_t segment) {
  const core::PathRetiming& timing = result.retiming;
  if (timing.segments.empty()) {
    // Not re-timed (or a standing motion without the gait): the input's own frames.
    return std::make_pair(result.segments[segment].first_frame,
                          result.segments[segment].last_frame);
  }
  std::optional<std::pair<int, int>> frames;
  for (size_t k = 0; k < timing.segments.size(); ++k) {
    if (timing.source_segment[k] != static_cast<int>(segment)) continue;
    if (!frames) frames = std::make_pair(timing.segments[k].first_frame, 0);
    frames->second = timing.segments[k].last_frame;
  }
  return frames;
}

void PrintRetargetFigures(const core::RetargetResult& result) {
  std::printf("\nkey-point error: mean %.2f cm, max %.2f cm", 100 * result.mean_error_m,
              100 * result.max_error_m);
  if (result.ga.enabled) {
    std::printf(" (IK alone: mean %.2f cm, max %.2f cm)", 100 * result.ik_mean_error_m,
                100 * result.ik_max_error_m);
  }
  std::printf("\n");
  for (const core::OrientationError& error : result.orientation_errors) {
    std::printf("orientation error %s (%s, weight %.2f): mean %.1f deg, max %.1f deg\n",
                error.link.c_str(), error.key_point.c_str(), error.weight, error.mean_deg,
                error.max_deg);
  }
  if (!result.ga.enabled) {
    std::printf("genetic search: off\n");
  } else {
    std::printf(
        "genetic search (seed %llu): searched %d frame(s), %.2f round(s)/frame, %lld "
        "evaluations\n",
        static_cast<unsigned long long>(result.ga.seed), result.ga.frames_searched,
        result.ga.mean_rounds, result.ga.evaluations);
    for (size_t s = 0; s < result.ga.stages.size(); ++s) {
      const double before = result.ga.mean_f_before[s];
      const double after = result.ga.mean_f_after[s];
      std::printf("  GA_%-8s mean f %.5f -> %.5f (%.1f%% lower)\n", result.ga.stages[s].c_str(),
                  before, after, before > 0.0 ? 100.0 * (before - after) / before : 0.0);
    }
  }
  if (result.speed_limit.frames_limited == 0) {
    std::printf("joint-speed pass: nothing to limit (worst step %.2fx the allowed speed)\n",
                result.speed_limit.worst_ratio);
  }
  if (result.motion_limit_run && result.motion_limit.joints.empty()) {
    std::printf(
        "acceleration pass: nothing to change (worst acceleration %.2fx, speed %.2fx the limit)\n",
        result.motion_limit.worst_acceleration_ratio_before,
        result.motion_limit.worst_speed_ratio_before);
  }
}

nlohmann::json RetargetFiguresJson(const core::RetargetResult& result) {
  nlohmann::json segments = nlohmann::json::array();
  for (size_t k = 0; k < result.segments.size(); ++k) {
    const core::GaitSegment& s = result.segments[k];
    const std::optional<std::pair<int, int>> robot = RobotFramesOf(result, k);
    segments.push_back({{"mode", core::GaitModeName(s.mode)},
                        {"first_frame", s.first_frame},
                        {"last_frame", s.last_frame},
                        {"robot_first_frame", robot ? nlohmann::json(robot->first) : nullptr},
                        {"robot_last_frame", robot ? nlohmann::json(robot->second) : nullptr},
                        {"mean_speed_m_s", s.mean_speed_m_s},
                        {"mean_yaw_rate_rad_s", s.mean_yaw_rate_rad_s},
                        {"steps", s.steps}});
  }
  nlohmann::json stages = nlohmann::json::array();
  for (size_t s = 0; s < result.ga.stages.size(); ++s) {
    stages.push_back({{"name", result.ga.stages[s]},
                      {"mean_f_before", result.ga.mean_f_before[s]},
                      {"mean_f_after", result.ga.mean_f_after[s]}});
  }
  nlohmann::json orientation_errors = nlohmann::json::array();
  for (const core::OrientationError& error : result.orientation_errors) {
    orientation_errors.push_back({{"link", error.link},
                                  {"key_point", error.key_point},
                                  {"weight", error.weight},
                                  {"mean_deg", error.mean_deg},
                                  {"max_deg", error.max_deg}});
  }
  return {
      {"segments", std::move(segments)},
      {"orientation_errors", std::move(orientation_errors)},
      {"output_frames", result.trajectory.num_frames()},
      {"mean_error_m", result.mean_error_m},
      {"max_error_m", result.max_error_m},
      {"ik_mean_error_m", result.ik_mean_error_m},
      {"ik_max_error_m", result.ik_max_error_m},
      {"ga",
       {{"enabled", result.ga.enabled},
        {"seed", result.ga.seed},
        {"stages", std::move(stages)},
        {"frames_searched", result.ga.frames_searched},
        {"mean_rounds", result.ga.mean_rounds},
        {"evaluations", result.ga.evaluations}}},
      {"path_retiming",
       {{"retimed", result.retiming.retimed},
        {"worst_demand", result.retiming.worst_demand},
        {"max_lag_s", result.retiming.max_lag_s},
        {"max_lag_m", result.retiming.max_lag_m},
        {"end_lag_s", result.retiming.end_lag_s},
        {"end_short_m", result.retiming.end_short_m}}},
      {"speed_limit",
       {{"frames_limited", result.speed_limit.frames_limited},
        {"values_limited", result.speed_limit.values_limited},
        {"worst_ratio", result.speed_limit.worst_ratio},
        {"joints", result.speed_limit.joints}}},
      {"acceleration_limit",
       {{"run", result.motion_limit_run},
        {"joints", result.motion_limit.joints},
        {"frames_changed", result.motion_limit.frames_changed},
        {"max_change", result.motion_limit.max_change},
        {"worst_acceleration_ratio_before", result.motion_limit.worst_acceleration_ratio_before},
        {"worst_acceleration_ratio_after", result.motion_limit.worst_acceleration_ratio_after},
        {"worst_speed_ratio_before", result.motion_limit.worst_speed_ratio_before},
        {"worst_speed_ratio_after", result.motion_limit.worst_speed_ratio_after},
        {"columns_shrunk", result.motion_limit.columns_shrunk}}},
      {"notes", result.notes}};
}

std::string RetargetSummary(const core::RetargetResult& result) {
  char text[160];
  const int length =
      std::snprintf(text, sizeof(text), "err %.1f/%.1f cm, %zu seg", 100 * result.mean_error_m,
                    100 * result.max_error_m, result.segments.size());
  std::string line(text, static_cast<size_t>(length));
  if (result.ga.enabled && !result.ga.stages.empty()) {
    std::snprintf(text, sizeof(text), ", GA f %.4f->%.4f", result.ga.mean_f_before.front(),
                  FinalF(result.ga.mean_f_after));
    line += text;
  }
  if (result.speed_limit.frames_limited > 0) {
    line += ", speed-limited " + std::to_string(result.speed_limit.frames_limited) + " fr";
  }
  if (!result.motion_limit.joints.empty()) {
    line += ", accel-limited " + std::to_string(result.motion_limit.frames_changed) + " fr";
  }
  return line;
}

}  // namespace rehearse::apps
