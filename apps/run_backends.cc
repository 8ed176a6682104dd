#include "apps/run_backends.h"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

#include "apps/backend_play.h"
#include "core/face/servo_spec.h"

namespace rehearse::apps {
namespace {

nlohmann::json ResultJson(const std::string& track, const std::string& backend,
                          const BackendPlayResult& r) {
  return {{"track", track},
          {"backend", backend},
          {"finished", r.done},
          {"frames_played", r.frames_played},
          {"frames_sent", r.frames_sent},
          {"write_failures", r.write_failures},
          {"cycles", r.cycles},
          {"late_cycles", r.late_cycles},
          {"max_jitter_ms", r.max_jitter_s * 1e3},
          {"rms_jitter_ms", r.rms_jitter_s * 1e3},
          {"faults", r.faults},
          {"safe_stops", r.safe_stops},
          {"stop_cause", r.stop_cause},
          {"refused", r.refused}};
}

}  // namespace

void AddRunBackendFlags(CLI::App& command, RunBackendArgs& args) {
  command.add_option("--backend", args.backend,
                     "Also stream the timeline to a device through the governor: sim or "
                     "udp://HOST:PORT play the body track; serial:PATH[?baud=N] or "
                     "maestro:PATH[?...] (a face board) play the face track");
  command.add_option("--face-backend", args.face_backend,
                     "The face track's device when --backend takes the body: serial:PATH, "
                     "maestro:PATH[?devices=D1,D2], udp://HOST:PORT or sim");
  command
      .add_option("--watchdog-ms", args.watchdog_ms,
                  "Backends: safe stop when a device sends no fresh state for this long (ms)")
      ->default_val(args.watchdog_ms)
      ->check(CLI::Range(1.0, 10000.0));
  command
      .add_option("--board-watchdog-ms", args.board_watchdog_ms,
                  "serial: the face board ramps to neutral after this long without the host")
      ->default_val(args.board_watchdog_ms)
      ->check(CLI::Range(20, 60000));
  command.add_flag("--backend-dry-run", args.dry_run,
                   "Run the governor and player of every backend without opening the device");
  command.add_flag("--force", args.force,
                   "Stream a track that failed the safety gate anyway (within the governor's "
                   "limits)");
}

RunBackendPlan PlanRunBackends(const RunBackendArgs& args) {
  RunBackendPlan plan;
  if (!args.backend.empty()) {
    if (IsFaceBoard(ParseBackend(args.backend, "--backend"))) {
      plan.face = args.backend;
    } else {
      plan.body = args.backend;
    }
  }
  if (!args.face_backend.empty()) {
    (void)ParseBackend(args.face_backend, "--face-backend");
    if (!plan.face.empty()) {
      throw std::invalid_argument("--face-backend: the face track already goes to --backend " +
                                  args.backend + "; give the face's device once");
    }
    plan.face = args.face_backend;
  }
  return plan;
}

nlohmann::json StreamRunToBackends(const RunBackendPlan& plan, const RunBackendArgs& args,
                                   const RunTracks& tracks, const core::SafetyConfig& safety,
                                   const std::string& scenario_path, bool show_progress) {
  if (!plan.body.empty() && (tracks.body == nullptr || tracks.body_track == nullptr ||
                             tracks.body_track->times_s.empty())) {
    throw std::runtime_error(scenario_path + ": --backend " + plan.body +
                             ": the scenario has no body track (robot humanoid58) to stream");
  }
  if (!plan.face.empty() && (tracks.head == nullptr || tracks.face_track == nullptr ||
                             tracks.face_track->times_s.empty())) {
    throw std::runtime_error(scenario_path + ": " + plan.face +
                             ": the scenario has no face track (robot bionic_head25) to stream");
  }
  BackendPlayOptions base;
  base.watchdog_ms = args.watchdog_ms;
  base.board_watchdog_ms = args.board_watchdog_ms;
  base.dry_run = args.dry_run;
  base.hold_s = 0.5;
  base.force = args.force;

  struct Track {
    std::string name;
    std::string backend;
    std::unique_ptr<BackendPlay> play;
    BackendPlayResult result;
    std::string summary;
  };
  std::vector<Track> plays;
  std::optional<core::BoundTrajectory> body_bound;
  std::optional<core::BoundTrajectory> face_bound;
  std::optional<core::ServoSpec> spec;
  bool face_passed = true;
  if (!plan.body.empty()) {
    body_bound = core::BindTrajectory(*tracks.body_track, *tracks.body);
    std::printf("body track: %s, %d frames, %.2f s; safety gate: %s (every turn's motion)\n",
                tracks.body->name().c_str(), body_bound->num_frames(),
                tracks.body_track->duration_s(), tracks.body_passed ? "pass" : "FAIL");
    BackendPlayOptions options = base;
    options.backend = plan.body;
    plays.push_back(
        {"body",
         plan.body,
         std::make_unique<BackendPlay>(*tracks.body, tracks.body_urdf, *body_bound, safety,
                                       std::nullopt, tracks.body_passed, options),
         {},
         {}});
  }
  if (!plan.face.empty()) {
    face_bound = core::BindTrajectory(*tracks.face_track, *tracks.head);
    const std::filesystem::path dir = std::filesystem::path(tracks.head_urdf).parent_path();
    spec = core::LoadServoSpec((dir / "servos.yaml").string(), tracks.head);
    std::printf("face track: %s, %d frames, %.2f s; ", tracks.head->name().c_str(),
                face_bound->num_frames(), tracks.face_track->duration_s());
    const core::Verdict verdict = RunPlayGate(*tracks.head, *face_bound, safety);
    face_passed = verdict.passed;
    BackendPlayOptions options = base;
    options.backend = plan.face;
    plays.push_back({"face",
                     plan.face,
                     std::make_unique<BackendPlay>(*tracks.head, tracks.head_urdf, *face_bound,
                                                   safety, spec, verdict.passed, options),
                     {},
                     {}});
  }
  // A track refused by its gate streams nothing, neither does the other one.
  nlohmann::json report = nlohmann::json::array();
  bool refused = false;
  for (const Track& t : plays) refused = refused || t.play->refused();
  if (refused) {
    for (const Track& t : plays) {
      if (t.play->refused()) {
        std::printf(
            "refused: the %s track failed the safety gate; nothing is streamed (--force "
            "streams it within the governor's limits)\n",
            t.name.c_str());
      }
      nlohmann::json entry = ResultJson(t.name, t.backend, BackendPlayResult{});
      entry["refused"] = t.play->refused();
      report.push_back(std::move(entry));
    }
    std::fflush(stdout);
    return report;
  }
  for (const Track& t : plays) {
    if (!(t.name == "body" ? tracks.body_passed : face_passed)) {
      std::printf("warning: streaming the %s track that failed the gate (--force)\n",
                  t.name.c_str());
    }
    std::printf("%s: %s\n", t.name.c_str(), t.play->PlayingLine().c_str());
  }
  std::fflush(stdout);

  const PlayStopSignals signals;
  for (Track& t : plays) t.play->Start();
  if (plays.size() == 1) {
    plays[0].play->Run(show_progress);
  } else {
    // Both at once, on the monotonic clock each: the progress line would interleave, so none.
    std::vector<std::thread> threads;
    for (Track& t : plays) threads.emplace_back([&t] { t.play->Run(false); });
    for (std::thread& thread : threads) thread.join();
  }
  for (Track& t : plays) {
    t.result = t.play->Finish(&t.summary);
    std::printf("\n%s on %s:\n%s", t.name.c_str(), t.backend.c_str(), t.summary.c_str());
    report.push_back(ResultJson(t.name, t.backend, t.result));
  }
  std::fflush(stdout);
  return report;
}

}  // namespace rehearse::apps
