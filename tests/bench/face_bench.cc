// Frames per second of the blendshape → servo mapping for bionic_head25: the per-frame bounded
// solve (core::FaceSolver::Solve: W·x, speed/acceleration/range bounds, the block-diagonal QP
// with smoothness and left/right symmetry) on the bundled 4-s, 60-fps Live Link Face take, and
// the whole track mapping (core::MapFaceTrack: solve + reconstruction + saturation report).
// Target: at least 10,000 frames/s per core.
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "core/face/blendshape_track.h"
#include "core/face/face_solver.h"
#include "core/face/motion_templates.h"
#include "core/face/servo_map.h"
#include "core/face/servo_spec.h"
#include "core/robot/urdf_loader.h"
#include "core/safety/safety_config.h"

namespace {

using namespace rehearse;

struct Setup {
  std::shared_ptr<const core::RobotModel> model;
  core::ServoSpec spec;
  core::ServoMap map;
  core::BlendshapeTrack track;
  core::FaceSolverOptions options;
};

const Setup& Head() {
  static const Setup setup = [] {
    const std::string dir = std::string(REHEARSE_ASSET_DIR) + "/robots/bionic_head25";
    Setup s;
    s.model = core::LoadRobotModel(dir + "/bionic_head25.urdf").model;
    s.spec = core::LoadServoSpec(dir + "/servos.yaml", s.model.get());
    s.map = core::FitServoMap(s.spec, core::LoadMotionTemplates(dir + "/templates.yaml", s.spec));
    s.track = core::ReadBlendshapes(dir + "/examples/talking_livelinkface.csv");
    const core::SafetyConfig safety;
    for (const core::Servo& servo : s.spec.servos) {
      const core::Joint& joint = s.model->joint(s.model->FindJoint(servo.joint));
      s.options.velocity_limits.push_back(joint.velocity_limit);
      s.options.acceleration_limits.push_back(joint.type == core::JointType::kPrismatic
                                                  ? safety.joint_acceleration.default_limit_m_s2
                                                  : safety.joint_acceleration.default_limit_rad_s2);
    }
    return s;
  }();
  return setup;
}

void BM_FaceSolverFrame(benchmark::State& state) {
  const Setup& s = Head();
  core::FaceSolver solver(s.map, s.options);
  const int frames = s.track.num_frames();
  std::vector<Eigen::VectorXd> inputs;
  for (int f = 0; f < frames; ++f) inputs.push_back(s.track.values.row(f).transpose());
  int f = 0;
  double time_s = 0.0;
  for (auto _ : state) {
    const Eigen::VectorXd& servos = solver.Solve(inputs[static_cast<size_t>(f)], time_s);
    benchmark::DoNotOptimize(servos.data());
    time_s += 1.0 / 60.0;
    if (++f == frames) f = 0;
  }
  state.counters["frames/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FaceSolverFrame);

void BM_MapFaceTrack(benchmark::State& state) {
  const Setup& s = Head();
  for (auto _ : state) {
    const core::FaceMapResult result = core::MapFaceTrack(s.map, s.track, s.options);
    benchmark::DoNotOptimize(result.servos.positions.data());
  }
  state.counters["frames/s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * s.track.num_frames(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MapFaceTrack)->Unit(benchmark::kMillisecond);

void BM_FitServoMap(benchmark::State& state) {
  const Setup& s = Head();
  const std::string dir = std::string(REHEARSE_ASSET_DIR) + "/robots/bionic_head25";
  const core::MotionTemplates templates =
      core::LoadMotionTemplates(dir + "/templates.yaml", s.spec);
  for (auto _ : state) {
    const core::ServoMap map = core::FitServoMap(s.spec, templates);
    benchmark::DoNotOptimize(map.weights.data());
  }
}
BENCHMARK(BM_FitServoMap)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
