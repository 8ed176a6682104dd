#include "core/behaviour/timeline.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "core/behaviour/compose.h"
#include "core/behaviour/ramp.h"
#include "core/behaviour/speech_estimate.h"
#include "core/motion/retarget.h"
#include "core/robot/urdf_loader.h"

namespace rehearse::core {
namespace {

namespace fs = std::filesystem;

// A file motion as a full-q trajectory from 0 at `hz`, with ramps from and back to standing.
JointTrajectory FromFile(const BoundTrajectory& bound, const RobotModel& model, double hz) {
  const Eigen::VectorXd standing = model.default_positions();
  const Eigen::VectorXd first = bound.q.row(0).transpose();
  const Eigen::VectorXd last = bound.q.row(bound.q.rows() - 1).transpose();
  const double ramp_in_s = RampDuration(model, standing, first);
  const double ramp_out_s = RampDuration(model, last, standing);
  const double body_s = bound.times_s.back() - bound.times_s.front();
  const double total_s = ramp_in_s + body_s + ramp_out_s;
  const int frames = static_cast<int>(std::ceil(total_s * hz - 1e-9)) + 1;
  JointTrajectory out;
  out.joint_names = model.position_names();
  out.source = bound.source;
  out.positions.resize(frames, model.num_positions());
  for (int f = 0; f < frames; ++f) {
    const double t = f / hz;
    Eigen::VectorXd q;
    if (t < ramp_in_s) {
      q = standing + MinimumJerk(t / ramp_in_s) * (first - standing);
    } else if (t <= ramp_in_s + body_s) {
      q = InterpolatePose(bound.times_s, bound.q, bound.times_s.front() + (t - ramp_in_s));
    } else {
      q = last + MinimumJerk((t - ramp_in_s - body_s) / ramp_out_s) * (standing - last);
    }
    out.times_s.push_back(t);
    out.positions.row(f) = q.transpose();
  }
  return out;
}

std::string DescribeMotion(const MotionSource& motion) {
  switch (motion.kind) {
    case MotionSource::Kind::kNone:
      return "none";
    case MotionSource::Kind::kClip:
      return "clip " + motion.clip;
    case MotionSource::Kind::kClips: {
      std::string text = "clips";
      for (const ClipPlacement& p : motion.clips) {
        char start[32];
        std::snprintf(start, sizeof(start), "%g", p.start_s);
        text += " " + p.clip + "@" + start;
      }
      return text;
    }
    case MotionSource::Kind::kFile:
      return motion.file;
  }
  return "?";
}

}  // namespace

std::optional<JointTrajectory> ResolveTurnMotion(const Scenario& scenario, size_t turn,
                                                 const RobotModel& body, const ClipLibrary& library,
                                                 std::vector<std::string>* notes) {
  const MotionSource& motion = scenario.turns.at(turn).motion;
  const double hz = scenario.control_hz;
  try {
    switch (motion.kind) {
      case MotionSource::Kind::kNone:
        return std::nullopt;
      case MotionSource::Kind::kClip:
        return SampleClip(library.Get(motion.clip), body, hz);
      case MotionSource::Kind::kClips:
        return ComposeClips(motion.clips, library, body, hz);
      case MotionSource::Kind::kFile:
        break;
    }
    std::string ext = fs::path(motion.file).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    JointTrajectory trajectory;
    if (ext == ".npy" || ext == ".bvh") {
      const HumanMotion human = ReadHumanMotion(motion.file);
      const std::string config_path =
          (fs::path(body.source_path()).parent_path() / "retarget.yaml").string();
      RetargetConfig config = LoadRetargetConfig(config_path, body);
      // The scenario's seed drives the genetic search, one stream per turn (SplitMix64 of
      // seed and turn), so a scenario replays exactly and turns do not share random numbers.
      uint64_t z = scenario.random_seed + 0x9E3779B97F4A7C15ull * (static_cast<uint64_t>(turn) + 1);
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
      config.seed = z ^ (z >> 31);
      RetargetOptions options;
      options.fps = hz;
      trajectory =
          Retarget(human, body, config, DetectJointMap(human.skeleton), options).trajectory;
      trajectory.source = motion.file;
    } else {
      trajectory = ReadTrajectory(motion.file);
    }
    BoundTrajectory bound = BindTrajectory(trajectory, body);
    if (bound.base_poses && notes != nullptr) {
      notes->push_back("turn " + std::to_string(turn) + ": the base trajectory of " + motion.file +
                       " is not played; the robot stands in place");
    }
    return FromFile(bound, body, hz);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(motion.location + ": " + e.what());
  }
}

Timeline BuildTimeline(const Scenario& scenario, const std::vector<double>& speech_durations_s,
                       const RobotModel* body, const ClipLibrary& library,
                       const std::vector<int>& skip_motion_turns) {
  const size_t n = scenario.turns.size();
  if (!speech_durations_s.empty() && speech_durations_s.size() != n) {
    throw std::invalid_argument("BuildTimeline: " + std::to_string(speech_durations_s.size()) +
                                " speech durations for " + std::to_string(n) + " turns");
  }
  for (double d : speech_durations_s) {
    if (!(d >= 0.0) || !std::isfinite(d)) {
      throw std::invalid_argument("BuildTimeline: speech duration " + std::to_string(d) +
                                  " s is not a time ≥ 0");
    }
  }
  if (body == nullptr && !scenario.body_urdf.empty()) {
    throw std::invalid_argument("BuildTimeline: the scenario has a humanoid but no model given");
  }
  Timeline timeline;
  timeline.scenario = scenario.name;
  timeline.condition = scenario.condition;
  timeline.control_hz = scenario.control_hz;
  const bool speaks = ConditionHasSpeech(scenario.condition);
  const bool moves = ConditionHasMotion(scenario.condition);
  const TurnTiming& timing = scenario.timing;

  auto event = [&](double t, const char* kind, int turn, const std::string& text) {
    timeline.events.push_back({t, kind, turn, text});
  };
  double t = timing.lead_in_s;
  for (size_t i = 0; i < n; ++i) {
    const ScenarioTurn& source = scenario.turns[i];
    TimelineTurn turn;
    turn.index = static_cast<int>(i);
    turn.user_text = source.user_text;
    turn.speech_text = source.speech_text;
    turn.face_csv = source.face_csv;
    turn.motion_source = moves ? DescribeMotion(source.motion) : "none";
    turn.start_s = t;
    turn.user_s = EstimateSpeechDuration(source.user_text, timing.words_per_minute);
    turn.response_start_s = t + turn.user_s + (turn.user_s > 0.0 ? timing.response_delay_s : 0.0);
    if (speaks && !source.speech_text.empty()) {
      turn.speech_synthesised = !speech_durations_s.empty();
      turn.speech_s = turn.speech_synthesised
                          ? speech_durations_s[i]
                          : EstimateSpeechDuration(source.speech_text, timing.words_per_minute);
    }
    turn.motion_skipped = std::find(skip_motion_turns.begin(), skip_motion_turns.end(),
                                    static_cast<int>(i)) != skip_motion_turns.end();
    if (moves && !turn.motion_skipped && body != nullptr) {
      turn.motion = ResolveTurnMotion(scenario, i, *body, library, &timeline.notes);
      if (turn.motion) turn.motion_s = turn.motion->duration_s();
    }
    if (turn.motion_skipped && source.motion.kind != MotionSource::Kind::kNone) {
      timeline.notes.push_back("turn " + std::to_string(i) + ": motion (" +
                               DescribeMotion(source.motion) +
                               ") skipped; the robot stands instead");
    }
    if (!turn.face_csv.empty()) turn.face_s = source.face_duration_s;
    turn.end_s = turn.response_start_s + std::max({turn.speech_s, turn.motion_s, turn.face_s});

    const int k = turn.index;
    event(turn.start_s, "turn_start", k, "");
    if (!turn.user_text.empty()) event(turn.start_s, "user_line", k, turn.user_text);
    if (turn.speech_s > 0.0) {
      timeline.speech.push_back(
          {k, turn.speech_text, turn.response_start_s, turn.response_start_s + turn.speech_s});
      event(turn.response_start_s, "speech_start", k, turn.speech_text);
      event(turn.response_start_s + turn.speech_s, "speech_end", k, "");
    }
    if (turn.motion) {
      event(turn.response_start_s, "motion_start", k, turn.motion_source);
      event(turn.response_start_s + turn.motion_s, "motion_end", k, "");
    }
    if (!turn.face_csv.empty()) {
      timeline.face_cues.push_back({k, turn.face_csv, turn.response_start_s});
      event(turn.response_start_s, "face_start", k, turn.face_csv);
      event(turn.response_start_s + turn.face_s, "face_end", k, "");
    }
    event(turn.end_s, "turn_end", k, "");
    t = turn.end_s + (i + 1 < n ? timing.gap_s : 0.0);
    timeline.turns.push_back(std::move(turn));
  }
  double total_s = t + timing.tail_s;
  if (scenario.duration_s) {
    if (total_s <= *scenario.duration_s) {
      total_s = *scenario.duration_s;
    } else {
      char text[160];
      std::snprintf(text, sizeof(text),
                    "the turns take %.2f s, longer than duration_s %.2f s: the timeline is %.2f s",
                    total_s, *scenario.duration_s, total_s);
      timeline.notes.push_back(text);
    }
  }
  timeline.duration_s = total_s;
  std::stable_sort(
      timeline.events.begin(), timeline.events.end(),
      [](const TimelineEvent& a, const TimelineEvent& b) { return a.time_s < b.time_s; });

  // The body track: standing, with each turn's motion from its answer start.
  timeline.body.source = scenario.path;
  if (body != nullptr) {
    const double hz = scenario.control_hz;
    const int frames = static_cast<int>(std::ceil(total_s * hz - 1e-9)) + 1;
    const Eigen::VectorXd standing = body->default_positions();
    timeline.body.joint_names = body->position_names();
    timeline.body.positions.resize(frames, body->num_positions());
    for (int f = 0; f < frames; ++f) {
      const double time = f / hz;
      timeline.body.times_s.push_back(time);
      Eigen::VectorXd q = standing;
      for (const TimelineTurn& turn : timeline.turns) {
        if (!turn.motion || time < turn.response_start_s ||
            time > turn.response_start_s + turn.motion_s) {
          continue;
        }
        q = InterpolatePose(turn.motion->times_s, turn.motion->positions,
                            time - turn.response_start_s);
      }
      timeline.body.positions.row(f) = q.transpose();
    }
  }
  return timeline;
}

Timeline BuildTimeline(const Scenario& scenario, const std::vector<double>& speech_durations_s) {
  std::shared_ptr<const RobotModel> body;
  if (!scenario.body_urdf.empty()) body = LoadRobotModel(scenario.body_urdf).model;
  const ClipLibrary library(scenario.clip_dir);
  return BuildTimeline(scenario, speech_durations_s, body.get(), library);
}

}  // namespace rehearse::core
