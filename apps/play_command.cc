// `rehearse play`: the safety gate, then the motion through the governor to a backend.
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/backend_play.h"
#include "apps/commands.h"
#include "apps/retarget_options.h"
#include "apps/retarget_report.h"
#include "apps/robot_options.h"
#include "core/face/blendshape_track.h"
#include "core/face/blendshapes.h"
#include "core/face/face_solver.h"
#include "core/face/motion_templates.h"
#include "core/face/servo_map.h"
#include "core/face/servo_spec.h"
#include "core/motion/retarget.h"
#include "core/motion/shape_adaptation.h"
#include "core/safety/safety_config.h"
#include "core/trajectory/joint_trajectory.h"
#include "hardware/face_board/firmware/face_protocol.h"
#include "sim/checks.h"

namespace rehearse::apps {
namespace {

struct PlayArgs {
  std::string motion;
  std::string backend;
  std::string robot;
  RobotFlags robot_flags;
  std::string servos;
  std::string templates;
  double rate_hz = 0.0;
  bool realtime = false;
  bool dry_run = false;
  bool force = false;
  std::string config;
  RetargetFlags retarget;
  std::vector<std::string> checks;
  double margin_rad = 0.02;
  double watchdog_ms = 100.0;
  int board_watchdog_ms = FACE_DEFAULT_WATCHDOG_MS;
  double hold_s = 0.5;
  bool ignore_unknown_joints = false;
  bool no_progress = false;
};

std::string BionicHeadPath() {
  return std::string(REHEARSE_ASSET_DIR) + "/robots/bionic_head25/bionic_head25.urdf";
}

std::string Beside(const std::string& urdf, const char* name) {
  return (std::filesystem::path(urdf).parent_path() / name).string();
}

std::string Lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

// A blendshape CSV (Live Link Face or plain): its header names ARKit blendshapes. Anything
// else is read as a joint trajectory (whose reader names what it expected).
bool IsBlendshapeCsv(const std::string& path) {
  if (Lower(std::filesystem::path(path).extension().string()) != ".csv") return false;
  std::ifstream in(path);
  std::string header;
  if (!in || !std::getline(in, header)) return false;
  std::string cell;
  for (size_t start = 0; start <= header.size();) {
    size_t end = header.find(',', start);
    if (end == std::string::npos) end = header.size();
    cell = header.substr(start, end - start);
    while (!cell.empty() && std::isspace(static_cast<unsigned char>(cell.back()))) cell.pop_back();
    const std::string name = Lower(cell);
    if (name == "blendshapecount") return true;
    for (std::string_view arkit : core::kArkitNames) {
      if (name == Lower(std::string(arkit))) return true;
    }
    start = end + 1;
  }
  return false;
}

// True when every joint of the trajectory is a servo joint of the bionic head's spec.
bool NamesHeadServos(const core::JointTrajectory& trajectory) {
  const core::ServoSpec spec = core::LoadServoSpec(Beside(BionicHeadPath(), "servos.yaml"));
  if (trajectory.joint_names.empty()) return false;
  for (const std::string& joint : trajectory.joint_names) {
    if (spec.FindJoint(joint) < 0) return false;
  }
  return true;
}

// A blendshape track mapped to the head's servos through core/face, as `rehearse face` does.
core::JointTrajectory MapBlendshapes(const std::string& path, const core::RobotModel& model,
                                     const core::ServoSpec& spec, const std::string& templates) {
  const core::MotionTemplates motion_templates = core::LoadMotionTemplates(templates, spec);
  const core::BlendshapeTrack track = core::ReadBlendshapes(path);
  const core::ServoMap map = core::FitServoMap(spec, motion_templates);
  core::FaceSolverOptions options;
  core::SetServoRateLimits(spec, model, core::SafetyConfig{}, &options);
  const core::FaceMapResult result = core::MapFaceTrack(map, track, options);
  std::printf("face input %s: %d blendshape frames mapped to %d servos\n", path.c_str(),
              track.num_frames(), spec.size());
  return result.servos;
}

int RunPlay(const PlayArgs& args) {
  const BackendKind kind = ParseBackend(args.backend);
  const bool human = IsHumanMotionPath(args.motion);
  core::SafetyConfig config;
  if (!args.config.empty()) config = core::LoadSafetyConfig(args.config);

  // The input: a blendshape CSV (mapped to the head's servos first) or a joint trajectory. A
  // face input (blendshapes, or a trajectory of the head's servo joints) and the face-board
  // backends default to the bionic head.
  const bool blendshapes = !human && IsBlendshapeCsv(args.motion);
  std::optional<core::JointTrajectory> read_trajectory;
  if (!blendshapes && !human) read_trajectory = core::ReadTrajectory(args.motion);
  const auto spec_joints_only = [&](const core::JointTrajectory& t, const std::string& urdf) {
    return args.servos.empty() ? urdf == BionicHeadPath() && NamesHeadServos(t)
                               : !t.joint_names.empty();
  };
  std::string robot_path = args.robot;
  if (robot_path.empty()) {
    const bool face =
        blendshapes || IsFaceBoard(kind) || (read_trajectory && NamesHeadServos(*read_trajectory));
    robot_path = face ? BionicHeadPath() : DefaultRobotPath();
  }
  const core::LoadedRobot loaded = args.robot_flags.Load(robot_path);
  const core::RobotModel& model = *loaded.model;
  try {
    sim::ValidateSafetyConfig(config, model);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error((args.config.empty() ? "safety config" : args.config) + ": " +
                             e.what());
  }
  // Human motion is retargeted first, with the retargeting flags of `rehearse retarget`.
  if (human) {
    const core::RetargetConfig retarget = args.retarget.LoadConfig(robot_path, model);
    const core::HumanMotion motion = args.retarget.ReadMotion(args.motion);
    core::RetargetResult result = core::Retarget(motion, model, retarget, args.retarget.Map(motion),
                                                 args.retarget.Options(model, config));
    std::printf("%s: retargeted: %s\n", args.motion.c_str(), RetargetSummary(result).c_str());
    read_trajectory = std::move(result.trajectory);
  }
  // A face input on any backend, and every motion on a face board, plays within the servo
  // ranges of the spec.
  const bool uses_spec = blendshapes || IsFaceBoard(kind) ||
                         (read_trajectory && spec_joints_only(*read_trajectory, robot_path));
  std::optional<core::ServoSpec> spec;
  if (uses_spec) {
    spec = core::LoadServoSpec(
        args.servos.empty() ? Beside(robot_path, "servos.yaml") : args.servos, &model);
  }
  const core::JointTrajectory trajectory =
      blendshapes ? MapBlendshapes(args.motion, model, *spec,
                                   args.templates.empty() ? Beside(robot_path, "templates.yaml")
                                                          : args.templates)
                  : *read_trajectory;
  core::BindOptions bind;
  bind.ignore_unknown_joints = args.ignore_unknown_joints;
  const core::BoundTrajectory bound = core::BindTrajectory(trajectory, model, bind);

  // 1. The safety gate (a fixed-base robot: the joint and self-collision checks, as validate).
  std::printf("robot %s (%d DoF), motion %s: %d frames, %.2f s\n", model.name().c_str(),
              model.num_positions(), args.motion.c_str(), bound.num_frames(),
              trajectory.duration_s());
  std::fflush(stdout);
  const core::Verdict verdict = RunPlayGate(model, bound, config, args.checks);

  // 2. Backend, governor, player and summary.
  BackendPlayOptions play;
  play.backend = args.backend;
  play.rate_hz = args.rate_hz;
  play.realtime = args.realtime;
  play.dry_run = args.dry_run;
  play.force = args.force;
  play.margin_rad = args.margin_rad;
  play.watchdog_ms = args.watchdog_ms;
  play.board_watchdog_ms = args.board_watchdog_ms;
  play.hold_s = args.hold_s;
  play.show_progress = !args.no_progress;
  const BackendPlayResult result =
      PlayOnBackend(model, robot_path, bound, config, spec, verdict.passed, play);
  return result.done ? 0 : 1;
}

}  // namespace

void AddPlayCommand(CLI::App& app) {
  auto args = std::make_shared<PlayArgs>();
  CLI::App* command = app.add_subcommand(
      "play",
      "Play a motion on a backend: the safety gate first, then the motion through the governor "
      "(limits with margin, speed and acceleration limits, ramp-in, safe stop on Ctrl-C, "
      "watchdog and device faults). Exit code 0: played to the end; 1: refused by the gate or "
      "ended by a safe stop; 2: bad input, or the device could not be started.");
  command
      ->add_option("MOTION", args->motion,
                   "Joint trajectory (.csv or .json; for the face: a servo trajectory as "
                   "rehearse face -o writes), a human motion (.npy or .bvh; retargeted first "
                   "as rehearse retarget does, with the same flags), or a blendshape CSV (Live "
                   "Link Face or plain; mapped to the head's servos first)")
      ->required();
  command
      ->add_option("--backend", args->backend,
                   "sim, udp://HOST:PORT, serial:PATH[?baud=N] (the face board) or "
                   "maestro:PATH[?baud=N][&devices=D1,D2] (Pololu Maestros)")
      ->required();
  command->add_option("--robot", args->robot,
                      "Robot URDF (default: the bionic head for a face input or a face-board "
                      "backend, else the humanoid)");
  args->robot_flags.Add(command);
  command->add_option("--servos", args->servos,
                      "Servo spec YAML for face inputs and face boards (default: servos.yaml "
                      "beside the URDF)");
  command->add_option("--templates", args->templates,
                      "Motion templates YAML for blendshape inputs (default: templates.yaml "
                      "beside the URDF)");
  command
      ->add_option("--rate", args->rate_hz,
                   "Control rate (Hz; default 500, 100 on serial: and maestro: backends)")
      ->check(CLI::Range(1.0, 2000.0));
  command->add_flag("--realtime", args->realtime,
                    "Pace the sim in real time (udp:// backends always run in real time)");
  command->add_flag("--dry-run", args->dry_run,
                    "Run the gate, governor and player without opening the device");
  command->add_flag("--force", args->force, "Play even when the motion fails the safety gate");
  command->add_option("--config", args->config, "Safety parameters YAML (see validate)");
  args->retarget.Add(command, "For .npy/.bvh motions: ");
  command->add_option("--checks", args->checks, "Only these gate checks (comma-separated)")
      ->delimiter(',')
      ->allow_extra_args(false);
  command
      ->add_option("--margin", args->margin_rad,
                   "Commands stay this far inside every position limit (rad or m)")
      ->default_val(args->margin_rad)
      ->check(CLI::Range(0.0, 1.0));
  command
      ->add_option("--watchdog-ms", args->watchdog_ms,
                   "Safe stop when the device sends no fresh state for this long (ms)")
      ->default_val(args->watchdog_ms)
      ->check(CLI::Range(1.0, 10000.0));
  command
      ->add_option("--board-watchdog-ms", args->board_watchdog_ms,
                   "serial: the board ramps to neutral after this long without the host (sent "
                   "in CONFIG)")
      ->default_val(args->board_watchdog_ms)
      ->check(CLI::Range(20, 60000));
  command->add_option("--hold", args->hold_s, "Hold the last frame this long (s)")
      ->default_val(args->hold_s)
      ->check(CLI::Range(0.0, 60.0));
  command->add_flag("--ignore-unknown-joints", args->ignore_unknown_joints,
                    "Drop motion columns naming joints the robot does not have");
  command->add_flag("--no-progress", args->no_progress, "Never draw the progress line");
  command->callback(
      [args] { SetSelected([args] { return ReportErrors([args] { return RunPlay(*args); }); }); });
}

}  // namespace rehearse::apps
