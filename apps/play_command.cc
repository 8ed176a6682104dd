// `rehearse play`: the safety gate, then the motion through the governor to a backend.
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/retarget_options.h"
#include "apps/retarget_report.h"
#include "apps/robot_options.h"
#include "core/backend/echo_backend.h"
#include "core/backend/governor.h"
#include "core/backend/player.h"
#include "core/face/blendshape_track.h"
#include "core/face/blendshapes.h"
#include "core/face/face_solver.h"
#include "core/face/motion_templates.h"
#include "core/face/servo_map.h"
#include "core/face/servo_spec.h"
#include "core/motion/retarget.h"
#include "core/motion/shape_adaptation.h"
#include "core/safety/gate.h"
#include "core/safety/safety_config.h"
#include "core/trajectory/joint_trajectory.h"
#include "hardware/face_board/serial_face_backend.h"
#include "hardware/face_board/servo_table.h"
#include "hardware/joint_controller/control_loop.h"
#include "hardware/joint_controller/udp_joint_backend.h"
#include "hardware/maestro/maestro_backend.h"
#include "hardware/serial/serial_uri.h"
#include "sim/checks.h"
#include "sim/sim_backend.h"

namespace rehearse::apps {
namespace {

volatile std::sig_atomic_t g_stop_signal = 0;

void OnStopSignal(int signal_number) { g_stop_signal = signal_number; }

// Installs SIGINT/SIGTERM handlers for the life of the object and restores the old ones.
class StopSignals {
 public:
  StopSignals() {
    g_stop_signal = 0;
    struct sigaction action {};
    action.sa_handler = OnStopSignal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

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

// The backend named by --backend, or an error for one this build does not have.
enum class BackendKind { kSim, kUdp, kSerial, kMaestro };

BackendKind ParseBackend(const std::string& spec) {
  if (spec == "sim") return BackendKind::kSim;
  if (spec.rfind("udp://", 0) == 0) {
    (void)hardware::ParseUdpUrl(spec);  // throws with the reason
    return BackendKind::kUdp;
  }
  if (spec.rfind("serial:", 0) == 0) {
    (void)hardware::ParseSerialUri(spec, "serial");
    return BackendKind::kSerial;
  }
  if (spec.rfind("maestro:", 0) == 0) {
    (void)hardware::ParseSerialUri(spec, "maestro");
    return BackendKind::kMaestro;
  }
  throw std::invalid_argument(
      "--backend: expected sim, udp://HOST:PORT, serial:PATH[?baud=N] or maestro:PATH[?baud=N], "
      "found '" +
      spec + "'");
}

bool IsFaceBoard(BackendKind kind) {
  return kind == BackendKind::kSerial || kind == BackendKind::kMaestro;
}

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
  const core::SafetyConfig safety;
  for (const core::Servo& servo : spec.servos) {
    const core::Joint& joint = model.joint(model.FindJoint(servo.joint));
    options.velocity_limits.push_back(joint.velocity_limit);
    options.acceleration_limits.push_back(joint.type == core::JointType::kPrismatic
                                              ? safety.joint_acceleration.default_limit_m_s2
                                              : safety.joint_acceleration.default_limit_rad_s2);
  }
  const core::FaceMapResult result = core::MapFaceTrack(map, track, options);
  std::printf("face input %s: %d blendshape frames mapped to %d servos\n", path.c_str(),
              track.num_frames(), spec.size());
  return result.servos;
}

std::string FirstViolation(const core::Verdict& verdict) {
  const core::Violation* v = verdict.first_violation();
  if (v == nullptr) return "";
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer), "%s at %.2f s: %s%s%s %.3g %s (limit %.3g)",
                v->check.c_str(), v->time_s, v->subject.c_str(), v->what.empty() ? "" : " ",
                v->what.c_str(), v->value, v->unit.c_str(), v->limit);
  return buffer;
}

std::string_view PhaseName(core::PlayerPhase phase) {
  switch (phase) {
    case core::PlayerPhase::kRampIn:
      return "ramp-in";
    case core::PlayerPhase::kPlaying:
      return "playing";
    case core::PlayerPhase::kHolding:
      return "holding";
    case core::PlayerPhase::kDone:
      return "done";
    case core::PlayerPhase::kStopped:
      return "stopped";
  }
  return "";
}

// Device-side faults seen so far: failed reads and writes, fault reports, link losses.
int64_t FaultCount(const core::GovernorStats& g, const hardware::UdpJointBackend* udp,
                   const hardware::SerialFaceBackend* face) {
  int64_t faults = g.read_failures + g.write_failures + g.fault_reads;
  if (face != nullptr) {
    const hardware::FaceLinkCounters c = face->counters();
    faults += static_cast<int64_t>(c.crc_errors + c.framing_errors + c.telemetry_timeouts +
                                   c.write_timeouts);
  }
  if (udp != nullptr) {
    const hardware::UdpLinkStats& link = udp->link_stats();
    faults += link.missing_replies + link.reordered_replies + link.bad_packets;
  }
  return faults;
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
  const double rate_hz = args.rate_hz > 0 ? args.rate_hz : IsFaceBoard(kind) ? 100.0 : 500.0;

  // 1. The safety gate (a fixed-base robot: the joint and self-collision checks, as validate).
  const std::vector<std::string> check_names = ChecksForRobot(model, args.checks);
  const core::Gate gate(core::SelectChecks(sim::MakeAllChecks(config), check_names));
  std::printf("robot %s (%d DoF), motion %s: %d frames, %.2f s\n", model.name().c_str(),
              model.num_positions(), args.motion.c_str(), bound.num_frames(),
              trajectory.duration_s());
  std::fflush(stdout);
  const core::Verdict verdict = gate.Run({model, bound});
  if (verdict.passed) {
    std::printf("safety gate: pass (%zu checks, %.2f s)\n", verdict.checks.size(), verdict.seconds);
  } else {
    std::printf("safety gate: FAIL: %s\n", FirstViolation(verdict).c_str());
  }
  std::fflush(stdout);

  // 2. Backend, governor and player. A face board plays the servo joints of the spec (in
  // channel order), within the servo ranges.
  std::vector<std::string> joints = model.position_names();
  std::vector<hardware::FaceServo> servos;
  if (IsFaceBoard(kind)) {
    servos = hardware::FaceServosFromSpec(*spec, &model);
    joints = hardware::ServoJointNames(servos);
  }
  Eigen::MatrixXd q(bound.num_frames(), static_cast<Eigen::Index>(joints.size()));
  Eigen::VectorXd start_pose(static_cast<Eigen::Index>(joints.size()));
  const std::vector<std::string> positions = model.position_names();
  const Eigen::VectorXd defaults = model.default_positions();
  for (size_t j = 0; j < joints.size(); ++j) {
    const auto it = std::find(positions.begin(), positions.end(), joints[j]);
    if (it == positions.end()) {
      throw std::runtime_error(robot_path + ": servo joint '" + joints[j] +
                               "' is not a moving joint of the robot");
    }
    const auto column = static_cast<Eigen::Index>(it - positions.begin());
    q.col(static_cast<Eigen::Index>(j)) = bound.q.col(column);
    start_pose[static_cast<Eigen::Index>(j)] =
        servos.empty() ? defaults[column] : servos[j].neutral;
  }
  std::unique_ptr<core::Backend> backend;
  hardware::UdpJointBackend* udp = nullptr;
  hardware::SerialFaceBackend* face = nullptr;
  const bool realtime = args.realtime || (kind != BackendKind::kSim && !args.dry_run);
  if (args.dry_run) {
    backend = std::make_unique<core::EchoBackend>(joints, start_pose);
  } else if (kind == BackendKind::kSim) {
    sim::SimJointDeviceOptions sim_options;
    sim_options.dt_s = 1.0 / rate_hz / 2.0;
    backend = std::make_unique<sim::SimBackend>(model, joints, sim_options);
  } else if (kind == BackendKind::kSerial) {
    hardware::SerialFaceBackendOptions serial_options;
    serial_options.watchdog_ms = args.board_watchdog_ms;
    auto serial =
        std::make_unique<hardware::SerialFaceBackend>(args.backend, servos, serial_options);
    face = serial.get();
    backend = std::move(serial);
  } else if (kind == BackendKind::kMaestro) {
    backend = std::make_unique<hardware::MaestroBackend>(args.backend, servos);
  } else {
    auto udp_backend = std::make_unique<hardware::UdpJointBackend>(args.backend, joints);
    udp = udp_backend.get();
    backend = std::move(udp_backend);
  }
  core::GovernorOptions governor_options;
  governor_options.period_s = 1.0 / rate_hz;
  governor_options.position_margin = args.margin_rad;
  governor_options.watchdog_timeout_s = args.watchdog_ms / 1000.0;
  core::JointLimits limits = core::JointLimitsFromModel(model, joints, config);
  if (spec) {
    // The servo ranges (the URDF adds over-travel); the brows travel a few millimetres, so the
    // margin may not exceed a quarter of any servo's range.
    double narrowest = 1e9;
    for (size_t j = 0; j < joints.size(); ++j) {
      const int k = spec->FindJoint(joints[j]);
      if (k < 0) continue;
      const core::Servo& servo = spec->servos[static_cast<size_t>(k)];
      limits.lower[static_cast<Eigen::Index>(j)] = servo.lower;
      limits.upper[static_cast<Eigen::Index>(j)] = servo.upper;
      narrowest = std::min(narrowest, servo.upper - servo.lower);
    }
    governor_options.position_margin = std::min(args.margin_rad, 0.25 * narrowest);
  }
  core::Governor governor(*backend, limits, governor_options);
  core::Player player(bound.times_s, q, governor, {.rate_hz = rate_hz, .hold_s = args.hold_s});
  if (governor.Admit(verdict.passed, args.force) != core::BackendStatus::kOk) {
    std::printf("refused: the motion failed the safety gate (--force plays it anyway)\n");
    return 1;
  }
  if (!verdict.passed) std::printf("warning: playing a motion that failed the gate (--force)\n");
  std::printf("playing on %s%s at %.0f Hz%s\n", args.dry_run ? "a dry run of " : "",
              args.backend.c_str(), rate_hz,
              realtime ? " in real time" : " (faster than real time)");
  std::fflush(stdout);

  const StopSignals signals;
  const core::BackendStatus start = governor.Start(0.0);
  if (start != core::BackendStatus::kOk) {
    throw std::runtime_error("cannot start " + backend->description() + ": " +
                             std::string(core::BackendStatusName(start)) +
                             (governor.last_error().empty() ? "" : ": " + governor.last_error()));
  }
  const bool show_progress = !args.no_progress && ::isatty(STDERR_FILENO) != 0;
  const auto progress_every = static_cast<int64_t>(std::max(1.0, rate_hz / 10.0));
  hardware::ControlLoopHooks hooks;
  hooks.stop_requested = [] { return g_stop_signal != 0; };
  hooks.on_cycle = [&](const core::Player& p, const core::Governor& g) {
    if (!show_progress || p.timing().cycles % progress_every != 0) return;
    constexpr int kWidth = 30;
    const double fraction = p.duration_s() > 0 ? p.motion_time_s() / p.duration_s() : 1.0;
    const int filled = static_cast<int>(fraction * kWidth);
    std::fprintf(stderr, "\r[%s%s] %6.2f/%.2f s %-8s sent %lld  late %lld  faults %lld   ",
                 std::string(static_cast<size_t>(filled), '#').c_str(),
                 std::string(static_cast<size_t>(kWidth - filled), '.').c_str(), p.motion_time_s(),
                 p.duration_s(), std::string(PhaseName(p.phase())).c_str(),
                 static_cast<long long>(g.stats().commands_sent),
                 static_cast<long long>(p.timing().late_cycles),
                 static_cast<long long>(FaultCount(g.stats(), udp, face)));
    std::fflush(stderr);
  };
  hardware::ControlLoopOptions loop;
  loop.realtime = realtime;
  (void)hardware::RunControlLoop(player, governor, loop, hooks);
  if (show_progress) std::fprintf(stderr, "\n");
  const core::GovernorStats stats = governor.stats();
  const core::StopCause cause = governor.stop_cause();
  const core::BackendStatus finish = governor.Finish();

  // 3. Summary.
  const core::PlayerTiming& timing = player.timing();
  std::printf("\n%s: %d/%d motion frames, %.2f s of %.2f s\n",
              player.phase() == core::PlayerPhase::kDone ? "done" : "stopped",
              player.frames_played(), player.num_frames(), player.motion_time_s(),
              player.duration_s());
  std::printf("frames sent    %lld (%lld write failures)\n",
              static_cast<long long>(stats.commands_sent),
              static_cast<long long>(stats.write_failures));
  std::printf("late cycles    %lld of %lld (period > %.1f ms)\n",
              static_cast<long long>(timing.late_cycles), static_cast<long long>(timing.cycles),
              1.5e3 / rate_hz);
  std::printf("max jitter     %.3f ms (rms %.3f ms)\n", timing.max_jitter_s * 1e3,
              timing.rms_jitter_s() * 1e3);
  std::printf("faults         %lld (read failures %lld, stale reads %lld, device faults %lld)\n",
              static_cast<long long>(FaultCount(stats, udp, face)),
              static_cast<long long>(stats.read_failures),
              static_cast<long long>(stats.stale_reads), static_cast<long long>(stats.fault_reads));
  if (udp != nullptr) {
    const hardware::UdpLinkStats& link = udp->link_stats();
    std::printf(
        "link           %lld replies, %lld missing, %lld late, %lld reordered, %lld bad; "
        "round trip max %.3f ms\n",
        static_cast<long long>(link.replies), static_cast<long long>(link.missing_replies),
        static_cast<long long>(link.late_replies), static_cast<long long>(link.reordered_replies),
        static_cast<long long>(link.bad_packets), link.max_round_trip_s * 1e3);
  }
  if (face != nullptr) {
    const hardware::FaceLinkCounters c = face->counters();
    std::printf(
        "face link      %llu telemetry, %llu CRC errors, %llu framing errors, %llu resyncs "
        "(%llu bytes skipped), %llu board frames lost, %llu telemetry timeouts, %llu write "
        "timeouts, %lld clamped by the board\n",
        static_cast<unsigned long long>(c.telemetry_received),
        static_cast<unsigned long long>(c.crc_errors),
        static_cast<unsigned long long>(c.framing_errors),
        static_cast<unsigned long long>(c.resyncs),
        static_cast<unsigned long long>(c.discarded_bytes),
        static_cast<unsigned long long>(c.board_frames_lost),
        static_cast<unsigned long long>(c.telemetry_timeouts),
        static_cast<unsigned long long>(c.write_timeouts),
        static_cast<long long>(face->clamped_reports()));
  }
  std::printf("limited        %lld position clamps, %lld speed-limited, %lld accel-limited\n",
              static_cast<long long>(stats.position_clamps),
              static_cast<long long>(stats.velocity_limited),
              static_cast<long long>(stats.acceleration_limited));
  std::printf("safe stops     %lld%s%s\n", static_cast<long long>(stats.safe_stops),
              cause == core::StopCause::kNone ? "" : " (",
              cause == core::StopCause::kNone
                  ? ""
                  : (std::string(core::StopCauseName(cause)) + ")").c_str());
  if (finish != core::BackendStatus::kOk) {
    std::printf("warning: deactivating %s: %s\n", backend->description().c_str(),
                std::string(core::BackendStatusName(finish)).c_str());
  }
  return player.phase() == core::PlayerPhase::kDone ? 0 : 1;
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
                   "maestro:PATH[?baud=N] (a Pololu Maestro)")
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
