#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/behaviour/clip.h"
#include "core/behaviour/scenario.h"
#include "core/robot/robot_model.h"
#include "core/trajectory/joint_trajectory.h"

namespace rehearse::core {

/// One turn placed on the timeline. A turn is the user's line (shown for its reading time),
/// a short response delay, then the robot's answer: speech, motion and face start together and
/// the answer lasts as long as the longest of the three.
struct TimelineTurn {
  int index = 0;
  std::string user_text;
  std::string speech_text;
  /// Turn start (the user's line), answer start (speech and motion), turn end (s).
  double start_s = 0.0;
  double response_start_s = 0.0;
  double end_s = 0.0;
  /// Lengths (s): the user's line, the robot's speech (0 when the condition has no speech),
  /// its motion (0 for none) and its face track (0 for none).
  double user_s = 0.0;
  double speech_s = 0.0;
  double motion_s = 0.0;
  double face_s = 0.0;
  /// True when speech_s came from the synthesiser, false when it is an estimate.
  bool speech_synthesised = false;
  /// What the motion is, for reports ("clip wave", "clips wave@0 nod@2.5", the file path,
  /// "none").
  std::string motion_source;
  /// True when the runner asked for this turn's motion to be replaced by standing (it failed
  /// the gate and the scenario says skip).
  bool motion_skipped = false;
  /// The turn's own motion from its start (every coordinate of the body model, sampled at the
  /// control rate, no base trajectory); empty for none, in VF, or when skipped.
  std::optional<JointTrajectory> motion;
  /// Blendshape CSV for the head during the answer; empty for none.
  std::string face_csv;

  /// T_i, the turn's duration (s).
  double duration_s() const { return end_s - start_s; }
};

/// A stretch of robot speech for the synthesiser and the subtitles.
struct SpeechSegment {
  int turn = 0;
  std::string text;
  double start_s = 0.0;
  double end_s = 0.0;
};

/// Something that happens at a time, for subtitles, reports and later stages (phoneme events
/// from the synthesiser are added by the runner).
struct TimelineEvent {
  double time_s = 0.0;
  /// "turn_start", "user_line", "speech_start", "speech_end", "motion_start", "motion_end",
  /// "face_start", "face_end", "turn_end".
  std::string kind;
  int turn = 0;
  std::string text;
};

/// A face track to play on the head from `start_s` (the face pipeline turns the blendshapes
/// into servo positions).
struct FaceCue {
  int turn = 0;
  std::string blendshapes_csv;
  double start_s = 0.0;
};

/// What a scenario plays: the body track, the face, the speech and the events on one clock.
struct Timeline {
  std::string scenario;
  FeedbackCondition condition = FeedbackCondition::kDMVF;
  double control_hz = 100.0;
  double duration_s = 0.0;
  /// The humanoid's joints at frames k / control_hz from 0 to duration_s (standing where no
  /// turn moves); no columns when the scene has no humanoid.
  JointTrajectory body;
  /// The head's servo track, once the face pipeline has made one from `face_cues`.
  std::optional<JointTrajectory> face;
  std::vector<TimelineTurn> turns;
  std::vector<SpeechSegment> speech;
  std::vector<FaceCue> face_cues;
  /// Sorted by time (ties keep their order of creation).
  std::vector<TimelineEvent> events;
  /// Remarks for the report (a dropped base trajectory, turns past duration_s, ...).
  std::vector<std::string> notes;
};

/// The motion of turn `turn` on its own, from 0, sampled at the scenario's control rate, every
/// coordinate of `body` as a column: a clip, composed clips (ComposeClips), or a file — a
/// joint trajectory read and bound to the model, or human motion retargeted (core/motion, with
/// retarget.yaml beside the body URDF; its genetic search seeded from scenario.random_seed and
/// the turn) — resampled linearly. A file motion that does not start
/// or end standing gets a minimum-jerk ramp from and back to standing (at least 0.5 s, long
/// enough to keep under half of every velocity limit). A base trajectory in the file is not
/// played (the robot stands in place) and a note says so. Empty for a turn without motion.
/// Throws std::runtime_error prefixed with the turn's motion key.
std::optional<JointTrajectory> ResolveTurnMotion(const Scenario& scenario, size_t turn,
                                                 const RobotModel& body, const ClipLibrary& library,
                                                 std::vector<std::string>* notes = nullptr);

/// Places the turns one after another: lead_in_s of standing, then per turn the user's line
/// (EstimateSpeechDuration at timing.words_per_minute; 0 without one) and response_delay_s,
/// then the answer for max(speech, motion, face track), then gap_s before the next turn and tail_s
/// after the last. `speech_durations_s` gives each turn's synthesised speech length (s, one per
/// turn) or is empty to use estimates. The condition decides what plays: VF has no motion, MF
/// no speech. A scenario duration_s pads the end with standing; turns running past it extend
/// the timeline and add a note. `skip_motion_turns` lists turns whose motion is replaced by
/// standing. `body` may be null only when the scenario has no humanoid. Throws
/// std::invalid_argument on a wrong number of durations or a negative one, and like
/// ResolveTurnMotion.
Timeline BuildTimeline(const Scenario& scenario, const std::vector<double>& speech_durations_s,
                       const RobotModel* body, const ClipLibrary& library,
                       const std::vector<int>& skip_motion_turns = {});

/// The same, loading the humanoid from scenario.body_urdf and the clips from
/// scenario.clip_dir.
Timeline BuildTimeline(const Scenario& scenario, const std::vector<double>& speech_durations_s);

}  // namespace rehearse::core
