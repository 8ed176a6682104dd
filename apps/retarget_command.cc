// `rehearse retarget`: human motion (.npy, .bvh) → robot joint trajectory.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "apps/commands.h"
#include "apps/retarget_options.h"
#include "apps/retarget_report.h"
#include "apps/robot_options.h"
#include "core/common/atomic_file.h"
#include "core/motion/retarget.h"
#include "core/safety/safety_config.h"

namespace rehearse::apps {
namespace {

struct RetargetArgs {
  std::string input;
  std::string output;
  std::string report;
  std::string robot = DefaultRobotPath();
  RobotFlags robot_flags;
  std::string safety_config;
  RetargetFlags retarget;
};

int RunRetarget(const RetargetArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  const core::LoadedRobot loaded = args.robot_flags.Load(args.robot);
  const core::RobotModel& model = *loaded.model;
  const core::RetargetConfig config = args.retarget.LoadConfig(args.robot, model);
  const core::HumanMotion motion = args.retarget.ReadMotion(args.input);
  const core::JointMap map = args.retarget.Map(motion);
  core::SafetyConfig safety;
  if (!args.safety_config.empty()) safety = core::LoadSafetyConfig(args.safety_config);
  const core::RetargetOptions options = args.retarget.Options(model, safety);
  const core::RetargetResult result = core::Retarget(motion, model, config, map, options);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  core::WriteTrajectoryCsv(result.trajectory, args.output);
  std::printf("%s: %d frames at %.1f fps, joint map '%s' -> %s (%d frames)\n", args.input.c_str(),
              motion.num_frames(), motion.fps, map.name.c_str(), args.output.c_str(),
              result.trajectory.num_frames());
  std::printf("\n%-10s %8s %8s %10s %14s %6s %15s\n", "gait", "from s", "to s", "speed m/s",
              "yaw rate rad/s", "steps", "robot from-to s");
  for (size_t k = 0; k < result.segments.size(); ++k) {
    const core::GaitSegment& s = result.segments[k];
    const std::optional<std::pair<int, int>> robot = RobotFramesOf(result, k);
    char robot_text[40] = "not reached";
    if (robot) {
      std::snprintf(robot_text, sizeof(robot_text), "%.2f-%.2f", robot->first / motion.fps,
                    robot->second / motion.fps);
    }
    std::printf("%-10s %8.2f %8.2f %10.2f %14.2f %6d %15s\n",
                std::string(core::GaitModeName(s.mode)).c_str(), s.first_frame / motion.fps,
                s.last_frame / motion.fps, s.mean_speed_m_s, s.mean_yaw_rate_rad_s, s.steps,
                robot_text);
  }
  PrintRetargetFigures(result);
  for (const std::string& note : result.notes) std::printf("note: %s\n", note.c_str());
  std::printf("took %.2f s (%.0f frames/s)\n", seconds, motion.num_frames() / seconds);

  if (!args.report.empty()) {
    nlohmann::json report = RetargetFiguresJson(result);
    report["input"] = args.input;
    report["output"] = args.output;
    report["robot"] = model.name();
    report["joint_map"] = map.name;
    report["input_frames"] = motion.num_frames();
    report["input_fps"] = motion.fps;
    report["frame_error_m"] = result.frame_error_m;
    report["seconds"] = seconds;
    core::WriteFileAtomically(args.report, report.dump(2) + "\n");
  }
  return 0;
}

}  // namespace

void AddRetargetCommand(CLI::App& app) {
  auto args = std::make_shared<RetargetArgs>();
  CLI::App* command = app.add_subcommand(
      "retarget",
      "Turn human motion (HumanML3D .npy or BVH) into a joint trajectory for the robot: gait "
      "classification, shape adaptation and per-frame upper-body IK under joint limits");
  command->add_option("INPUT", args->input, "Human motion: .npy (HumanML3D) or .bvh")->required();
  command->add_option("-o,--output", args->output, "Joint trajectory CSV to write")->required();
  command->add_option("--report", args->report, "JSON report (segments, errors, timings)");
  command->add_option("--robot", args->robot, "Robot URDF")->default_str(args->robot);
  args->robot_flags.Add(command);
  args->retarget.Add(command);
  command->add_option("--config", args->safety_config,
                      "Safety parameters YAML whose joint_acceleration limits the output keeps "
                      "(default: the gate's defaults, assets/config/safety.yaml)");
  command->callback([args] {
    SetSelected([args] { return ReportErrors([args] { return RunRetarget(*args); }); });
  });
}

}  // namespace rehearse::apps
