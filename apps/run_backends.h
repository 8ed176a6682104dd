#pragma once

// `rehearse run --backend / --face-backend`: the scenario's body and face tracks streamed to
// devices through the governor, as `rehearse play` streams a motion.

#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "core/robot/robot_model.h"
#include "core/safety/safety_config.h"
#include "core/trajectory/joint_trajectory.h"

namespace rehearse::apps {

/// The flags of `rehearse run` that send the timeline to devices.
struct RunBackendArgs {
  std::string backend;       ///< --backend: the body's (sim, udp://) or a face board's device
  std::string face_backend;  ///< --face-backend: the face's device (serial:, maestro:, sim, udp://)
  double watchdog_ms = 100.0;
  int board_watchdog_ms = 300;
  bool dry_run = false;
  bool force = false;  ///< stream a track that failed the gate (the governor still limits it)
};

/// Adds --backend, --face-backend, --watchdog-ms, --board-watchdog-ms, --backend-dry-run and
/// --force.
void AddRunBackendFlags(CLI::App& command, RunBackendArgs& args);

/// Which device plays which track, decided from the flags alone.
struct RunBackendPlan {
  std::string body;  ///< spec for the body track; empty: not streamed
  std::string face;  ///< spec for the face track; empty: not streamed
  bool any() const { return !body.empty() || !face.empty(); }
};

/// `--backend sim|udp://...` plays the body track; `--backend serial:...|maestro:...` (a face
/// board) or `--face-backend SPEC` plays the face track. Throws std::invalid_argument naming the
/// flag for a malformed spec, a face board given for the body, or a face device given twice.
RunBackendPlan PlanRunBackends(const RunBackendArgs& args);

/// The two tracks of a scenario's timeline as devices play them.
struct RunTracks {
  const core::RobotModel* body = nullptr;  ///< humanoid (null when the scenario has none)
  std::string body_urdf;
  const core::JointTrajectory* body_track = nullptr;  ///< commanded body track (timeline)
  bool body_passed = true;                 ///< every motion in the body track passed the gate
  const core::RobotModel* head = nullptr;  ///< bionic head (null when none)
  std::string head_urdf;
  const core::JointTrajectory* face_track = nullptr;  ///< the head's servo track
};

/// Streams the planned tracks: the body track admitted with its per-turn verdicts, the face
/// track after the fixed-base gate (as `rehearse play` runs it), both through a Governor, at
/// the same time when both are planned (each on its own thread, started together; each ramps in
/// from its latched pose first). Prints each `playing on` line and, per track, the summary of
/// `rehearse play`. Returns the report's "backends" entry (one object per track: backend,
/// frames sent, late cycles, jitter, faults, safe stops, finished). Throws std::runtime_error
/// when a planned track does not exist in the scenario (naming `scenario_path`) or a device
/// cannot be started.
nlohmann::json StreamRunToBackends(const RunBackendPlan& plan, const RunBackendArgs& args,
                                   const RunTracks& tracks, const core::SafetyConfig& safety,
                                   const std::string& scenario_path, bool show_progress);

}  // namespace rehearse::apps
