// `rehearse run`: a scenario from YAML to video — speech, the safety gate on every motion, the
// timeline, the body track played on the sim backend through the governor, the face track,
// rendering and encoding, and a report.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/commands.h"
#include "apps/render_support.h"
#include "apps/robot_options.h"
#include "apps/run_backends.h"
#include "core/backend/governor.h"
#include "core/backend/played_recording.h"
#include "core/backend/player.h"
#include "core/behaviour/clip.h"
#include "core/behaviour/face_track.h"
#include "core/behaviour/scenario.h"
#include "core/behaviour/timeline.h"
#include "core/common/atomic_file.h"
#include "core/face/blendshape_track.h"
#include "core/face/face_solver.h"
#include "core/face/motion_templates.h"
#include "core/face/servo_map.h"
#include "core/face/servo_spec.h"
#include "core/robot/kinematics.h"
#include "core/robot/urdf_loader.h"
#include "core/safety/gate.h"
#include "core/safety/safety_config.h"
#include "core/trajectory/joint_trajectory.h"
#include "hardware/joint_controller/control_loop.h"
#include "sim/checks.h"
#include "sim/link_hulls.h"
#include "sim/render/renderer.h"
#include "sim/render/trajectory_sampler.h"
#include "sim/sim_backend.h"
#include "sim/speech/speech_synth.h"
#include "sim/speech/wav_file.h"
#include "sim/video/png.h"
#include "sim/video/render_video.h"

namespace rehearse::apps {
namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

struct RunArgs {
  std::string scenario;
  std::string output_dir;
  std::vector<std::string> still;
  bool no_video = false;
  int jobs = 1;
  RunBackendArgs backends;
  bool no_progress = false;
};

// The scenario `rehearse run` plays when none is given.
std::string DefaultScenarioPath() {
  return (std::filesystem::path(REHEARSE_ASSET_DIR).parent_path() / "scenarios" / "default.yaml")
      .string();
}

// A violation shown in the frames where it happens: a time window and the links to tint.
struct ShownViolation {
  double start_s = 0.0;
  double end_s = 0.0;
  std::vector<std::string> links;
  std::string text;
};

// What the gate said about one turn's motion.
struct TurnGate {
  bool checked = false;
  core::Verdict verdict;
  std::optional<core::BoundTrajectory> motion;
  std::string error;
};

std::string DescribeViolation(const core::Violation& v) {
  char buffer[320];
  std::snprintf(buffer, sizeof(buffer), "%s at %.2f s: %s%s%s %.3g %s (limit %.3g)",
                v.check.c_str(), v.time_s, v.subject.c_str(), v.what.empty() ? "" : " ",
                v.what.c_str(), v.value, v.unit.c_str(), v.limit);
  return buffer;
}

// Links a violation's subject names: a joint (its child link), a link pair "a|b" or a link.
std::vector<std::string> SubjectLinks(const core::RobotModel& model, const std::string& subject) {
  std::vector<std::string> links;
  const auto add = [&](const std::string& name) {
    if (model.FindLink(name) >= 0) {
      links.push_back(name);
    } else if (const int j = model.FindJoint(name); j >= 0) {
      links.push_back(model.link(model.joint(j).child_link).name);
    }
  };
  const size_t bar = subject.find('|');
  if (bar == std::string::npos) {
    add(subject);
  } else {
    add(subject.substr(0, bar));
    add(subject.substr(bar + 1));
  }
  return links;
}

json ViolationJson(const core::Violation& v) {
  return {{"check", v.check},
          {"subject", v.subject},
          {"what", v.what},
          {"time_s", v.time_s},
          {"frame", v.frame},
          {"first_frame", v.first_frame},
          {"last_frame", v.last_frame},
          {"value", v.value},
          {"limit", v.limit},
          {"unit", v.unit}};
}

json VerdictJson(const core::Verdict& verdict) {
  json checks = json::array();
  for (const core::CheckOutcome& outcome : verdict.checks) {
    json violations = json::array();
    for (const core::Violation& v : outcome.violations) violations.push_back(ViolationJson(v));
    checks.push_back({{"check", outcome.check},
                      {"passed", outcome.passed},
                      {"seconds", outcome.seconds},
                      {"violations", violations},
                      {"notes", outcome.notes}});
  }
  return {{"passed", verdict.passed}, {"seconds", verdict.seconds}, {"checks", checks}};
}

int RunScenario(const RunArgs& args) {
  const auto run_start = Clock::now();
  const RunBackendPlan backend_plan = PlanRunBackends(args.backends);
  std::optional<double> still_time;
  if (!args.still.empty()) {
    try {
      size_t used = 0;
      still_time = std::stod(args.still[0], &used);
      if (used != args.still[0].size() || !std::isfinite(*still_time) || *still_time < 0) {
        throw std::invalid_argument("");
      }
    } catch (const std::exception&) {
      throw std::invalid_argument("--still: expected a time in seconds >= 0, found '" +
                                  args.still[0] + "'");
    }
  }
  const bool progress_on = !args.no_progress;
  json timings;
  const auto stage_done = [&](const char* stage, Clock::time_point start) {
    const double s = SecondsSince(start);
    timings[stage] = s;
    return s;
  };

  // 1. The scenario.
  auto t0 = Clock::now();
  const std::string scenario_path = args.scenario.empty() ? DefaultScenarioPath() : args.scenario;
  core::ScenarioLoadOptions load_options;
  load_options.known_checks = sim::AllCheckNames();
  const core::Scenario scenario = core::LoadScenario(scenario_path, load_options);
  const std::string out_dir = args.output_dir.empty() ? scenario.output_dir : args.output_dir;
  std::optional<core::LoadedRobot> body_loaded;
  std::optional<core::LoadedRobot> head_loaded;
  if (!scenario.body_urdf.empty()) body_loaded = core::LoadRobotModel(scenario.body_urdf);
  if (!scenario.head_urdf.empty()) head_loaded = core::LoadRobotModel(scenario.head_urdf);
  const core::RobotModel* body = body_loaded ? body_loaded->model.get() : nullptr;
  const core::RobotModel* head = head_loaded ? head_loaded->model.get() : nullptr;
  const core::ClipLibrary library(scenario.clip_dir);
  std::filesystem::create_directories(out_dir);
  std::printf("scenario %s (%s): %zu turn(s), condition %s, %dx%d at %g fps -> %s\n",
              scenario.name.c_str(), scenario.path.c_str(), scenario.turns.size(),
              std::string(core::FeedbackConditionName(scenario.condition)).c_str(), scenario.width,
              scenario.height, scenario.render_fps, out_dir.c_str());
  std::printf("[1/8] load      %.2f s\n", stage_done("load_s", t0));
  std::fflush(stdout);

  // 2. Speech: each turn's answer synthesised, its real length passed to the timeline.
  t0 = Clock::now();
  const size_t num_turns = scenario.turns.size();
  std::vector<std::optional<sim::SpeechAudio>> speech(num_turns);
  std::vector<double> speech_s(num_turns, 0.0);
  int speech_rate_hz = 22050;
  {
    ProgressBar bar("speech", "turns", progress_on);
    for (size_t i = 0; i < num_turns; ++i) {
      bar.Update(static_cast<long long>(i), static_cast<long long>(num_turns));
      if (!core::ConditionHasSpeech(scenario.condition)) continue;
      if (scenario.turns[i].speech_text.empty()) continue;
      speech[i] = sim::SynthesizeSpeech(scenario.turns[i].speech_text);
      speech_s[i] = speech[i]->duration_s();
      speech_rate_hz = speech[i]->sample_rate_hz;
    }
    bar.Update(static_cast<long long>(num_turns), static_cast<long long>(num_turns));
    bar.Finish();
  }
  double speech_total_s = 0.0;
  for (const double s : speech_s) speech_total_s += s;
  std::printf("[2/8] speech    %.2f s (%.2f s of speech%s)\n", stage_done("speech_s", t0),
              speech_total_s,
              core::ConditionHasSpeech(scenario.condition) ? "" : "; the condition has none");
  std::fflush(stdout);

  // 3. Every turn's motion resolved and gated before anything plays.
  t0 = Clock::now();
  std::vector<TurnGate> gates(num_turns);
  std::vector<std::string> notes;
  const core::SafetyConfig safety;
  const core::Gate gate(core::SelectChecks(sim::MakeAllChecks(safety), scenario.checks));
  if (body != nullptr && core::ConditionHasMotion(scenario.condition)) {
    for (size_t i = 0; i < num_turns; ++i) {
      const std::optional<core::JointTrajectory> motion =
          core::ResolveTurnMotion(scenario, i, *body, library, &notes);
      if (!motion) continue;
      gates[i].motion = core::BindTrajectory(*motion, *body);
      gates[i].checked = true;
    }
    ProgressBar bar("gate", "motions", progress_on);
    std::vector<size_t> pending;
    for (size_t i = 0; i < num_turns; ++i) {
      if (gates[i].checked) pending.push_back(i);
    }
    std::atomic<size_t> next{0};
    std::atomic<long long> done{0};
    std::mutex mutex;
    const auto worker = [&] {
      for (size_t k = next++; k < pending.size(); k = next++) {
        TurnGate& g = gates[pending[k]];
        try {
          g.verdict = gate.Run({*body, *g.motion});
        } catch (const std::exception& e) {
          g.error = e.what();
        }
        const std::lock_guard<std::mutex> lock(mutex);
        bar.Update(++done, static_cast<long long>(pending.size()));
      }
    };
    const int threads = std::clamp(args.jobs, 1, std::max(1, static_cast<int>(pending.size())));
    std::vector<std::thread> pool;
    for (int k = 1; k < threads; ++k) pool.emplace_back(worker);
    worker();
    for (std::thread& thread : pool) thread.join();
    bar.Finish();
    for (const TurnGate& g : gates) {
      if (!g.error.empty()) throw std::runtime_error("safety gate: " + g.error);
    }
  }
  std::vector<int> skipped;
  std::vector<int> shown_with_violations;
  int gated = 0;
  for (size_t i = 0; i < num_turns; ++i) {
    if (!gates[i].checked) continue;
    ++gated;
    const core::Verdict& verdict = gates[i].verdict;
    if (verdict.passed) continue;
    const bool skip = scenario.on_violation == core::OnViolation::kSkip;
    (skip ? skipped : shown_with_violations).push_back(static_cast<int>(i));
    size_t count = 0;
    for (const core::CheckOutcome& outcome : verdict.checks) count += outcome.violations.size();
    std::printf("      turn %zu: motion FAILS the safety gate (%zu violation(s); first %s) -> %s\n",
                i, count, DescribeViolation(*verdict.first_violation()).c_str(),
                skip ? "skipped, the robot stands (on_violation: skip)"
                     : "rendered with its violations shown (on_violation: render_with_violations)");
  }
  std::printf("[3/8] gate      %.2f s (%d motion(s), %zu failed, %zu check(s) each)\n",
              stage_done("gate_s", t0), gated, skipped.size() + shown_with_violations.size(),
              gate.check_names().size());
  std::fflush(stdout);

  // 4. The timeline, from the real speech lengths.
  t0 = Clock::now();
  core::Timeline timeline = core::BuildTimeline(scenario, speech_s, body, library, skipped);
  for (size_t i = 0; i < num_turns; ++i) {
    if (!speech[i]) continue;
    const double start_s = timeline.turns[i].response_start_s;
    for (const sim::PhonemeEvent& p : speech[i]->phonemes) {
      timeline.events.push_back({start_s + p.time_s, "phoneme", static_cast<int>(i), p.phoneme});
    }
  }
  std::stable_sort(timeline.events.begin(), timeline.events.end(),
                   [](const core::TimelineEvent& a, const core::TimelineEvent& b) {
                     return a.time_s < b.time_s;
                   });
  for (const std::string& note : notes) {
    if (std::find(timeline.notes.begin(), timeline.notes.end(), note) == timeline.notes.end()) {
      timeline.notes.push_back(note);
    }
  }
  std::vector<ShownViolation> shown;
  for (const int i : shown_with_violations) {
    const core::TimelineTurn& turn = timeline.turns[static_cast<size_t>(i)];
    const core::BoundTrajectory& motion = *gates[static_cast<size_t>(i)].motion;
    for (const core::CheckOutcome& outcome : gates[static_cast<size_t>(i)].verdict.checks) {
      for (const core::Violation& v : outcome.violations) {
        const auto at = [&](int frame) {
          return motion.times_s[static_cast<size_t>(std::clamp(frame, 0, motion.num_frames() - 1))];
        };
        shown.push_back({turn.response_start_s + at(v.first_frame),
                         turn.response_start_s + at(v.last_frame), SubjectLinks(*body, v.subject),
                         v.check + ": " + v.subject});
      }
    }
  }
  std::printf("[4/8] timeline  %.2f s (%.2f s, %zu event(s))\n", stage_done("timeline_s", t0),
              timeline.duration_s, timeline.events.size());
  for (const std::string& note : timeline.notes) std::printf("      note: %s\n", note.c_str());
  std::fflush(stdout);

  // 5. The body track on the sim backend through the governor, as on hardware; what the
  // simulation did is what is rendered and written.
  t0 = Clock::now();
  json playback;
  std::optional<core::JointTrajectory> played;
  std::optional<core::BoundTrajectory> played_bound;
  if (body != nullptr) {
    const core::BoundTrajectory track = core::BindTrajectory(timeline.body, *body);
    const std::vector<std::string> joints = body->position_names();
    constexpr double kRateHz = 250.0;
    sim::SimJointDeviceOptions sim_options;
    sim_options.dt_s = 1.0 / kRateHz;
    sim::SimBackend backend(*body, joints, sim_options, track.q.row(0).transpose());
    core::GovernorOptions governor_options;
    governor_options.period_s = 1.0 / kRateHz;
    core::Governor governor(backend, core::JointLimitsFromModel(*body, joints, safety),
                            governor_options);
    core::Player player(track.times_s, track.q, governor, {.rate_hz = kRateHz, .hold_s = 0.0});
    // The motions that failed were either replaced by standing or are played on purpose.
    if (governor.Admit(true, false) != core::BackendStatus::kOk) {
      throw std::runtime_error("the governor refused the body track");
    }
    const core::BackendStatus start = governor.Start(0.0);
    if (start != core::BackendStatus::kOk) {
      throw std::runtime_error(
          "cannot start the sim backend: " + std::string(core::BackendStatusName(start)) + ": " +
          governor.last_error());
    }
    core::PlayedRecording recording;
    ProgressBar bar("play", "ms", progress_on);
    const auto progress_every = static_cast<int64_t>(kRateHz / 10.0);
    hardware::ControlLoopHooks hooks;
    hooks.on_cycle = [&](const core::Player& p, const core::Governor& g) {
      recording.OnCycle(p, g);
      if (p.timing().cycles % progress_every == 0) {
        bar.Update(std::llround(p.motion_time_s() * 1e3), std::llround(p.duration_s() * 1e3));
      }
    };
    hardware::ControlLoopOptions loop;
    loop.realtime = false;
    loop.max_duration_s = timeline.duration_s + 60.0;
    (void)hardware::RunControlLoop(player, governor, loop, hooks);
    bar.Finish();
    const core::GovernorStats stats = governor.stats();
    const core::StopCause cause = governor.stop_cause();
    (void)governor.Finish();
    recording.Finish(player);
    // What the sim did, at the body track's own times.
    core::JointTrajectory out = recording.ResampledAt(timeline.body.times_s, joints);
    double max_error = 0.0;
    for (Eigen::Index f = 0; f < out.positions.rows(); ++f) {
      max_error =
          std::max(max_error, (out.positions.row(f) - track.q.row(f)).cwiseAbs().maxCoeff());
    }
    playback = {{"backend", "sim"},
                {"rate_hz", kRateHz},
                {"finished", player.phase() == core::PlayerPhase::kDone},
                {"stop_cause", std::string(core::StopCauseName(cause))},
                {"cycles", stats.cycles},
                {"commands_sent", stats.commands_sent},
                {"position_clamps", stats.position_clamps},
                {"velocity_limited", stats.velocity_limited},
                {"acceleration_limited", stats.acceleration_limited},
                {"physics_steps", backend.steps()},
                {"max_tracking_error_rad", max_error}};
    played_bound = core::BindTrajectory(out, *body);
    played = std::move(out);
    std::printf(
        "[5/8] play      %.2f s (sim backend at %.0f Hz through the governor: %lld cycles, %s, "
        "max tracking error %.4f rad)\n",
        stage_done("play_s", t0), kRateHz, static_cast<long long>(stats.cycles),
        player.phase() == core::PlayerPhase::kDone
            ? "done"
            : ("stopped: " + std::string(core::StopCauseName(cause))).c_str(),
        max_error);
    if (player.phase() != core::PlayerPhase::kDone) {
      throw std::runtime_error("the sim backend stopped the body track: " +
                               std::string(core::StopCauseName(cause)));
    }
  } else {
    std::printf("[5/8] play      %.2f s (no humanoid in the scene)\n", stage_done("play_s", t0));
  }
  std::fflush(stdout);

  // 6. The face track: each cue's blendshapes mapped onto the head's servos.
  t0 = Clock::now();
  std::optional<core::FaceTimelineTrack> face;
  core::JointTrajectory face_servos;
  bool face_passed = true;
  int face_frames = 0;
  size_t face_saturation_events = 0;
  json face_json = json::array();
  json face_verdict_json = nullptr;
  if (head != nullptr) {
    face.emplace(*head, head->default_positions());
    if (!timeline.face_cues.empty()) {
      const std::filesystem::path dir = std::filesystem::path(scenario.head_urdf).parent_path();
      const core::ServoSpec spec = core::LoadServoSpec((dir / "servos.yaml").string(), head);
      const core::MotionTemplates templates =
          core::LoadMotionTemplates((dir / "templates.yaml").string(), spec);
      const core::ServoMap map = core::FitServoMap(spec, templates);
      core::FaceSolverOptions options;
      core::SetServoRateLimits(spec, *head, safety, &options);
      for (const core::FaceCue& cue : timeline.face_cues) {
        core::BlendshapeReadOptions read;
        read.timecode_fps = core::kDetectTimecodeFps;  // as the scenario loader read it
        const core::BlendshapeTrack track = core::ReadBlendshapes(cue.blendshapes_csv, read);
        // Mapped at the control rate, so the solver's rate bounds hold for the played track.
        const core::FaceMapResult result = core::MapFaceTrack(
            map, core::ResampleBlendshapeTrack(track, scenario.control_hz), options);
        core::BoundTrajectory servos = core::BindTrajectory(result.servos, *head);
        const double t_first = servos.times_s.front();
        for (double& t : servos.times_s) t -= t_first;
        face_frames += servos.num_frames();
        face_saturation_events += result.events.size();
        face->AddCue(cue.start_s, servos.times_s, servos.q);
        face_json.push_back(
            {{"turn", cue.turn},
             {"blendshapes", cue.blendshapes_csv},
             {"start_s", cue.start_s},
             {"duration_s", servos.times_s.back()},
             {"frames", servos.num_frames()},
             {"timecode_fps", track.timecode_fps > 0 ? json(track.timecode_fps) : json(nullptr)},
             {"saturation_events", result.events.size()},
             {"ramp_in_s", face->cues().back().ramp_in_s},
             {"ramp_out_s", face->cues().back().ramp_out_s}});
      }
    }
    // The head's whole track on the timeline clock, ramps included, through the head's checks.
    face_servos = face->Sample(timeline.duration_s, scenario.control_hz);
    std::string face_gate_text = "no cue";
    if (!face->cues().empty()) {
      const core::Gate face_gate(
          core::SelectChecks(sim::MakeAllChecks(safety), ChecksForRobot(*head, {})));
      const core::Verdict verdict =
          face_gate.Run({*head, core::BindTrajectory(face_servos, *head)});
      face_verdict_json = VerdictJson(verdict);
      face_passed = verdict.passed;
      face_gate_text = verdict.passed
                           ? "passes the gate"
                           : "FAILS the gate: " + DescribeViolation(*verdict.first_violation());
    }
    std::printf(
        "[6/8] face      %.2f s (%zu cue(s), %d servo frames, %zu saturation event(s); track %s)\n",
        stage_done("face_s", t0), face->cues().size(), face_frames, face_saturation_events,
        face_gate_text.c_str());
  } else {
    std::printf("[6/8] face      %.2f s (no head in the scene)\n", stage_done("face_s", t0));
  }
  std::fflush(stdout);

  // 7. Render and encode.
  t0 = Clock::now();
  std::optional<sim::TrajectorySampler> body_sampler;
  if (played_bound) {
    const sim::LinkHulls hulls(*body);
    std::vector<Eigen::Isometry3d> bases =
        sim::MotionBasePoses(*body, hulls, sim::FindFootLinks(*body, hulls, {}), *played_bound);
    body_sampler.emplace(*played_bound, std::move(bases));
  }
  const int neck_link = body != nullptr ? body->FindLink("head_pitch_link") : -1;
  const auto scene_at = [&](double t_s) {
    std::vector<sim::SceneRobot> scene;
    Eigen::Isometry3d X_world_head = Eigen::Isometry3d::Identity();
    if (body_sampler) {
      const sim::SampledPose pose = body_sampler->At(t_s);
      sim::SceneRobot robot;
      robot.model = body;
      robot.q = pose.q;
      robot.X_world_root = pose.X_world_root;
      for (const ShownViolation& v : shown) {
        if (t_s < v.start_s || t_s > v.end_s) continue;
        for (const std::string& link : v.links) {
          if (std::find(robot.tinted_links.begin(), robot.tinted_links.end(), link) ==
              robot.tinted_links.end()) {
            robot.tinted_links.push_back(link);
          }
        }
      }
      if (head != nullptr && neck_link >= 0) {
        // The bionic head replaces the humanoid's own head on its neck.
        robot.hidden_links = {body->link(neck_link).name};
        X_world_head = core::ForwardKinematics(*body, pose.X_world_root,
                                               pose.q)[static_cast<size_t>(neck_link)];
      }
      scene.push_back(std::move(robot));
    }
    if (head != nullptr) {
      sim::SceneRobot robot;
      robot.model = head;
      robot.q = face->At(t_s);
      robot.X_world_root = X_world_head;
      scene.push_back(std::move(robot));
    }
    return scene;
  };
  const auto frame_at = [&](double t_s) {
    sim::FrameContent content;
    content.scene = scene_at(t_s);
    content.overlay.time_s = t_s;
    for (const core::TimelineTurn& turn : timeline.turns) {
      if (!turn.user_text.empty() && t_s >= turn.start_s && t_s < turn.start_s + turn.user_s) {
        content.overlay.subtitle = "User: " + turn.user_text;
      }
    }
    for (const core::SpeechSegment& segment : timeline.speech) {
      if (t_s >= segment.start_s && t_s < segment.end_s) content.overlay.subtitle = segment.text;
    }
    for (const ShownViolation& v : shown) {
      if (t_s >= v.start_s && t_s <= v.end_s) {
        content.overlay.verdict =
            content.overlay.verdict.empty() ? v.text : content.overlay.verdict + "; " + v.text;
      }
    }
    return content;
  };
  const double fps = scenario.render_fps;
  const int num_frames = std::max(1, static_cast<int>(std::lround(timeline.duration_s * fps)));
  const double aspect = static_cast<double>(scenario.width) / scenario.height;
  sim::Camera camera;
  if (scenario.camera.preset == core::CameraSpec::Preset::kCustom) {
    camera.p_world_eye = scenario.camera.position_m;
    camera.p_world_target = scenario.camera.target_m;
    camera.fov_y_rad = scenario.camera.fov_deg * std::numbers::pi / 180.0;
  } else {
    const sim::CameraPreset preset =
        scenario.camera.preset == core::CameraSpec::Preset::kFront ? sim::CameraPreset::kFront
        : scenario.camera.preset == core::CameraSpec::Preset::kThreeQuarter
            ? sim::CameraPreset::kThreeQuarter
            : sim::CameraPreset::kFaceCloseup;
    camera = FramedCamera(preset, scene_at, num_frames, fps, timeline.duration_s, aspect);
  }
  sim::RenderOptions render_options;
  render_options.width = scenario.width;
  render_options.height = scenario.height;
  sim::Renderer renderer(render_options);

  // One mono speech track, each turn's speech at its answer's start.
  sim::AudioClip audio{speech_rate_hz, {}};
  audio.samples.assign(static_cast<size_t>(std::ceil(timeline.duration_s * speech_rate_hz)), 0);
  for (size_t i = 0; i < num_turns; ++i) {
    if (!speech[i]) continue;
    const auto offset =
        static_cast<size_t>(std::llround(timeline.turns[i].response_start_s * speech_rate_hz));
    if (offset + speech[i]->samples.size() > audio.samples.size()) {
      audio.samples.resize(offset + speech[i]->samples.size(), 0);
    }
    for (size_t s = 0; s < speech[i]->samples.size(); ++s) {
      const int mixed = audio.samples[offset + s] + speech[i]->samples[s];
      audio.samples[offset + s] = static_cast<int16_t>(std::clamp(mixed, -32768, 32767));
    }
  }

  std::string still_path;
  if (still_time) {
    still_path = args.still.size() > 1 ? args.still[1]
                                       : (std::filesystem::path(out_dir) / "still.png").string();
    const sim::FrameContent content = frame_at(*still_time);
    sim::WritePng(renderer.Render(content.scene, camera, content.overlay), still_path);
    std::printf("      still at %.2f s -> %s\n", *still_time, still_path.c_str());
  }
  const std::string video_path = (std::filesystem::path(out_dir) / "video.mp4").string();
  sim::RenderVideoStats stats;
  if (!args.no_video) {
    sim::VideoOptions video;
    video.width = scenario.width;
    video.height = scenario.height;
    video.fps = fps;
    if (speech_total_s > 0.0) video.audio = audio;
    sim::VideoWriter writer(video_path, video);
    ProgressBar bar("render", "frames", progress_on);
    bar.Update(0, num_frames);
    stats =
        sim::RenderVideo([&](int, double t_s) { return frame_at(t_s); }, num_frames, camera,
                         &renderer, &writer, [&](int done, int total) { bar.Update(done, total); });
    bar.Finish();
    timings["render_s"] = stats.render_s;
    timings["encode_s"] = stats.encode_s;
  }
  const double render_encode_fps = stats.total_s > 0 ? stats.frames / stats.total_s : 0.0;
  std::printf(
      "[7/8] video     %.2f s (%d frames %dx%d at %g fps: render %.2f s, encode %.2f s, %.0f "
      "frames/s%s)\n",
      stage_done("video_s", t0), stats.frames, scenario.width, scenario.height, fps, stats.render_s,
      stats.encode_s, render_encode_fps, args.no_video ? "; --no-video" : "");
  std::fflush(stdout);

  // 8. The files beside the video.
  t0 = Clock::now();
  const std::filesystem::path out(out_dir);
  const std::string trajectory_path = (out / "trajectory.csv").string();
  const std::string speech_path = (out / "speech.wav").string();
  const std::string report_path = (out / "report.json").string();
  if (played) core::WriteTrajectoryCsv(*played, trajectory_path);
  // The head's servo track on the timeline clock, neutral outside the face cues.
  std::string face_path;
  if (head != nullptr) {
    face_path = (out / "face_trajectory.csv").string();
    core::WriteTrajectoryCsv(face_servos, face_path);
  }
  sim::WriteWav(speech_path, audio.samples, audio.sample_rate_hz);

  // --backend / --face-backend: the same tracks through the governor on devices.
  nlohmann::json backends_json = nlohmann::json::array();
  if (backend_plan.any()) {
    const auto backends_start = Clock::now();
    const RunTracks tracks{body, scenario.body_urdf, &timeline.body, shown_with_violations.empty(),
                           head, scenario.head_urdf, &face_servos};
    backends_json = StreamRunToBackends(backend_plan, args.backends, tracks, safety, scenario.path,
                                        progress_on);
    timings["backends_s"] = SecondsSince(backends_start);
    t0 += Clock::now() - backends_start;  // the write stage's time without the streaming
  }

  json turns = json::array();
  for (size_t i = 0; i < num_turns; ++i) {
    const core::TimelineTurn& turn = timeline.turns[i];
    json entry = {{"index", turn.index},
                  {"user", turn.user_text},
                  {"speech", turn.speech_text},
                  {"start_s", turn.start_s},
                  {"response_start_s", turn.response_start_s},
                  {"end_s", turn.end_s},
                  {"T_i_s", turn.duration_s()},
                  {"user_s", turn.user_s},
                  {"speech_s", turn.speech_s},
                  {"speech_synthesised", turn.speech_synthesised},
                  {"motion_s", turn.motion_s},
                  {"face_s", turn.face_s},
                  {"motion_source", turn.motion_source},
                  {"motion_skipped", turn.motion_skipped},
                  {"face", turn.face_csv}};
    if (speech[i]) entry["phonemes"] = speech[i]->phonemes.size();
    if (gates[i].checked) {
      entry["verdict"] = VerdictJson(gates[i].verdict);
      entry["rendered_with_violations"] =
          std::find(shown_with_violations.begin(), shown_with_violations.end(),
                    static_cast<int>(i)) != shown_with_violations.end();
    } else {
      entry["verdict"] = nullptr;
    }
    turns.push_back(std::move(entry));
  }
  json report = {
      {"scenario",
       {{"name", scenario.name},
        {"path", scenario.path},
        {"robots", scenario.robots},
        {"condition", std::string(core::FeedbackConditionName(scenario.condition))},
        {"random_seed", scenario.random_seed},
        {"control_hz", scenario.control_hz},
        {"render_fps", scenario.render_fps},
        {"camera", std::string(core::CameraPresetName(scenario.camera.preset))},
        {"resolution", {scenario.width, scenario.height}},
        {"on_violation",
         scenario.on_violation == core::OnViolation::kSkip ? "skip" : "render_with_violations"},
        {"checks", gate.check_names()}}},
      {"duration_s", timeline.duration_s},
      {"turns", turns},
      {"all_motions_passed", skipped.empty() && shown_with_violations.empty() && face_passed},
      {"notes", timeline.notes},
      {"events", timeline.events.size()},
      {"playback", playback},
      {"backends", backends_json},
      {"face", face_json},
      {"face_verdict", face_verdict_json},
      {"video",
       {{"path", args.no_video ? "" : video_path},
        {"frames", stats.frames},
        {"fps", fps},
        {"width", scenario.width},
        {"height", scenario.height},
        {"audio", !args.no_video && speech_total_s > 0.0},
        {"render_encode_fps", render_encode_fps}}},
      {"outputs",
       {{"video", args.no_video ? "" : video_path},
        {"trajectory", played ? trajectory_path : ""},
        {"speech", speech_path},
        {"face_trajectory", face_path},
        {"still", still_path}}}};
  timings["write_s"] = SecondsSince(t0);
  timings["total_s"] = SecondsSince(run_start);
  report["timings_s"] = timings;
  core::WriteFileAtomically(report_path, report.dump(2) + "\n");
  std::printf("[8/8] write     %.2f s (%s%s, %s)\n", SecondsSince(t0), report_path.c_str(),
              played ? (", " + trajectory_path).c_str() : "", speech_path.c_str());
  std::printf("done in %.2f s\n", SecondsSince(run_start));
  std::printf("%s\n", args.no_video ? report_path.c_str() : video_path.c_str());
  for (const nlohmann::json& b : backends_json) {
    if (!b["finished"].get<bool>()) return 1;  // a device's play ended in a safe stop
  }
  return 0;
}

}  // namespace

void AddRunCommand(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* command = app.add_subcommand(
      "run",
      "Rehearse a scenario: synthesise the speech, run the safety gate on every motion, build "
      "the timeline, play the body track on the sim backend through the governor, map the face, "
      "render off-screen and write OUTDIR/video.mp4 (H.264 + AAC speech), report.json, "
      "trajectory.csv and speech.wav. Prints the video's path last. Exit code 2: the scenario "
      "or a flag is refused.");
  command->add_option("SCENARIO", args->scenario,
                      "Scenario YAML (default: scenarios/default.yaml)");
  command->add_option("-o,--output", args->output_dir,
                      "Output folder (default: the scenario's `output`, output/NAME)");
  command
      ->add_option("--still", args->still,
                   "Also write a PNG of the frame at time T (s): --still T [PATH] (default "
                   "OUTDIR/still.png)")
      ->expected(1, 2);
  command->add_flag("--no-video,--no-render", args->no_video, "Do not render or encode the MP4");
  command->add_option("--jobs", args->jobs, "Threads for the safety gate")
      ->default_val(1)
      ->check(CLI::Range(1, 64));
  AddRunBackendFlags(*command, args->backends);
  command->add_flag("--no-progress", args->no_progress, "No progress bars or progress lines");
  command->callback([args] {
    SetSelected([args] { return ReportErrors([args] { return RunScenario(*args); }); });
  });
}

}  // namespace rehearse::apps
