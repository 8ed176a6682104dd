#include "apps/backend_play.h"

#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string_view>

#include "apps/robot_options.h"
#include "core/backend/echo_backend.h"
#include "core/backend/governor.h"
#include "core/backend/player.h"
#include "hardware/face_board/serial_face_backend.h"
#include "hardware/face_board/servo_table.h"
#include "hardware/joint_controller/control_loop.h"
#include "hardware/joint_controller/udp_joint_backend.h"
#include "hardware/maestro/maestro_backend.h"
#include "hardware/maestro/maestro_uri.h"
#include "hardware/serial/serial_uri.h"
#include "sim/checks.h"
#include "sim/sim_backend.h"

namespace rehearse::apps {
namespace {

volatile std::sig_atomic_t g_stop_signal = 0;

void OnStopSignal(int signal_number) { g_stop_signal = signal_number; }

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

}  // namespace

BackendKind ParseBackend(const std::string& spec, const std::string& flag) {
  if (spec == "sim") return BackendKind::kSim;
  try {
    if (spec.rfind("udp://", 0) == 0) {
      (void)hardware::ParseUdpUrl(spec);  // throws with the reason
      return BackendKind::kUdp;
    }
    if (spec.rfind("serial:", 0) == 0) {
      (void)hardware::ParseSerialUri(spec, "serial");
      return BackendKind::kSerial;
    }
    if (spec.rfind("maestro:", 0) == 0) {
      (void)hardware::ParseMaestroUri(spec);
      return BackendKind::kMaestro;
    }
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(flag + ": " + e.what());
  }
  throw std::invalid_argument(
      flag +
      ": expected sim, udp://HOST:PORT, serial:PATH[?baud=N] or maestro:PATH[?baud=N], found '" +
      spec + "'");
}

bool IsFaceBoard(BackendKind kind) {
  return kind == BackendKind::kSerial || kind == BackendKind::kMaestro;
}

core::Verdict RunPlayGate(const core::RobotModel& model, const core::BoundTrajectory& bound,
                          const core::SafetyConfig& config,
                          const std::vector<std::string>& checks) {
  const std::vector<std::string> check_names = ChecksForRobot(model, checks);
  const core::Gate gate(core::SelectChecks(sim::MakeAllChecks(config), check_names));
  const core::Verdict verdict = gate.Run({model, bound});
  if (verdict.passed) {
    std::printf("safety gate: pass (%zu checks, %.2f s)\n", verdict.checks.size(), verdict.seconds);
  } else {
    std::printf("safety gate: FAIL: %s\n", FirstViolation(verdict).c_str());
  }
  std::fflush(stdout);
  return verdict;
}

PlayStopSignals::PlayStopSignals() {
  g_stop_signal = 0;
  struct sigaction action {};
  action.sa_handler = OnStopSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, &old_int_);
  sigaction(SIGTERM, &action, &old_term_);
}

PlayStopSignals::~PlayStopSignals() {
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
}

struct BackendPlay::Impl {
  BackendPlayOptions options;
  double rate_hz = 0.0;
  bool realtime = false;
  std::unique_ptr<core::Backend> backend;
  hardware::UdpJointBackend* udp = nullptr;
  hardware::SerialFaceBackend* face = nullptr;
  std::unique_ptr<core::Governor> governor;
  std::unique_ptr<core::Player> player;
  bool refused = false;
};

BackendPlay::BackendPlay(const core::RobotModel& model, const std::string& robot_path,
                         const core::BoundTrajectory& bound, const core::SafetyConfig& config,
                         const std::optional<core::ServoSpec>& spec, bool verdict_passed,
                         const BackendPlayOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.options = options;
  const BackendKind kind = ParseBackend(options.backend);
  m.rate_hz = options.rate_hz > 0 ? options.rate_hz : IsFaceBoard(kind) ? 100.0 : 500.0;
  const double rate_hz = m.rate_hz;

  // A face board plays the servo joints of the spec (in channel order), within the servo ranges.
  std::vector<std::string> joints = model.position_names();
  std::vector<hardware::FaceServo> servos;
  if (IsFaceBoard(kind)) {
    if (!spec) throw std::runtime_error(options.backend + ": a face board needs a servo spec");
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
  m.realtime = options.realtime || (kind != BackendKind::kSim && !options.dry_run);
  if (options.dry_run) {
    m.backend = std::make_unique<core::EchoBackend>(joints, start_pose);
  } else if (kind == BackendKind::kSim) {
    sim::SimJointDeviceOptions sim_options;
    sim_options.dt_s = 1.0 / rate_hz / 2.0;
    m.backend = std::make_unique<sim::SimBackend>(model, joints, sim_options);
  } else if (kind == BackendKind::kSerial) {
    hardware::SerialFaceBackendOptions serial_options;
    serial_options.watchdog_ms = options.board_watchdog_ms;
    auto serial =
        std::make_unique<hardware::SerialFaceBackend>(options.backend, servos, serial_options);
    m.face = serial.get();
    m.backend = std::move(serial);
  } else if (kind == BackendKind::kMaestro) {
    m.backend = std::make_unique<hardware::MaestroBackend>(options.backend, servos);
  } else {
    auto udp_backend = std::make_unique<hardware::UdpJointBackend>(options.backend, joints);
    m.udp = udp_backend.get();
    m.backend = std::move(udp_backend);
  }
  core::GovernorOptions governor_options;
  governor_options.period_s = 1.0 / rate_hz;
  governor_options.position_margin = options.margin_rad;
  governor_options.watchdog_timeout_s = options.watchdog_ms / 1000.0;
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
    governor_options.position_margin = std::min(options.margin_rad, 0.25 * narrowest);
  }
  m.governor = std::make_unique<core::Governor>(*m.backend, limits, governor_options);
  m.player = std::make_unique<core::Player>(
      bound.times_s, q, *m.governor,
      core::PlayerOptions{.rate_hz = rate_hz, .hold_s = options.hold_s});
  m.refused = m.governor->Admit(verdict_passed, options.force) != core::BackendStatus::kOk;
}

BackendPlay::~BackendPlay() = default;

bool BackendPlay::refused() const { return impl_->refused; }

std::string BackendPlay::PlayingLine() const {
  const Impl& m = *impl_;
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), " at %.0f Hz", m.rate_hz);
  return std::string("playing on ") + (m.options.dry_run ? "a dry run of " : "") +
         m.options.backend + buffer + (m.realtime ? " in real time" : " (faster than real time)");
}

void BackendPlay::Start() {
  Impl& m = *impl_;
  const core::BackendStatus start = m.governor->Start(0.0);
  if (start != core::BackendStatus::kOk) {
    throw std::runtime_error(
        "cannot start " + m.backend->description() + ": " +
        std::string(core::BackendStatusName(start)) +
        (m.governor->last_error().empty() ? "" : ": " + m.governor->last_error()));
  }
}

void BackendPlay::Run(bool show_progress_flag) {
  Impl& m = *impl_;
  const bool show_progress = show_progress_flag && ::isatty(STDERR_FILENO) != 0;
  const auto progress_every = static_cast<int64_t>(std::max(1.0, m.rate_hz / 10.0));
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
                 static_cast<long long>(FaultCount(g.stats(), m.udp, m.face)));
    std::fflush(stderr);
  };
  hardware::ControlLoopOptions loop;
  loop.realtime = m.realtime;
  (void)hardware::RunControlLoop(*m.player, *m.governor, loop, hooks);
  if (show_progress) std::fprintf(stderr, "\n");
}

BackendPlayResult BackendPlay::Finish(std::string* summary) {
  Impl& m = *impl_;
  const core::GovernorStats stats = m.governor->stats();
  const core::StopCause cause = m.governor->stop_cause();
  const core::BackendStatus finish = m.governor->Finish();
  const core::Player& player = *m.player;
  const core::PlayerTiming& timing = player.timing();
  BackendPlayResult result;
  result.done = player.phase() == core::PlayerPhase::kDone;
  result.frames_played = player.frames_played();
  result.frames_sent = stats.commands_sent;
  result.write_failures = stats.write_failures;
  result.cycles = timing.cycles;
  result.late_cycles = timing.late_cycles;
  result.max_jitter_s = timing.max_jitter_s;
  result.rms_jitter_s = timing.rms_jitter_s();
  result.faults = FaultCount(stats, m.udp, m.face);
  result.safe_stops = stats.safe_stops;
  if (cause != core::StopCause::kNone) result.stop_cause = std::string(core::StopCauseName(cause));

  std::string out;
  char line[512];
  const auto add = [&](int n) {
    if (n > 0) out.append(line, std::min(static_cast<size_t>(n), sizeof(line) - 1));
  };
  add(std::snprintf(line, sizeof(line), "%s: %d/%d motion frames, %.2f s of %.2f s\n",
                    result.done ? "done" : "stopped", player.frames_played(), player.num_frames(),
                    player.motion_time_s(), player.duration_s()));
  add(std::snprintf(line, sizeof(line), "frames sent    %lld (%lld write failures)\n",
                    static_cast<long long>(stats.commands_sent),
                    static_cast<long long>(stats.write_failures)));
  add(std::snprintf(line, sizeof(line), "late cycles    %lld of %lld (period > %.1f ms)\n",
                    static_cast<long long>(timing.late_cycles),
                    static_cast<long long>(timing.cycles), 1.5e3 / m.rate_hz));
  add(std::snprintf(line, sizeof(line), "max jitter     %.3f ms (rms %.3f ms)\n",
                    timing.max_jitter_s * 1e3, timing.rms_jitter_s() * 1e3));
  add(std::snprintf(
      line, sizeof(line),
      "faults         %lld (read failures %lld, stale reads %lld, device faults %lld)\n",
      static_cast<long long>(result.faults), static_cast<long long>(stats.read_failures),
      static_cast<long long>(stats.stale_reads), static_cast<long long>(stats.fault_reads)));
  if (m.udp != nullptr) {
    const hardware::UdpLinkStats& link = m.udp->link_stats();
    add(std::snprintf(
        line, sizeof(line),
        "link           %lld replies, %lld missing, %lld late, %lld reordered, %lld bad; "
        "round trip max %.3f ms\n",
        static_cast<long long>(link.replies), static_cast<long long>(link.missing_replies),
        static_cast<long long>(link.late_replies), static_cast<long long>(link.reordered_replies),
        static_cast<long long>(link.bad_packets), link.max_round_trip_s * 1e3));
  }
  if (m.face != nullptr) {
    const hardware::FaceLinkCounters c = m.face->counters();
    add(std::snprintf(
        line, sizeof(line),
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
        static_cast<long long>(m.face->clamped_reports())));
  }
  add(std::snprintf(line, sizeof(line),
                    "limited        %lld position clamps, %lld speed-limited, %lld accel-limited\n",
                    static_cast<long long>(stats.position_clamps),
                    static_cast<long long>(stats.velocity_limited),
                    static_cast<long long>(stats.acceleration_limited)));
  add(std::snprintf(line, sizeof(line), "safe stops     %lld%s%s\n",
                    static_cast<long long>(stats.safe_stops),
                    cause == core::StopCause::kNone ? "" : " (",
                    cause == core::StopCause::kNone ? "" : (result.stop_cause + ")").c_str()));
  if (finish != core::BackendStatus::kOk) {
    add(std::snprintf(line, sizeof(line), "warning: deactivating %s: %s\n",
                      m.backend->description().c_str(),
                      std::string(core::BackendStatusName(finish)).c_str()));
  }
  if (summary != nullptr) *summary = std::move(out);
  return result;
}

BackendPlayResult PlayOnBackend(const core::RobotModel& model, const std::string& robot_path,
                                const core::BoundTrajectory& bound,
                                const core::SafetyConfig& config,
                                const std::optional<core::ServoSpec>& spec, bool verdict_passed,
                                const BackendPlayOptions& options) {
  BackendPlay play(model, robot_path, bound, config, spec, verdict_passed, options);
  if (play.refused()) {
    std::printf("refused: the motion failed the safety gate (--force plays it anyway)\n");
    BackendPlayResult result;
    result.refused = true;
    return result;
  }
  if (!verdict_passed) std::printf("warning: playing a motion that failed the gate (--force)\n");
  std::printf("%s\n", play.PlayingLine().c_str());
  std::fflush(stdout);
  const PlayStopSignals signals;
  play.Start();
  play.Run(options.show_progress);
  std::string summary;
  const BackendPlayResult result = play.Finish(&summary);
  std::printf("\n%s", summary.c_str());
  std::fflush(stdout);
  return result;
}

}  // namespace rehearse::apps
