#pragma once

#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "sim/render/camera.h"
#include "sim/render/scene.h"

namespace rehearse::apps {

/// Progress of one stage on stderr: a redrawn bar on a terminal, otherwise a plain line at
/// every quarter (so logs stay readable).
class ProgressBar {
 public:
  /// `label` names the stage ("render"); `unit` the things counted ("frames"). `enabled` false
  /// draws nothing at all.
  ProgressBar(std::string label, std::string unit, bool enabled = true);
  /// Shows `done` of `total`.
  void Update(long long done, long long total);
  /// Clears the bar on a terminal (the stage's summary line follows on stdout).
  void Finish();

 private:
  std::string label_;
  std::string unit_;
  bool enabled_ = true;
  bool tty_ = false;
  int last_quarter_ = -1;
  bool drawn_ = false;
};

/// True when stderr is a terminal.
bool StderrIsTerminal();

/// Seconds since `start` on the steady clock.
double SecondsSince(std::chrono::steady_clock::time_point start);

/// One camera for a whole video of `num_frames` frames at `fps`: `preset` framed on
/// everything the scene shows, the visual bounds of about 40 evenly spaced frames and of the
/// instant `end_s`, for a picture of width / height `aspect`. `scene_at(t)` gives the scene at
/// time t (s).
sim::Camera FramedCamera(sim::CameraPreset preset,
                         const std::function<std::vector<sim::SceneRobot>(double)>& scene_at,
                         int num_frames, double fps, double end_s, double aspect);

}  // namespace rehearse::apps
