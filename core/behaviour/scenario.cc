#include "core/behaviour/scenario.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>

#include "core/behaviour/yaml_input.h"
#include "core/face/blendshape_track.h"
#include "core/motion/retarget.h"

namespace rehearse::core {
namespace {

namespace fs = std::filesystem;

const char* const kRobotNames[] = {"humanoid58", "bionic_head25"};

std::string Location(const YamlAt& at, const YAML::Node& node) {
  return at.file + ":" + std::to_string(node.Mark().line + 1) + ": key '" + at.key + "'";
}

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// A path written in the scenario, relative to the scenario's folder unless absolute; it must
// name an existing file.
std::string ResolveFile(const YamlAt& at, const YAML::Node& node, const std::string& scenario) {
  const std::string written = YamlString(at, node);
  if (written.empty()) YamlFail(at, node, "expected a file path, found ''");
  fs::path p(written);
  if (p.is_relative()) p = fs::path(scenario).parent_path() / p;
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) {
    YamlFail(at, node, "file '" + p.string() + "' does not exist");
  }
  return p.lexically_normal().string();
}

std::vector<double> ReadVector(const YamlAt& at, const YAML::Node& node, size_t size) {
  if (!node.IsSequence() || node.size() != size) {
    YamlFail(at, node,
             "expected a list of " + std::to_string(size) + " numbers, found " + YamlFound(node));
  }
  std::vector<double> v;
  for (size_t i = 0; i < size; ++i) v.push_back(YamlNumber(at.Item(i), node[i]));
  return v;
}

CameraSpec ReadCamera(const YamlAt& at, const YAML::Node& node) {
  CameraSpec camera;
  if (node.IsScalar()) {
    const std::string preset = node.Scalar();
    if (preset == "front") {
      camera.preset = CameraSpec::Preset::kFront;
    } else if (preset == "three_quarter") {
      camera.preset = CameraSpec::Preset::kThreeQuarter;
    } else if (preset == "face_closeup") {
      camera.preset = CameraSpec::Preset::kFaceCloseup;
    } else {
      YamlFail(at, node,
               "expected a preset (front, three_quarter, face_closeup) or a map {position, "
               "target, fov_deg}, found '" +
                   preset + "'");
    }
    return camera;
  }
  YamlCheckMap(at, node, {"position", "target", "fov_deg"});
  for (const char* required : {"position", "target"}) {
    if (!node[required]) YamlFail(at.Child(required), node, "missing (required)");
  }
  camera.preset = CameraSpec::Preset::kCustom;
  const std::vector<double> p = ReadVector(at.Child("position"), node["position"], 3);
  const std::vector<double> t = ReadVector(at.Child("target"), node["target"], 3);
  camera.position_m = Eigen::Vector3d(p[0], p[1], p[2]);
  camera.target_m = Eigen::Vector3d(t[0], t[1], t[2]);
  if ((camera.position_m - camera.target_m).norm() < 1e-6) {
    YamlFail(at.Child("target"), node["target"], "the camera cannot look at its own position");
  }
  if (node["fov_deg"]) {
    camera.fov_deg = YamlPositiveNumber(at.Child("fov_deg"), node["fov_deg"]);
    if (camera.fov_deg >= 170.0) {
      YamlFail(at.Child("fov_deg"), node["fov_deg"], "expected a field of view under 170 degrees");
    }
  }
  return camera;
}

// Reads the motion file enough to refuse a malformed one now rather than at run time.
void CheckMotionFile(const YamlAt& at, const YAML::Node& node, const std::string& file) {
  const std::string ext = Lower(fs::path(file).extension().string());
  try {
    if (ext == ".csv" || ext == ".json") {
      (void)ReadTrajectory(file);
    } else if (ext == ".npy" || ext == ".bvh") {
      (void)ReadHumanMotion(file);
    } else {
      YamlFail(at, node,
               "expected a .csv or .json joint trajectory or a .npy or .bvh human "
               "motion, found '" +
                   fs::path(file).filename().string() + "'");
    }
  } catch (const std::runtime_error& e) {
    if (std::string(e.what()).rfind(at.file, 0) == 0) throw;
    YamlFail(at, node, e.what());
  }
}

MotionSource ReadMotion(const YamlAt& at, const YAML::Node& node, const Scenario& scenario,
                        const ClipLibrary& library) {
  MotionSource motion;
  motion.location = Location(at, node);
  if (node.IsScalar() && node.Scalar() == "none") return motion;
  if (!node.IsMap()) {
    YamlFail(at, node,
             "expected none or a map with one of clip, clips, file; found " + YamlFound(node));
  }
  YamlCheckMap(at, node, {"clip", "clips", "file"});
  if (node.size() != 1) {
    YamlFail(at, node,
             "expected exactly one of clip, clips, file; found " + std::to_string(node.size()) +
                 " keys");
  }
  auto check_clip = [&](const YamlAt& clip_at, const YAML::Node& clip_node) {
    const std::string name = YamlString(clip_at, clip_node);
    if (library.Find(name) == nullptr) {
      YamlFail(clip_at, clip_node,
               "unknown clip '" + name + "' (built-in clips: " + library.NameList() + ")");
    }
    return name;
  };
  if (node["clip"]) {
    motion.kind = MotionSource::Kind::kClip;
    motion.clip = check_clip(at.Child("clip"), node["clip"]);
  } else if (node["clips"]) {
    motion.kind = MotionSource::Kind::kClips;
    const YamlAt list_at = at.Child("clips");
    const YAML::Node list = node["clips"];
    if (!list.IsSequence() || list.size() == 0) {
      YamlFail(list_at, list,
               "expected a non-empty list of {clip, start_s}, found " + YamlFound(list));
    }
    for (size_t i = 0; i < list.size(); ++i) {
      const YamlAt item_at = list_at.Item(i);
      YamlCheckMap(item_at, list[i], {"clip", "start_s"});
      for (const char* required : {"clip", "start_s"}) {
        if (!list[i][required]) YamlFail(item_at.Child(required), list[i], "missing (required)");
      }
      ClipPlacement placement;
      placement.clip = check_clip(item_at.Child("clip"), list[i]["clip"]);
      placement.start_s = YamlNumber(item_at.Child("start_s"), list[i]["start_s"]);
      if (placement.start_s < 0.0) {
        YamlFail(item_at.Child("start_s"), list[i]["start_s"],
                 "expected a time ≥ 0 s, found " + YamlFound(list[i]["start_s"]));
      }
      placement.location = Location(item_at, list[i]);
      motion.clips.push_back(placement);
    }
    // Refuse what ComposeClips would refuse at run time (three clips at once).
    CheckClipPlacements(motion.clips, library);
  } else {
    motion.kind = MotionSource::Kind::kFile;
    motion.file = ResolveFile(at.Child("file"), node["file"], scenario.path);
    CheckMotionFile(at.Child("file"), node["file"], motion.file);
  }
  return motion;
}

// Reads the face track as the face stage will (Live Link Face timecodes at the rate the file
// implies), so a malformed file is refused at load, naming the key; returns its length (s).
double ReadFaceTrackLength(const YamlAt& at, const YAML::Node& node, const std::string& file) {
  BlendshapeReadOptions read;
  read.timecode_fps = kDetectTimecodeFps;
  BlendshapeTrack track;
  try {
    track = ReadBlendshapes(file, read);
  } catch (const std::exception& e) {
    YamlFail(at, node, std::string("face track: ") + e.what());
  }
  return track.times_s.back() - track.times_s.front();
}

}  // namespace

std::string_view FeedbackConditionName(FeedbackCondition condition) {
  switch (condition) {
    case FeedbackCondition::kVF:
      return "VF";
    case FeedbackCondition::kMF:
      return "MF";
    case FeedbackCondition::kDMVF:
      return "DMVF";
    case FeedbackCondition::kGMVF:
      return "GMVF";
    case FeedbackCondition::kFMVF:
      return "FMVF";
  }
  return "?";
}

bool ConditionHasSpeech(FeedbackCondition condition) { return condition != FeedbackCondition::kMF; }

bool ConditionHasMotion(FeedbackCondition condition) { return condition != FeedbackCondition::kVF; }

std::string_view CameraPresetName(CameraSpec::Preset preset) {
  switch (preset) {
    case CameraSpec::Preset::kFront:
      return "front";
    case CameraSpec::Preset::kThreeQuarter:
      return "three_quarter";
    case CameraSpec::Preset::kFaceCloseup:
      return "face_closeup";
    case CameraSpec::Preset::kCustom:
      return "custom";
  }
  return "?";
}

Scenario LoadScenario(const std::string& path, const ScenarioLoadOptions& options) {
  const YAML::Node root = LoadYamlFile(path, "scenario");
  const YamlAt top{path, ""};
  if (!root.IsMap()) {
    throw std::runtime_error(
        path + ": expected a scenario (a map with robots, turns, ...), found " + YamlFound(root));
  }
  YamlCheckMap(top, root,
               {"name", "description", "robots", "random_seed", "duration_s", "rates", "camera",
                "resolution", "condition", "checks", "on_violation", "output", "timing", "turns"});
  for (const char* required : {"robots", "turns"}) {
    if (!root[required]) YamlFail(top.Child(required), root, "missing (required)");
  }
  Scenario s;
  s.path = path;
  s.name = fs::path(path).stem().string();
  if (root["name"]) s.name = YamlString(top.Child("name"), root["name"]);
  if (root["description"]) {
    s.description = YamlString(top.Child("description"), root["description"]);
  }

  // Robots.
  {
    const YamlAt at = top.Child("robots");
    const YAML::Node robots = root["robots"];
    if (!robots.IsSequence() || robots.size() == 0) {
      YamlFail(at, robots,
               "expected a list: [humanoid58], [bionic_head25] or [humanoid58, "
               "bionic_head25]; found " +
                   YamlFound(robots));
    }
    for (size_t i = 0; i < robots.size(); ++i) {
      const std::string name = YamlString(at.Item(i), robots[i]);
      if (std::find(std::begin(kRobotNames), std::end(kRobotNames), name) ==
          std::end(kRobotNames)) {
        YamlFail(at.Item(i), robots[i],
                 "unknown robot '" + name + "' (expected humanoid58 or bionic_head25)");
      }
      if (std::find(s.robots.begin(), s.robots.end(), name) != s.robots.end()) {
        YamlFail(at.Item(i), robots[i], "robot '" + name + "' listed twice");
      }
      const std::string urdf = options.asset_dir + "/robots/" + name + "/" + name + ".urdf";
      std::error_code ec;
      if (!fs::is_regular_file(urdf, ec)) {
        YamlFail(at.Item(i), robots[i], "robot '" + name + "': file '" + urdf + "' does not exist");
      }
      (name == "humanoid58" ? s.body_urdf : s.head_urdf) = urdf;
      s.robots.push_back(name);
    }
  }

  if (root["random_seed"]) {
    const long long seed = YamlInteger(top.Child("random_seed"), root["random_seed"]);
    if (seed < 0) {
      YamlFail(top.Child("random_seed"), root["random_seed"], "expected an integer ≥ 0");
    }
    s.random_seed = static_cast<std::uint64_t>(seed);
  }
  if (root["duration_s"]) {
    s.duration_s = YamlPositiveNumber(top.Child("duration_s"), root["duration_s"]);
  }
  if (root["rates"]) {
    const YamlAt at = top.Child("rates");
    YamlCheckMap(at, root["rates"], {"control_hz", "render_fps"});
    if (root["rates"]["control_hz"]) {
      s.control_hz = YamlPositiveNumber(at.Child("control_hz"), root["rates"]["control_hz"]);
    }
    if (root["rates"]["render_fps"]) {
      s.render_fps = YamlPositiveNumber(at.Child("render_fps"), root["rates"]["render_fps"]);
    }
  }
  if (root["camera"]) s.camera = ReadCamera(top.Child("camera"), root["camera"]);
  if (root["resolution"]) {
    const YamlAt at = top.Child("resolution");
    const YAML::Node node = root["resolution"];
    if (!node.IsSequence() || node.size() != 2) {
      YamlFail(at, node, "expected [width, height] in pixels, found " + YamlFound(node));
    }
    int size[2] = {0, 0};
    for (size_t i = 0; i < 2; ++i) {
      const long long v = YamlInteger(at.Item(i), node[i]);
      if (v < 16 || v > 7680 || v % 2 != 0) {
        YamlFail(at.Item(i), node[i],
                 "expected an even number of pixels from 16 to 7680, found " + YamlFound(node[i]));
      }
      size[i] = static_cast<int>(v);
    }
    s.width = size[0];
    s.height = size[1];
  }
  if (root["condition"]) {
    const YamlAt at = top.Child("condition");
    const std::string c = YamlString(at, root["condition"]);
    const FeedbackCondition all[] = {FeedbackCondition::kVF, FeedbackCondition::kMF,
                                     FeedbackCondition::kDMVF, FeedbackCondition::kGMVF,
                                     FeedbackCondition::kFMVF};
    bool found = false;
    for (FeedbackCondition f : all) {
      if (FeedbackConditionName(f) == c) {
        s.condition = f;
        found = true;
      }
    }
    if (!found) {
      YamlFail(at, root["condition"],
               "expected one of VF, MF, DMVF, GMVF, FMVF, found '" + c + "'");
    }
  }
  if (root["checks"]) {
    const YamlAt at = top.Child("checks");
    const YAML::Node node = root["checks"];
    if (node.IsScalar() && node.Scalar() == "all") {
      s.checks.clear();
    } else {
      if (!node.IsSequence() || node.size() == 0) {
        YamlFail(at, node,
                 "expected all or a non-empty list of check names, found " + YamlFound(node));
      }
      for (size_t i = 0; i < node.size(); ++i) {
        const std::string name = YamlString(at.Item(i), node[i]);
        if (!options.known_checks.empty() &&
            std::find(options.known_checks.begin(), options.known_checks.end(), name) ==
                options.known_checks.end()) {
          std::string known;
          for (const std::string& k : options.known_checks)
            known += (known.empty() ? "" : ", ") + k;
          YamlFail(at.Item(i), node[i],
                   "unknown check '" + name + "' (expected one of " + known + ")");
        }
        s.checks.push_back(name);
      }
    }
  }
  if (root["on_violation"]) {
    const YamlAt at = top.Child("on_violation");
    const std::string v = YamlString(at, root["on_violation"]);
    if (v == "skip") {
      s.on_violation = OnViolation::kSkip;
    } else if (v == "render_with_violations") {
      s.on_violation = OnViolation::kRenderWithViolations;
    } else {
      YamlFail(at, root["on_violation"],
               "expected skip or render_with_violations, found '" + v + "'");
    }
  }
  s.output_dir = "output/" + s.name;
  if (root["output"]) {
    s.output_dir = YamlString(top.Child("output"), root["output"]);
    if (s.output_dir.empty()) YamlFail(top.Child("output"), root["output"], "expected a folder");
  }
  if (root["timing"]) {
    const YamlAt at = top.Child("timing");
    const YAML::Node node = root["timing"];
    YamlCheckMap(at, node,
                 {"lead_in_s", "tail_s", "gap_s", "words_per_minute", "response_delay_s"});
    auto non_negative = [&](const char* key, double* target) {
      if (!node[key]) return;
      *target = YamlNumber(at.Child(key), node[key]);
      if (*target < 0.0) YamlFail(at.Child(key), node[key], "expected a time ≥ 0 s");
    };
    non_negative("lead_in_s", &s.timing.lead_in_s);
    non_negative("tail_s", &s.timing.tail_s);
    non_negative("gap_s", &s.timing.gap_s);
    non_negative("response_delay_s", &s.timing.response_delay_s);
    if (node["words_per_minute"]) {
      s.timing.words_per_minute =
          YamlPositiveNumber(at.Child("words_per_minute"), node["words_per_minute"]);
    }
  }

  // Turns.
  s.clip_dir = options.asset_dir + "/motions/clips";
  const ClipLibrary library(s.clip_dir);
  const bool has_body = !s.body_urdf.empty();
  const bool has_head = !s.head_urdf.empty();
  const YamlAt turns_at = top.Child("turns");
  const YAML::Node turns = root["turns"];
  if (!turns.IsSequence() || turns.size() == 0) {
    YamlFail(turns_at, turns, "expected a non-empty list of turns, found " + YamlFound(turns));
  }
  for (size_t i = 0; i < turns.size(); ++i) {
    const YamlAt at = turns_at.Item(i);
    const YAML::Node node = turns[i];
    YamlCheckMap(at, node, {"user", "speech", "motion", "face"});
    ScenarioTurn turn;
    turn.location = Location(at, node);
    if (node["user"]) turn.user_text = YamlString(at.Child("user"), node["user"]);
    if (node["speech"]) turn.speech_text = YamlString(at.Child("speech"), node["speech"]);
    if (node["motion"]) {
      turn.motion = ReadMotion(at.Child("motion"), node["motion"], s, library);
      if (turn.motion.kind != MotionSource::Kind::kNone) {
        if (!has_body) {
          YamlFail(at.Child("motion"), node["motion"], "a body motion needs humanoid58 in robots");
        }
        const bool from_file = turn.motion.kind == MotionSource::Kind::kFile;
        if (s.condition == FeedbackCondition::kFMVF && from_file) {
          YamlFail(at.Child("motion"), node["motion"],
                   "condition FMVF (fixed-gesture motion) takes built-in clips, not a motion "
                   "file");
        }
        if (s.condition == FeedbackCondition::kGMVF && !from_file) {
          YamlFail(at.Child("motion"), node["motion"],
                   "condition GMVF (generated motion) takes a motion file from the generator, "
                   "not built-in clips");
        }
      }
    }
    if (node["face"]) {
      const YamlAt face_at = at.Child("face");
      const YAML::Node face = node["face"];
      if (!(face.IsScalar() && face.Scalar() == "none")) {
        if (!face.IsMap()) {
          YamlFail(face_at, face,
                   "expected none or {blendshapes: FILE.csv}, found " + YamlFound(face));
        }
        YamlCheckMap(face_at, face, {"blendshapes"});
        if (!face["blendshapes"])
          YamlFail(face_at.Child("blendshapes"), face, "missing (required)");
        if (!has_head) YamlFail(face_at, face, "a face track needs bionic_head25 in robots");
        turn.face_csv = ResolveFile(face_at.Child("blendshapes"), face["blendshapes"], path);
        turn.face_duration_s =
            ReadFaceTrackLength(face_at.Child("blendshapes"), face["blendshapes"], turn.face_csv);
      }
    }
    if (turn.user_text.empty() && turn.speech_text.empty() &&
        turn.motion.kind == MotionSource::Kind::kNone && turn.face_csv.empty()) {
      YamlFail(at, node, "an empty turn: give at least one of user, speech, motion, face");
    }
    s.turns.push_back(std::move(turn));
  }
  return s;
}

}  // namespace rehearse::core
