#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/behaviour/compose.h"

namespace rehearse::core {

/// The feedback conditions of the expressive-behaviour user studies (scenarios/README.md).
enum class FeedbackCondition {
  kVF,    ///< voice only: the robot speaks, no gesture (it stands still)
  kMF,    ///< motion only: the robot gestures, no speech
  kDMVF,  ///< designed motion + generated voice: authored clips with speech
  kGMVF,  ///< generated motion + voice: a motion file from the generator with speech
  kFMVF,  ///< fixed-gesture motion + voice: gestures picked from the built-in library
};

/// "VF", "MF", "DMVF", "GMVF" or "FMVF".
std::string_view FeedbackConditionName(FeedbackCondition condition);

/// True when the robot speaks / moves in this condition.
bool ConditionHasSpeech(FeedbackCondition condition);
bool ConditionHasMotion(FeedbackCondition condition);

/// Camera framing: a named preset the renderer places, or an explicit pose.
struct CameraSpec {
  enum class Preset { kFront, kThreeQuarter, kFaceCloseup, kCustom };
  Preset preset = Preset::kFront;
  /// For kCustom: camera position and the point it looks at (world, m), vertical field of
  /// view (degrees). Presets leave them to the renderer.
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d target_m = Eigen::Vector3d::Zero();
  double fov_deg = 45.0;
};

/// "front", "three_quarter", "face_closeup" or "custom".
std::string_view CameraPresetName(CameraSpec::Preset preset);

/// Where a turn's body motion comes from.
struct MotionSource {
  enum class Kind {
    kNone,   ///< the robot stands
    kClip,   ///< one built-in clip, from the response start
    kClips,  ///< built-in clips at start times (s from the response start)
    kFile,   ///< a joint trajectory (.csv, .json) or human motion (.npy, .bvh) file
  };
  Kind kind = Kind::kNone;
  /// kClip: the clip name. kClips: the placements.
  std::string clip;
  std::vector<ClipPlacement> clips;
  /// kFile: the file, resolved against the scenario's folder.
  std::string file;
  /// "FILE:LINE: key 'turns[i].motion'", for messages.
  std::string location;
};

/// One exchange: the user says something, the robot answers with speech, motion and face.
struct ScenarioTurn {
  /// What the user says (shown as a subtitle before the robot answers); may be empty.
  std::string user_text;
  /// What the robot says (synthesised by the runner); may be empty.
  std::string speech_text;
  MotionSource motion;
  /// Blendshape file for the head (Live Link Face CSV, plain blendshape CSV or JSON; see
  /// core/face/blendshape_track.h), resolved; empty for none.
  std::string face_csv;
  /// The face track's length (s), first to last frame; 0 without one.
  double face_duration_s = 0.0;
  std::string location;
};

/// Turn-timing parameters (scenario key `timing`).
struct TurnTiming {
  /// Standing still before the first turn and after the last (s).
  double lead_in_s = 0.5;
  double tail_s = 0.5;
  /// Pause between the end of one turn and the start of the next (s).
  double gap_s = 0.5;
  /// Speaking rate for speech-length estimates, words per minute (espeak-ng's default).
  double words_per_minute = 175.0;
  /// Reading pause after the user's line before the robot answers (s).
  double response_delay_s = 0.3;
};

/// What the runner does with a motion that fails the safety gate.
enum class OnViolation { kSkip, kRenderWithViolations };

/// A scenario file (scenarios/*.yaml, schema in scenarios/README.md) as loaded and checked.
struct Scenario {
  /// The file it came from.
  std::string path;
  std::string name;
  std::string description;
  /// Robots in the scene: "humanoid58", "bionic_head25" or both (the head on the humanoid's
  /// neck), and their URDF paths (empty when not in the scene).
  std::vector<std::string> robots;
  std::string body_urdf;
  std::string head_urdf;
  std::uint64_t random_seed = 0;
  /// Total length (s) when the file gives one: the timeline is padded with standing to it.
  std::optional<double> duration_s;
  /// Body-track sample rate (Hz) and video frame rate (frames/s).
  double control_hz = 100.0;
  double render_fps = 30.0;
  CameraSpec camera;
  /// Video size in pixels (even numbers, as H.264 needs).
  int width = 640;
  int height = 480;
  FeedbackCondition condition = FeedbackCondition::kDMVF;
  /// Safety checks to run (empty: all).
  std::vector<std::string> checks;
  OnViolation on_violation = OnViolation::kSkip;
  /// Output folder (relative paths are relative to the working directory).
  std::string output_dir;
  TurnTiming timing;
  std::vector<ScenarioTurn> turns;
  /// The clip folder the clip names were checked against.
  std::string clip_dir;
};

/// Options of LoadScenario.
struct ScenarioLoadOptions {
  /// Where robots (robots/NAME/NAME.urdf) and clips (motions/clips) are found.
  std::string asset_dir = REHEARSE_ASSET_DIR;
  /// Names a `checks` list may use; empty: not checked here.
  std::vector<std::string> known_checks;
};

/// Reads and checks a scenario: unknown keys, wrong types, out-of-range values, unknown
/// robots, conditions, camera presets, clips or checks, and missing files (motion, face CSV,
/// robot URDF) are refused with std::runtime_error "FILE:LINE: key 'PATH': what was expected,
/// what was found". Motion files are read (CSV/JSON trajectories, .npy/.bvh human motion) so
/// a malformed one is refused here too; so are face tracks (core::ReadBlendshapes, with Live
/// Link Face timecodes at the rate the file implies), whose length is kept.
Scenario LoadScenario(const std::string& path, const ScenarioLoadOptions& options = {});

}  // namespace rehearse::core
