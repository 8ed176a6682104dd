// `rehearse face`: ARKit blendshapes + head angles → bionic_head25 servo trajectory.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "apps/commands.h"
#include "apps/robot_options.h"
#include "core/common/atomic_file.h"
#include "core/face/blendshape_track.h"
#include "core/face/face_metrics.h"
#include "core/face/face_solver.h"
#include "core/face/motion_templates.h"
#include "core/face/servo_map.h"
#include "core/face/servo_spec.h"
#include "core/safety/safety_config.h"

namespace rehearse::apps {
namespace {

struct FaceArgs {
  std::string input;
  std::string output;
  std::string report;
  std::string reconstructed;
  std::string order = "apple";
  std::string robot = std::string(REHEARSE_ASSET_DIR) + "/robots/bionic_head25/bionic_head25.urdf";
  RobotFlags robot_flags;
  std::string servos;
  std::string templates;
  double timecode_fps = 60.0;
  double tolerance = 0.02;
  double smoothness = 0.1;
  double symmetry = 1.0;
  bool no_rate_limits = false;
};

std::string Beside(const std::string& urdf, const char* name) {
  return (std::filesystem::path(urdf).parent_path() / name).string();
}

nlohmann::json ErrorsJson(const core::FaceErrors& e) {
  return {{"lse", e.lse},
          {"ese", e.ese},
          {"blink", e.blink},
          {"worst_input", e.worst_input},
          {"worst_mean_abs", e.worst_mean_abs}};
}

int RunFace(const FaceArgs& args) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  core::BlendshapeReadOptions read;
  try {
    read.order = core::ParseBlendshapeOrder(args.order);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string("--order: ") + e.what());
  }
  read.timecode_fps = args.timecode_fps;
  read.tolerance = args.tolerance;
  const core::LoadedRobot loaded = args.robot_flags.Load(args.robot);
  const core::RobotModel& model = *loaded.model;
  const std::string servos_path =
      args.servos.empty() ? Beside(args.robot, "servos.yaml") : args.servos;
  const std::string templates_path =
      args.templates.empty() ? Beside(args.robot, "templates.yaml") : args.templates;
  const core::ServoSpec spec = core::LoadServoSpec(servos_path, &model);
  const core::MotionTemplates templates = core::LoadMotionTemplates(templates_path, spec);
  const core::BlendshapeTrack track = core::ReadBlendshapes(args.input, read);
  const auto loaded_at = Clock::now();
  const core::ServoMap map = core::FitServoMap(spec, templates);
  const auto fitted_at = Clock::now();

  core::FaceSolverOptions options;
  options.smoothness = args.smoothness;
  options.symmetry = args.symmetry;
  if (!args.no_rate_limits) core::SetServoRateLimits(spec, model, core::SafetyConfig{}, &options);
  const core::FaceMapResult result = core::MapFaceTrack(map, track, options);
  const auto solved_at = Clock::now();
  const core::FaceErrors errors = core::CompareFaceTracks(track, result.reconstructed);
  const double solve_s = std::chrono::duration<double>(solved_at - fitted_at).count();
  const double duration = track.times_s.back() - track.times_s.front();

  std::printf("input   %s: %d frames, %.2f s\n", args.input.c_str(), track.num_frames(), duration);
  if (!track.missing.empty()) {
    std::printf("        %zu input(s) not in the file, held at 0:", track.missing.size());
    for (size_t i = 0; i < track.missing.size() && i < 8; ++i) {
      std::printf(" %s", track.missing[i].c_str());
    }
    std::printf("%s\n", track.missing.size() > 8 ? " ..." : "");
  }
  std::printf(
      "map     %s: %d servos, W %dx%d >= 0 fitted with Ceres to %d pose rows (rms %.2g, "
      "%d iterations, %.3f s)\n",
      model.name().c_str(), spec.size(), static_cast<int>(map.weights.rows()),
      static_cast<int>(map.weights.cols()), map.fit.residuals, map.fit.rms, map.fit.iterations,
      std::chrono::duration<double>(fitted_at - loaded_at).count());
  std::printf("solve   %d frames in %.4f s (%.0f frames/s), rate limits %s\n\n", track.num_frames(),
              solve_s, solve_s > 0 ? track.num_frames() / solve_s : 0.0,
              args.no_rate_limits ? "off" : "URDF velocity, gate acceleration");

  std::printf("%3s %-34s %10s %10s %10s %10s %6s %5s\n", "id", "servo", "lower", "upper", "min",
              "max", "use", "sat");
  for (int j = 0; j < spec.size(); ++j) {
    const core::Servo& servo = spec.servos[static_cast<size_t>(j)];
    const core::ServoUsage& usage = result.usage[static_cast<size_t>(j)];
    std::printf("%3d %-34s %10.4f %10.4f %10.4f %10.4f %5.0f%% %5d\n", servo.id,
                servo.joint.c_str(), servo.lower, servo.upper, usage.min, usage.max,
                100.0 * usage.range_fraction, usage.saturated_frames);
  }
  std::printf("\nsaturation events: %zu\n", result.events.size());
  constexpr size_t kShownEvents = 20;
  for (size_t e = 0; e < result.events.size() && e < kShownEvents; ++e) {
    const core::SaturationEvent& ev = result.events[e];
    std::printf(
        "  %-34s %-12s frames %d-%d, worst at %.3f s: asked %.4f, reached %.4f "
        "(short by %.4f)\n",
        ev.joint.c_str(), std::string(core::ServoBoundName(ev.bound)).c_str(), ev.first_frame,
        ev.last_frame, ev.worst_time_s, ev.requested, ev.reached, ev.shortfall);
  }
  if (result.events.size() > kShownEvents) {
    std::printf("  ... %zu more (see --report)\n", result.events.size() - kShownEvents);
  }
  std::printf(
      "\nround trip (blendshapes the servos show vs the input): LSE %.5f, ESE %.5f, "
      "blink %.5f; worst %s (mean |error| %.4f)\n",
      errors.lse, errors.ese, errors.blink, errors.worst_input.c_str(), errors.worst_mean_abs);

  if (!args.output.empty()) {
    if (std::filesystem::path(args.output).extension() == ".json") {
      core::WriteTrajectoryJson(result.servos, args.output);
    } else {
      core::WriteTrajectoryCsv(result.servos, args.output);
    }
    std::printf("servo trajectory written to %s\n", args.output.c_str());
  }
  if (!args.reconstructed.empty()) {
    core::WriteLiveLinkFaceCsv(result.reconstructed, args.reconstructed, args.timecode_fps);
    std::printf("the face the servos show written to %s (Live Link Face CSV)\n",
                args.reconstructed.c_str());
  }
  if (!args.report.empty()) {
    nlohmann::json report;
    report["input"] = {{"path", args.input},
                       {"frames", track.num_frames()},
                       {"duration_s", duration},
                       {"missing", track.missing}};
    report["robot"] = {{"name", model.name()}, {"path", args.robot}};
    report["servo_spec"] = servos_path;
    report["templates"] = templates_path;
    report["fit"] = {{"rows", map.weights.rows()},     {"cols", map.weights.cols()},
                     {"pose_rows", map.fit.residuals}, {"rms", map.fit.rms},
                     {"max_abs", map.fit.max_abs},     {"iterations", map.fit.iterations}};
    nlohmann::json servos = nlohmann::json::array();
    for (int j = 0; j < spec.size(); ++j) {
      const core::Servo& servo = spec.servos[static_cast<size_t>(j)];
      const core::ServoUsage& usage = result.usage[static_cast<size_t>(j)];
      servos.push_back({{"id", servo.id},
                        {"joint", servo.joint},
                        {"lower", servo.lower},
                        {"upper", servo.upper},
                        {"neutral", servo.neutral},
                        {"min", usage.min},
                        {"max", usage.max},
                        {"range_fraction", usage.range_fraction},
                        {"saturated_frames", usage.saturated_frames},
                        {"pwm_us_min", std::min(core::PulseWidthUs(servo, usage.min),
                                                core::PulseWidthUs(servo, usage.max))},
                        {"pwm_us_max", std::max(core::PulseWidthUs(servo, usage.min),
                                                core::PulseWidthUs(servo, usage.max))}});
    }
    report["servos"] = std::move(servos);
    nlohmann::json events = nlohmann::json::array();
    for (const core::SaturationEvent& ev : result.events) {
      events.push_back({{"servo", ev.servo},
                        {"joint", ev.joint},
                        {"bound", std::string(core::ServoBoundName(ev.bound))},
                        {"first_frame", ev.first_frame},
                        {"last_frame", ev.last_frame},
                        {"worst_frame", ev.worst_frame},
                        {"worst_time_s", ev.worst_time_s},
                        {"requested", ev.requested},
                        {"reached", ev.reached},
                        {"shortfall", ev.shortfall}});
    }
    report["saturation_events"] = std::move(events);
    report["round_trip"] = ErrorsJson(errors);
    report["timings"] = {{"load_s", std::chrono::duration<double>(loaded_at - start).count()},
                         {"fit_s", std::chrono::duration<double>(fitted_at - loaded_at).count()},
                         {"solve_s", solve_s}};
    core::WriteFileAtomically(args.report, report.dump(2) + "\n");
    std::printf("report written to %s\n", args.report.c_str());
  }
  return 0;
}

}  // namespace

void AddFaceCommand(CLI::App& app) {
  auto args = std::make_shared<FaceArgs>();
  CLI::App* command = app.add_subcommand(
      "face",
      "Map ARKit blendshapes and head angles (Live Link Face CSV, plain CSV, JSON) onto the "
      "bionic head's servos: a bounded per-frame solve with smoothness and left/right symmetry; "
      "prints range use, saturation events and the round-trip error. Exit code 0: mapped; 2: "
      "bad input or usage.");
  command->add_option("INPUT", args->input, "Blendshape performance: .csv or .json")->required();
  command->add_option("-o,--output", args->output,
                      "Servo joint trajectory to write (.csv, or .json) for rehearse validate");
  command->add_option("--report", args->report, "JSON report (usage, events, errors, timings)");
  command->add_option("--reconstructed", args->reconstructed,
                      "Write the face the servos show as a Live Link Face CSV");
  command
      ->add_option("--order", args->order,
                   "Positional order of unnamed JSON weight rows: apple, emotalk or mediapipe "
                   "(named columns always map by name)")
      ->default_str(args->order);
  command->add_option("--robot", args->robot, "Head URDF")->default_str(args->robot);
  args->robot_flags.Add(command);
  command->add_option("--servos", args->servos,
                      "Servo spec YAML (default: servos.yaml beside "
                      "the URDF)");
  command->add_option("--templates", args->templates,
                      "Motion templates YAML (default: templates.yaml beside the URDF)");
  command
      ->add_option("--timecode-fps", args->timecode_fps,
                   "Frame rate of Live Link Face timecodes HH:MM:SS:FF.mmm")
      ->default_str("60")
      ->check(CLI::PositiveNumber);
  command
      ->add_option("--tolerance", args->tolerance,
                   "Coefficients this far outside [0, 1] are clamped, further refused")
      ->default_str("0.02")
      ->check(CLI::NonNegativeNumber);
  command->add_option("--smoothness", args->smoothness, "Weight of the previous-frame term")
      ->default_str("0.1")
      ->check(CLI::NonNegativeNumber);
  command->add_option("--symmetry", args->symmetry, "Weight of the left/right symmetry term")
      ->default_str("1")
      ->check(CLI::NonNegativeNumber);
  command->add_flag("--no-rate-limits", args->no_rate_limits,
                    "Do not bound servo speed and acceleration (range bounds only)");
  command->callback(
      [args] { SetSelected([args] { return ReportErrors([args] { return RunFace(*args); }); }); });
}

}  // namespace rehearse::apps
