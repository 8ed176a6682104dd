#pragma once

// What `rehearse play` and `rehearse run --backend` share: the --backend spec, the safety gate
// line, and a trajectory played through the governor on a backend with the progress line and
// the summary.

#include <csignal>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/face/servo_spec.h"
#include "core/robot/robot_model.h"
#include "core/safety/gate.h"
#include "core/safety/safety_config.h"
#include "core/trajectory/joint_trajectory.h"
#include "hardware/face_board/firmware/face_protocol.h"

namespace rehearse::apps {

/// The device a --backend spec names.
enum class BackendKind { kSim, kUdp, kSerial, kMaestro };

/// Parses `sim`, `udp://HOST:PORT`, `serial:PATH[?baud=N]` or `maestro:PATH[?...]`. Throws
/// std::invalid_argument naming `flag`, what was expected and what was found.
BackendKind ParseBackend(const std::string& spec, const std::string& flag = "--backend");

/// True for the face-board backends (serial:, maestro:), which play the servo joints of a spec.
bool IsFaceBoard(BackendKind kind);

/// Runs the gate of `rehearse validate` for this robot (ChecksForRobot) on `bound` and prints
/// `safety gate: pass (...)` or `safety gate: FAIL: <first violation>`.
core::Verdict RunPlayGate(const core::RobotModel& model, const core::BoundTrajectory& bound,
                          const core::SafetyConfig& config,
                          const std::vector<std::string>& checks = {});

/// How a trajectory is played on a backend.
struct BackendPlayOptions {
  std::string backend;         ///< the --backend spec (see ParseBackend)
  double rate_hz = 0.0;        ///< control rate; 0: 500 Hz, 100 Hz on face boards
  bool realtime = false;       ///< pace sim in real time (hardware always is)
  bool dry_run = false;        ///< an EchoBackend instead of the device
  bool force = false;          ///< play a motion whose verdict failed
  double margin_rad = 0.02;    ///< position margin (at most a quarter of a servo's range)
  double watchdog_ms = 100.0;  ///< governor watchdog: no fresh state for this long
  int board_watchdog_ms = FACE_DEFAULT_WATCHDOG_MS;  ///< serial: the board's, sent in CONFIG
  double hold_s = 0.5;                               ///< hold the last frame this long
  bool show_progress = true;  ///< draw the progress line (only on a terminal)
};

/// What a play did, as the summary printed it.
struct BackendPlayResult {
  bool refused = false;  ///< the verdict failed and force was not given: nothing was played
  bool done = false;     ///< played to the end (no safe stop)
  int frames_played = 0;
  int64_t frames_sent = 0;
  int64_t write_failures = 0;
  int64_t cycles = 0;
  int64_t late_cycles = 0;
  double max_jitter_s = 0.0;
  double rms_jitter_s = 0.0;
  int64_t faults = 0;
  int64_t safe_stops = 0;
  std::string stop_cause;  ///< empty when none
};

/// One trajectory through a Governor on one backend: built by the constructor, then Start(),
/// Run() and Finish(). Two of them (the body and the face) may run on two threads at once.
class BackendPlay {
 public:
  /// Prepares `bound` (a trajectory of `model`, columns as model.position_names()) for the
  /// backend of `options.backend`, admitted with `verdict_passed` (refused unless `force`): a
  /// face board plays the servo joints of `spec` in channel order within the servo ranges
  /// (`spec` is required for serial: and maestro:). Nothing is opened yet. Throws
  /// std::invalid_argument / std::runtime_error for a bad spec, a missing servo spec, or a servo
  /// joint that is not a moving joint of the model (naming `robot_path`).
  BackendPlay(const core::RobotModel& model, const std::string& robot_path,
              const core::BoundTrajectory& bound, const core::SafetyConfig& config,
              const std::optional<core::ServoSpec>& spec, bool verdict_passed,
              const BackendPlayOptions& options);
  ~BackendPlay();
  BackendPlay(const BackendPlay&) = delete;
  BackendPlay& operator=(const BackendPlay&) = delete;

  /// True when the verdict failed and force was not given: Start() must not be called.
  bool refused() const;
  /// `playing on SPEC at R Hz ...`, the line printed before the play.
  std::string PlayingLine() const;
  /// Configures and activates the device. Throws std::runtime_error naming it when it cannot.
  void Start();
  /// The control loop, until the trajectory and its hold are played or a safe stop ends it
  /// (SIGINT/SIGTERM while a PlayStopSignals lives, watchdog, device fault). The progress line
  /// goes to stderr when `show_progress` and stderr is a terminal.
  void Run(bool show_progress);
  /// Deactivates and returns what the play did; `summary` receives the summary lines.
  BackendPlayResult Finish(std::string* summary);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// While alive, SIGINT/SIGTERM make every BackendPlay::Run stop safely (the old handlers are
/// restored after).
class PlayStopSignals {
 public:
  PlayStopSignals();
  ~PlayStopSignals();
  PlayStopSignals(const PlayStopSignals&) = delete;
  PlayStopSignals& operator=(const PlayStopSignals&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

/// `rehearse play`'s sequence on one BackendPlay: prints the refusal or the playing line, then
/// Start, Run (with the progress line unless !options.show_progress) and the summary.
BackendPlayResult PlayOnBackend(const core::RobotModel& model, const std::string& robot_path,
                                const core::BoundTrajectory& bound,
                                const core::SafetyConfig& config,
                                const std::optional<core::ServoSpec>& spec, bool verdict_passed,
                                const BackendPlayOptions& options);

}  // namespace rehearse::apps
