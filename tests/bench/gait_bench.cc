// Frames per second of the gait modification's lower body on humanoid58, the part of
// core::Retarget after the upper body: core::RetimeBasePath and core::ApplyGaitCycle (footholds,
// leg IK per frame, the base least squares solved twice), on a 12-s, 30-fps motion — 1 s
// standing, 10 s walking a curve faster than the gait (so the path is re-timed), 1 s standing —
// and on 12 s of standing with swinging arms (standing balance alone).
#include <cmath>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include <Eigen/Geometry>

#include "core/motion/gait_cycle.h"
#include "core/motion/path_retime.h"
#include "core/robot/urdf_loader.h"

namespace {

using namespace rehearse;

constexpr double kFps = 30.0;

const core::RobotModel& Humanoid() {
  static const auto loaded =
      core::LoadRobotModel(std::string(REHEARSE_ASSET_DIR) + "/robots/humanoid58/humanoid58.urdf");
  return *loaded.model;
}

struct Motion {
  std::vector<core::BasePose> bases;
  Eigen::MatrixXd q;
  std::vector<core::GaitSegment> segments;
};

// 361 frames; the arms swing at 1 Hz throughout. With `walk`, frames 30-330 follow a curve of
// radius 4 m at 0.8 m/s (0.2 rad/s).
Motion MakeMotion(bool walk) {
  const core::RobotModel& model = Humanoid();
  Motion m;
  const int frames = 361;
  m.q = model.default_positions().transpose().replicate(frames, 1);
  for (int f = 0; f < frames; ++f) {
    const double t = std::clamp(f / kFps - 1.0, 0.0, 10.0);
    const double angle = walk ? 0.2 * t : 0.0;
    core::BasePose base;
    base.position_m << 4.0 * std::sin(angle), 4.0 * (1.0 - std::cos(angle)), 0.93;
    base.orientation = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ());
    m.bases.push_back(base);
    const double swing = 0.6 * std::sin(2.0 * M_PI * f / kFps);
    m.q(f, model.FindPosition("left_shoulder_pitch_joint")) = swing;
    m.q(f, model.FindPosition("right_shoulder_pitch_joint")) = -swing;
  }
  if (walk) {
    m.segments = {{core::GaitMode::kStanding, 0, 29, 0.0, 0.0, 0},
                  {core::GaitMode::kWalking, 30, 330, 0.8, 0.2, 0},
                  {core::GaitMode::kStanding, 331, frames - 1, 0.0, 0.0, 0}};
  } else {
    m.segments = {{core::GaitMode::kStanding, 0, frames - 1, 0.0, 0.0, 0}};
  }
  return m;
}

void RunLowerBody(benchmark::State& state, bool walk) {
  const core::RobotModel& model = Humanoid();
  const core::GaitParameters params;
  const Motion input = MakeMotion(walk);
  core::PathRetimeLimits limits;
  limits.max_speed_m_s = params.max_speed_m_s;
  limits.max_side_speed_m_s = params.max_side_speed_m_s;
  limits.max_yaw_rate_rad_s = params.max_yaw_rate_rad_s;
  limits.catch_up_rate = params.catch_up_rate;
  limits.hold_s = params.transition_s;
  limits.smoothing_s = params.step_duration_s;
  size_t steps = 0;
  double lag_s = 0.0;
  for (auto _ : state) {
    Motion m = input;
    const core::PathRetiming timing = core::RetimeBasePath(m.segments, kFps, limits, &m.bases);
    const core::GaitCycleResult result =
        core::ApplyGaitCycle(model, params, timing.segments, kFps, &m.bases, &m.q);
    benchmark::DoNotOptimize(m.q.data());
    steps = result.steps.size();
    lag_s = timing.max_lag_s;
  }
  state.counters["frames/s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * static_cast<double>(input.bases.size()),
      benchmark::Counter::kIsRate);
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["lag_s"] = lag_s;
}

void BM_GaitWalkRetimed(benchmark::State& state) { RunLowerBody(state, true); }
void BM_StandingBalance(benchmark::State& state) { RunLowerBody(state, false); }

}  // namespace

BENCHMARK(BM_GaitWalkRetimed)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StandingBalance)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
