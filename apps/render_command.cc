// `rehearse render`: a joint trajectory → MP4 (with optional speech) and/or a PNG still.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <regex>
#include <stdexcept>
#include <string>

#include "apps/commands.h"
#include "apps/render_support.h"
#include "apps/robot_options.h"
#include "core/trajectory/joint_trajectory.h"
#include "sim/link_hulls.h"
#include "sim/render/renderer.h"
#include "sim/render/trajectory_sampler.h"
#include "sim/speech/speech_synth.h"
#include "sim/speech/wav_file.h"
#include "sim/video/png.h"
#include "sim/video/render_video.h"

namespace rehearse::apps {
namespace {

struct RenderArgs {
  std::string motion;
  std::string robot = DefaultRobotPath();
  RobotFlags robot_flags;
  bool ignore_unknown_joints = false;
  std::string output;
  std::string camera = "front";
  std::string size = "640x480";
  double fps = 30.0;
  std::string say;
  std::string voice = "en";
  std::string speech_wav;
  std::vector<std::string> still;
  bool no_shadows = false;
  int msaa = 0;
  int crf = 20;
  std::string preset = "veryfast";
  bool no_overlay = false;
  bool no_progress = false;
};

// "640x480" → (640, 480); throws naming the flag.
std::pair<int, int> ParseSize(const std::string& text) {
  static const std::regex pattern(R"((\d{1,5})x(\d{1,5}))");
  std::smatch match;
  if (!std::regex_match(text, match, pattern)) {
    throw std::invalid_argument("--size: expected WIDTHxHEIGHT (e.g. 640x480), found '" + text +
                                "'");
  }
  const int width = std::stoi(match[1]);
  const int height = std::stoi(match[2]);
  if (width < 16 || height < 16 || width > 8192 || height > 8192 || width % 2 || height % 2) {
    throw std::invalid_argument("--size: width and height must be even, from 16 to 8192, found '" +
                                text + "'");
  }
  return {width, height};
}

int RunRender(const RenderArgs& args) {
  if (args.output.empty() && args.still.empty()) {
    throw std::invalid_argument("nothing to write: give -o OUT.mp4 and/or --still T OUT.png");
  }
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
  const auto [width, height] = ParseSize(args.size);
  const sim::CameraPreset preset = [&] {
    try {
      return sim::ParseCameraPreset(args.camera);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("--camera: ") + e.what());
    }
  }();

  const core::LoadedRobot loaded = args.robot_flags.Load(args.robot);
  const core::RobotModel& model = *loaded.model;
  core::BindOptions bind;
  bind.ignore_unknown_joints = args.ignore_unknown_joints;
  core::BoundTrajectory motion =
      core::BindTrajectory(core::ReadTrajectory(args.motion), model, bind);
  // Without a base trajectory the robot stands where it is, feet on the floor, as the safety
  // gate sees it.
  const sim::LinkHulls hulls(model);
  std::vector<Eigen::Isometry3d> bases =
      sim::MotionBasePoses(model, hulls, sim::FindFootLinks(model, hulls, {}), motion);
  const sim::TrajectorySampler sampler(motion, std::move(bases));

  std::optional<sim::SpeechAudio> speech;
  if (!args.say.empty()) {
    sim::SpeechOptions options;
    options.voice = args.voice;
    speech = sim::SynthesizeSpeech(args.say, options);
    if (!args.speech_wav.empty()) {
      sim::WriteWav(args.speech_wav, speech->samples, speech->sample_rate_hz);
    }
  } else if (!args.speech_wav.empty()) {
    throw std::invalid_argument("--speech-wav needs --say TEXT");
  }

  // The video covers the motion (from t = 0) and the speech, whichever is longer.
  const double motion_end_s = std::max(0.0, sampler.end_s());
  const double duration_s = std::max(motion_end_s, speech ? speech->duration_s() : 0.0);
  const int num_frames = std::max(1, static_cast<int>(std::floor(duration_s * args.fps)) + 1);

  const auto frame_at = [&](double t_s) {
    sim::FrameContent content;
    const sim::SampledPose pose = sampler.At(t_s);
    sim::SceneRobot robot;
    robot.model = &model;
    robot.q = pose.q;
    robot.X_world_root = pose.X_world_root;
    content.scene.push_back(std::move(robot));
    if (!args.no_overlay) {
      content.overlay.time_s = t_s;
      if (speech && t_s <= speech->duration_s()) content.overlay.subtitle = args.say;
    }
    return content;
  };

  // One camera for the whole clip, framed on everything the robot reaches.
  const sim::Camera camera = FramedCamera(
      preset, [&](double t_s) { return frame_at(t_s).scene; }, num_frames, args.fps, duration_s,
      static_cast<double>(width) / height);

  sim::RenderOptions render_options;
  render_options.width = width;
  render_options.height = height;
  render_options.shadows = !args.no_shadows;
  render_options.msaa_samples = args.msaa;
  sim::Renderer renderer(render_options);

  if (still_time) {
    const std::string& path = args.still.size() > 1 ? args.still[1] : std::string("still.png");
    const sim::FrameContent content = frame_at(*still_time);
    sim::WritePng(renderer.Render(content.scene, camera, content.overlay), path);
    std::printf("%s: still at %.2f s -> %s\n", args.motion.c_str(), *still_time, path.c_str());
  }
  if (args.output.empty()) return 0;

  sim::VideoOptions video;
  video.width = width;
  video.height = height;
  video.fps = args.fps;
  video.crf = args.crf;
  video.preset = args.preset;
  if (speech) video.audio = sim::AudioClip{speech->sample_rate_hz, speech->samples};
  sim::VideoWriter writer(args.output, video);
  ProgressBar progress("rendering", "frames", !args.no_progress && StderrIsTerminal());
  progress.Update(0, num_frames);
  const sim::RenderVideoStats stats = sim::RenderVideo(
      [&](int, double t_s) { return frame_at(t_s); }, num_frames, camera, &renderer, &writer,
      [&](int done, int total) { progress.Update(done, total); });
  progress.Finish();
  std::printf("%s: %d frames at %g fps (%.2f s), %dx%d, camera %s%s -> %s\n", args.motion.c_str(),
              stats.frames, args.fps, stats.frames / args.fps, width, height, args.camera.c_str(),
              speech
                  ? (", speech " + std::to_string(speech->duration_s()).substr(0, 4) + " s").c_str()
                  : "",
              args.output.c_str());
  std::printf("took %.2f s: render %.2f s, encode %.2f s (%.0f frames/s)\n", stats.total_s,
              stats.render_s, stats.encode_s, stats.frames / stats.total_s);
  if (!args.speech_wav.empty()) std::printf("speech -> %s\n", args.speech_wav.c_str());
  return 0;
}

}  // namespace

void AddRenderCommand(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* command = app.add_subcommand(
      "render",
      "Render a joint trajectory off-screen (OSMesa) to an H.264 MP4, optionally with espeak-ng "
      "speech as its audio track and subtitle, and/or a PNG still of one instant");
  command->add_option("MOTION", args->motion, "Joint trajectory (.csv or .json)")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_option("-o,--output", args->output, "MP4 to write");
  command->add_option("--robot", args->robot, "Robot URDF")->default_str(args->robot);
  args->robot_flags.Add(command);
  command->add_flag("--ignore-unknown-joints", args->ignore_unknown_joints,
                    "Drop motion columns the robot does not have instead of refusing them");
  command->add_option("--camera", args->camera, "front, three_quarter or face_closeup")
      ->default_str("front");
  command->add_option("--size", args->size, "Picture size WIDTHxHEIGHT (even numbers)")
      ->default_str("640x480");
  command->add_option("--fps", args->fps, "Video frame rate")
      ->default_val(30.0)
      ->check(CLI::Range(1.0, 240.0));
  command->add_option("--say", args->say, "Text the robot speaks (espeak-ng), shown as subtitle");
  command->add_option("--voice", args->voice, "espeak-ng voice")->default_str("en");
  command->add_option("--speech-wav", args->speech_wav, "Also write the speech as a WAV file");
  command
      ->add_option("--still", args->still,
                   "Write a PNG of the frame at time T (s): --still T OUT.png")
      ->expected(2);
  command->add_flag("--no-shadows", args->no_shadows, "Draw without the shadow map");
  command->add_option("--msaa", args->msaa, "Multisample anti-aliasing: 0, 2, 4 or 8")
      ->default_val(0)
      ->check(CLI::IsMember({0, 2, 4, 8}));
  command->add_option("--crf", args->crf, "libx264 quality (0 lossless .. 51)")
      ->default_val(20)
      ->check(CLI::Range(0, 51));
  command->add_option("--preset", args->preset, "libx264 preset")->default_str("veryfast");
  command->add_flag("--no-overlay", args->no_overlay, "No time or subtitle text on the frames");
  command->add_flag("--no-progress", args->no_progress, "Never draw the progress bar");
  command->callback([args] {
    SetSelected([args] { return ReportErrors([args] { return RunRender(*args); }); });
  });
}

}  // namespace rehearse::apps
