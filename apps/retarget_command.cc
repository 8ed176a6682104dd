// `rehearse retarget`: human motion (.npy, .bvh) → robot joint trajectory.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "apps/commands.h"
#include "apps/retarget_report.h"
#include "apps/robot_options.h"
#include "core/common/atomic_file.h"
#include "core/motion/retarget.h"

namespace rehearse::apps {
namespace {

struct RetargetArgs {
  std::string input;
  std::string output;
  std::string report;
  std::string robot = DefaultRobotPath();
  RobotFlags robot_flags;
  std::string retarget_config;
  std::string joint_map;
  double fps = 0.0;
  double npy_fps = 20.0;
  int sample = 0;
  double bvh_scale = 0.0;
  bool no_ga = false;
  double speed_limit = 0.95;
  std::optional<uint64_t> seed;
};

int RunRetarget(const RetargetArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  const core::LoadedRobot loaded = args.robot_flags.Load(args.robot);
  const core::RobotModel& model = *loaded.model;
  const std::string config_path =
      args.retarget_config.empty()
          ? (std::filesystem::path(args.robot).parent_path() / "retarget.yaml").string()
          : args.retarget_config;
  core::RetargetConfig config = core::LoadRetargetConfig(config_path, model);
  if (args.no_ga) config.ga.enabled = false;
  if (args.seed) config.seed = *args.seed;
  const core::HumanMotion motion =
      core::ReadHumanMotion(args.input, args.npy_fps, args.sample, args.bvh_scale);
  const core::JointMap map = args.joint_map.empty() ? core::DetectJointMap(motion.skeleton)
                                                    : core::LoadJointMap(args.joint_map);
  core::RetargetOptions options;
  options.fps = args.fps;
  options.speed_limit_fraction = args.speed_limit;
  const core::RetargetResult result = core::Retarget(motion, model, config, map, options);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  core::WriteTrajectoryCsv(result.trajectory, args.output);
  std::printf("%s: %d frames at %.1f fps, joint map '%s' -> %s (%d frames)\n", args.input.c_str(),
              motion.num_frames(), motion.fps, map.name.c_str(), args.output.c_str(),
              result.trajectory.num_frames());
  std::printf("\n%-10s %8s %8s %10s %14s %6s\n", "gait", "from s", "to s", "speed m/s",
              "yaw rate rad/s", "steps");
  for (const core::GaitSegment& s : result.segments) {
    std::printf("%-10s %8.2f %8.2f %10.2f %14.2f %6d\n",
                std::string(core::GaitModeName(s.mode)).c_str(), s.first_frame / motion.fps,
                s.last_frame / motion.fps, s.mean_speed_m_s, s.mean_yaw_rate_rad_s, s.steps);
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
  command->add_option("--retarget-config", args->retarget_config,
                      "Retargeting YAML (default: retarget.yaml beside the URDF)");
  command->add_option("--joint-map", args->joint_map,
                      "YAML map from key points to skeleton joints (default: the built-in "
                      "humanml3d or cmu map that fits)");
  command->add_option("--fps", args->fps, "Output frame rate (default: the input's)")
      ->check(CLI::NonNegativeNumber);
  command->add_option("--npy-fps", args->npy_fps, "Frame rate of an .npy input")
      ->default_val(20.0)
      ->check(CLI::PositiveNumber);
  command->add_option("--sample", args->sample, "Sample of a (B, 22, 3, T) batch")
      ->default_val(0)
      ->check(CLI::NonNegativeNumber);
  command
      ->add_option("--bvh-scale", args->bvh_scale,
                   "Metres per BVH unit (default: detected from the skeleton's height)")
      ->check(CLI::NonNegativeNumber);
  command->add_flag("--no-ga", args->no_ga,
                    "Skip the genetic local search after the IK (retarget.yaml 'ga:')");
  command
      ->add_option("--speed-limit", args->speed_limit,
                   "Final joint-speed pass: keep every joint within this fraction of its URDF "
                   "velocity limit (0: off)")
      ->default_val(0.95)
      ->check(CLI::Range(0.0, 1.0));
  command->add_option("--seed", args->seed,
                      "Seed of the genetic local search (default: retarget.yaml 'seed:')");
  command->callback([args] {
    SetSelected([args] { return ReportErrors([args] { return RunRetarget(*args); }); });
  });
}

}  // namespace rehearse::apps
