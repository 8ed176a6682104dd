// Frames per second of the per-frame upper-body IK (core::UpperBodyIk::Solve) on a smooth 10-s,
// 30-fps conversational gesture whose marker targets come from humanoid58's own kinematics,
// each frame warm-started from the previous one (the GA-off path; target: at least 1,000
// frames/s per core), and of the IK followed by the genetic local search
// (core::GeneticLocalSearch, retarget.yaml defaults), on those reachable targets (the search
// stops at once when the IK meets the thresholds) and on targets moved off by a few centimetres
// (every frame runs the full search: its worst-case cost).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>

#include "core/motion/genetic_search.h"
#include "core/motion/upper_body_ik.h"
#include "core/robot/kinematics.h"
#include "core/robot/urdf_loader.h"

namespace {

using namespace rehearse;

const core::RobotModel& Humanoid() {
  static const auto loaded =
      core::LoadRobotModel(std::string(REHEARSE_ASSET_DIR) + "/robots/humanoid58/humanoid58.urdf");
  return *loaded.model;
}

struct Frame {
  std::vector<core::MarkerTarget> markers;
  std::vector<core::OrientationTarget> orientations;
};

// 301 frames: both arms gesture, the head turns and nods, the waist sways.
const std::vector<Frame>& TenSecondClip() {
  static const std::vector<Frame> frames = [] {
    const core::RobotModel& model = Humanoid();
    std::vector<int> markers;
    for (const char* name :
         {"torso", "neck", "head", "left_shoulder", "right_shoulder", "left_elbow", "right_elbow",
          "left_wrist", "right_wrist", "left_hand", "right_hand"}) {
      markers.push_back(model.FindMarker(name));
    }
    const std::vector<int> oriented_links = {model.FindLink("head_pitch_link"),
                                             model.FindLink("left_wrist_pitch_link"),
                                             model.FindLink("right_wrist_pitch_link")};
    std::vector<Frame> clip;
    std::vector<Eigen::Isometry3d> X_world_link;
    for (int f = 0; f <= 300; ++f) {
      const double t = f / 30.0;
      const double s = std::sin(2 * M_PI * 0.4 * t);
      const double c = std::cos(2 * M_PI * 0.25 * t);
      Eigen::VectorXd q = model.default_positions();
      auto set = [&](const char* joint, double value) { q[model.FindPosition(joint)] = value; };
      set("waist_yaw_joint", 0.15 * s);
      set("waist_pitch_joint", 0.1 + 0.05 * c);
      set("head_yaw_joint", 0.4 * s);
      set("head_pitch_joint", 0.15 * c);
      set("right_shoulder_pitch_joint", -0.6 - 0.4 * s);
      set("right_shoulder_roll_joint", -0.3 - 0.2 * c);
      set("right_shoulder_yaw_joint", 0.3 * c);
      set("right_elbow_pitch_joint", -1.0 + 0.4 * s);
      set("right_wrist_yaw_joint", 0.5 * s);
      set("right_wrist_roll_joint", 0.2 * c);
      set("left_shoulder_pitch_joint", -0.3 + 0.3 * c);
      set("left_shoulder_roll_joint", 0.3 + 0.2 * s);
      set("left_elbow_pitch_joint", -0.8 - 0.3 * c);
      set("left_wrist_pitch_joint", 0.3 * s);
      core::ForwardKinematics(model, Eigen::Isometry3d::Identity(), q, &X_world_link);
      Frame frame;
      for (const int marker : markers) {
        frame.markers.push_back({marker, core::MarkerPosition(model, X_world_link, marker), 1.0});
      }
      for (const int link : oriented_links) {
        frame.orientations.push_back(
            {link, Eigen::Quaterniond(X_world_link[static_cast<size_t>(link)].linear()), 0.3});
      }
      clip.push_back(std::move(frame));
    }
    return clip;
  }();
  return frames;
}

// Retargets the whole clip per benchmark iteration; items/s is frames/s.
void RetargetClip(benchmark::State& state, bool with_orientations) {
  const core::UpperBodyIk ik(Humanoid(), core::IkOptions{});
  const std::vector<Frame>& clip = TenSecondClip();
  const std::vector<core::OrientationTarget> none;
  double worst_rms_m = 0.0;
  double iterations = 0.0;
  for (auto _ : state) {
    Eigen::VectorXd q = Humanoid().default_positions();
    for (const Frame& frame : clip) {
      const core::IkResult result = ik.Solve(Eigen::Isometry3d::Identity(), frame.markers,
                                             with_orientations ? frame.orientations : none, q, q);
      q = result.q;
      worst_rms_m = std::max(worst_rms_m, result.rms_error_m);
      iterations += result.iterations;
    }
    benchmark::DoNotOptimize(q.data());
  }
  const auto frames = static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(clip.size());
  state.SetItemsProcessed(frames);
  state.counters["worst_rms_mm"] = 1000.0 * worst_rms_m;
  state.counters["iterations_per_frame"] = iterations / static_cast<double>(frames);
}

// IK then genetic search per frame; `offset_m` moves the wrist and elbow targets off the robot's
// reach so the search has work to do.
void RetargetClipWithGa(benchmark::State& state, double offset_m) {
  const core::UpperBodyIk ik(Humanoid(), core::IkOptions{});
  const core::GeneticLocalSearch ga(Humanoid(), core::GaOptions{});
  std::vector<Frame> clip = TenSecondClip();
  for (Frame& frame : clip) {
    for (size_t m = 5; m < frame.markers.size(); ++m) {
      frame.markers[m].p_world += Eigen::Vector3d(0.0, offset_m, -offset_m);
    }
  }
  double f_before = 0.0;
  double f_after = 0.0;
  double evaluations = 0.0;
  for (auto _ : state) {
    Eigen::VectorXd q = Humanoid().default_positions();
    for (size_t i = 0; i < clip.size(); ++i) {
      const core::IkResult solved =
          ik.Solve(Eigen::Isometry3d::Identity(), clip[i].markers, {}, q, q);
      const Eigen::VectorXd q_previous = q;
      const core::GaFrameResult refined =
          ga.Refine(Eigen::Isometry3d::Identity(), clip[i].markers, {}, solved.q,
                    i > 0 ? &q_previous : nullptr, 1.0 / 30.0, i + 1);
      q = refined.q;
      f_before += refined.f_before.front();
      f_after += refined.f_after.back();
      evaluations += refined.evaluations;
    }
    benchmark::DoNotOptimize(q.data());
  }
  const auto frames = static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(clip.size());
  state.SetItemsProcessed(frames);
  state.counters["f_ik"] = f_before / static_cast<double>(frames);
  state.counters["f_ga"] = f_after / static_cast<double>(frames);
  state.counters["evaluations_per_frame"] = evaluations / static_cast<double>(frames);
}

void BM_RetargetMarkers(benchmark::State& state) { RetargetClip(state, false); }
void BM_RetargetMarkersWithGaReachable(benchmark::State& state) { RetargetClipWithGa(state, 0.0); }
void BM_RetargetMarkersWithGaOffTargets(benchmark::State& state) {
  RetargetClipWithGa(state, 0.03);
}
void BM_RetargetMarkersAndOrientations(benchmark::State& state) { RetargetClip(state, true); }

}  // namespace

BENCHMARK(BM_RetargetMarkers)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RetargetMarkersAndOrientations)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RetargetMarkersWithGaReachable)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RetargetMarkersWithGaOffTargets)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
