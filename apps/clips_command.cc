// `rehearse clips`: lists the built-in gesture clips, samples them to CSV, shows where the
// hands go at each keyframe.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "apps/commands.h"
#include "apps/robot_options.h"
#include "core/behaviour/clip.h"
#include "core/robot/kinematics.h"

namespace rehearse::apps {
namespace {

struct ClipsArgs {
  std::string name;
  std::string output;
  double fps = 30.0;
  bool list = false;
  bool all = false;
  bool show = false;
  std::string dir = core::DefaultClipDir();
  std::string robot = DefaultRobotPath();
  RobotFlags robot_flags;
};

void PrintList(const core::ClipLibrary& library) {
  std::printf("%-16s %10s %10s  %s\n", "clip", "duration s", "keyframes", "description");
  for (const core::Clip& clip : library.clips()) {
    std::printf("%-16s %10.2f %10zu  %s\n", clip.name.c_str(), clip.duration_s,
                clip.keyframes.size(), clip.description.c_str());
  }
  std::printf("%zu clip(s) in %s\n", library.clips().size(), library.dir().c_str());
}

// Where the hands and the head are at each keyframe, with the robot standing at the origin:
// the authoring check that a gesture goes where its name says.
void PrintKeyframes(const core::Clip& clip, const core::RobotModel& model) {
  const core::ClipCurve curve(clip, model);
  Eigen::Isometry3d X_world_root = Eigen::Isometry3d::Identity();
  X_world_root.translation() = Eigen::Vector3d(0.0, 0.0, 0.93);
  const int right = model.FindMarker("right_hand");
  const int left = model.FindMarker("left_hand");
  const int head = model.FindMarker("head");
  std::printf(
      "%s: %s\nworld positions (m; x forward, y left, z up; robot standing at the "
      "origin)\n",
      clip.name.c_str(), clip.description.c_str());
  std::printf("%8s  %-23s %-23s %-23s\n", "t s", "right_hand", "left_hand", "head");
  auto cell = [&](const std::vector<Eigen::Isometry3d>& poses, int marker) {
    if (marker < 0) return std::string("-");
    const Eigen::Vector3d p = core::MarkerPosition(model, poses, marker);
    char buffer[64];
    std::snprintf(buffer, sizeof(buffer), "%6.3f %6.3f %6.3f", p.x(), p.y(), p.z());
    return std::string(buffer);
  };
  std::vector<double> times{0.0};
  for (const core::ClipKeyframe& key : clip.keyframes) times.push_back(key.time_s);
  times.push_back(clip.duration_s);
  for (double t : times) {
    const auto poses = core::ForwardKinematics(model, X_world_root, curve.Pose(t));
    std::printf("%8.3f  %-23s %-23s %-23s\n", t, cell(poses, right).c_str(),
                cell(poses, left).c_str(), cell(poses, head).c_str());
  }
}

int RunClips(const ClipsArgs& args) {
  const core::ClipLibrary library(args.dir);
  if (args.list || (args.name.empty() && !args.all)) {
    PrintList(library);
    return 0;
  }
  if (!args.name.empty() && args.all) {
    std::cerr << "rehearse clips: give a clip NAME or --all, not both\n";
    return 2;
  }
  const core::LoadedRobot loaded = args.robot_flags.Load(args.robot);
  const core::RobotModel& model = *loaded.model;
  if (args.all) {
    if (args.output.empty()) {
      std::cerr << "rehearse clips --all: give the output folder with -o DIR\n";
      return 2;
    }
    std::filesystem::create_directories(args.output);
    for (const core::Clip& clip : library.clips()) {
      const std::string path = args.output + "/" + clip.name + ".csv";
      const core::JointTrajectory trajectory = core::SampleClip(clip, model, args.fps);
      core::WriteTrajectoryCsv(trajectory, path);
      std::printf("%-16s %4d frames at %g fps -> %s\n", clip.name.c_str(), trajectory.num_frames(),
                  args.fps, path.c_str());
    }
    return 0;
  }
  const core::Clip& clip = library.Get(args.name);
  if (args.show) PrintKeyframes(clip, model);
  if (!args.output.empty()) {
    const core::JointTrajectory trajectory = core::SampleClip(clip, model, args.fps);
    core::WriteTrajectoryCsv(trajectory, args.output);
    std::printf("%s: %d frames at %g fps (%.2f s) -> %s\n", clip.name.c_str(),
                trajectory.num_frames(), args.fps, trajectory.duration_s(), args.output.c_str());
  } else if (!args.show) {
    std::cerr << "rehearse clips " << args.name << ": give -o OUT.csv and/or --show\n";
    return 2;
  }
  return 0;
}

}  // namespace

void AddClipsCommand(CLI::App& app) {
  auto args = std::make_shared<ClipsArgs>();
  CLI::App* command = app.add_subcommand(
      "clips",
      "List the built-in gesture clips (no arguments or --list), sample one to CSV "
      "(NAME -o OUT.csv), all of them (--all -o DIR), or show where the hands go (NAME --show).");
  command->add_option("NAME", args->name, "Clip name (see --list)");
  command->add_flag("--list", args->list, "List the clips with their durations (the default)");
  command->add_flag("--all", args->all, "Sample every clip into the folder given by -o");
  command->add_flag("--show", args->show,
                    "Print hand and head positions at each keyframe (forward kinematics)");
  command->add_option("-o,--output", args->output, "Output CSV (or folder with --all)");
  command->add_option("--fps", args->fps, "Sampling rate (frames/s)")
      ->default_str("30")
      ->check(CLI::PositiveNumber);
  command->add_option("--clips-dir", args->dir, "Folder of clip files")->default_str(args->dir);
  command->add_option("--robot", args->robot, "Robot URDF")->default_str(args->robot);
  args->robot_flags.Add(command);
  command->callback(
      [args] { SetSelected([args] { return ReportErrors([args] { return RunClips(*args); }); }); });
}

}  // namespace rehearse::apps
