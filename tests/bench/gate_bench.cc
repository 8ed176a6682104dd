// Time to gate a 10-s, 30-fps humanoid58 motion: the whole gate and each check alone.
// Target (issue 2): the full gate at least 100x real time per core, i.e. under 0.1 s.
#include <cmath>
#include <memory>
#include <string>

#include <benchmark/benchmark.h>

#include "core/robot/urdf_loader.h"
#include "core/safety/gate.h"
#include "sim/checks.h"

namespace {

using namespace rehearse;

const core::RobotModel& Humanoid() {
  static const auto loaded =
      core::LoadRobotModel(std::string(REHEARSE_ASSET_DIR) + "/robots/humanoid58/humanoid58.urdf");
  return *loaded.model;
}

// A 10-s conversational gesture: both arms and the head move, the legs stand.
const core::BoundTrajectory& TenSecondClip() {
  static const core::BoundTrajectory motion = [] {
    const core::RobotModel& model = Humanoid();
    core::BoundTrajectory m;
    const int frames = 301;
    m.q.resize(frames, model.num_positions());
    for (int f = 0; f < frames; ++f) {
      const double t = f / 30.0;
      m.times_s.push_back(t);
      Eigen::VectorXd q = model.default_positions();
      const double s = std::sin(2 * M_PI * 0.4 * t);
      q[model.FindPosition("right_shoulder_pitch_joint")] = -0.6 - 0.3 * s;
      q[model.FindPosition("right_elbow_pitch_joint")] = -1.0 + 0.3 * s;
      q[model.FindPosition("left_shoulder_roll_joint")] = 0.3 + 0.2 * s;
      q[model.FindPosition("left_elbow_pitch_joint")] = -0.8;
      q[model.FindPosition("head_yaw_joint")] = 0.3 * s;
      q[model.FindPosition("waist_yaw_joint")] = 0.1 * s;
      m.q.row(f) = q.transpose();
    }
    return m;
  }();
  return motion;
}

void BM_FullGate(benchmark::State& state) {
  const core::Gate gate(sim::MakeAllChecks(core::SafetyConfig{}));
  const core::MotionInput input{Humanoid(), TenSecondClip()};
  bool passed = false;
  for (auto _ : state) {
    const core::Verdict verdict = gate.Run(input);
    passed = verdict.passed;
    benchmark::DoNotOptimize(verdict);
  }
  state.counters["passed"] = passed ? 1 : 0;
  state.counters["x_real_time"] = benchmark::Counter(10.0 * static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FullGate)->Unit(benchmark::kMillisecond);

void BM_OneCheck(benchmark::State& state, const std::string& name) {
  const core::Gate gate(core::SelectChecks(sim::MakeAllChecks(core::SafetyConfig{}), {name}));
  const core::MotionInput input{Humanoid(), TenSecondClip()};
  for (auto _ : state) benchmark::DoNotOptimize(gate.Run(input));
}
BENCHMARK_CAPTURE(BM_OneCheck, joint_position, std::string("joint_position"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OneCheck, joint_velocity, std::string("joint_velocity"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OneCheck, joint_acceleration, std::string("joint_acceleration"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OneCheck, ground, std::string("ground"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OneCheck, balance, std::string("balance"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OneCheck, self_collision, std::string("self_collision"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OneCheck, physics_replay, std::string("physics_replay"))
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
