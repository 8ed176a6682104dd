// Steps per second of humanoid58 standing on the ground under PD at 240 Hz, 50 solver
// iterations:
//   (a) all 58 DoF with self-collision,
//   (b) fingers locked (32 DoF), no self-collision: the fast physics-replay configuration,
// each with implicit PD (PdMode::kImplicit, kp = effort / 0.05 rad, kd = kp / 20: the robot
// stands) and with explicit PD torques at the gains StablePdGains allows (the robot cannot hold
// itself up with those and falls: see pd_gains.h).
//
//   physics_bench --benchmark_filter=Humanoid58
//
// (c) the fast configuration of (b) with warm-started implicit PD and contacts
//     (RobotBuildOptions::warm_start_implicit_pd, WorldOptions::warm_start_contacts) at 20
//     solver iterations, which stands better than (b) at 50.
//
// (d) the fast configuration of (b) with contact-aware stable PD (PdMode::kStableContact, the
//     feet as supports, warm-started contacts): Bullet solves only the contacts, here at 10, 5,
//     3 and 2 iterations; its acceptance (tests/sim/contact_stable_pd_test.cc) holds down to 2.
//
// (e) the physics-replay configuration: (d) at 120 Hz with the stance held by the stable-PD
//     prediction (RobotBuildOptions::hold_supports), Bullet solving no rows for the held feet,
//     and steps that must release them split into two 240-Hz substeps
//     (WorldOptions::release_substeps); 5 iterations. The counters add the fraction of steps
//     held. Its items are 120-Hz steps.
//
// items_per_second is physics steps per second (240 of them are one simulated second). The
// counters give the pelvis height after the run (0.93 m standing) and the number of ground
// contact points, so a run in which the robot fell is visible.

#include <filesystem>
#include <memory>
#include <string>

#include <benchmark/benchmark.h>

#include "core/robot/urdf_loader.h"
#include "sim/pd_gains.h"
#include "sim/robot_builder.h"
#include "sim/world.h"

namespace rehearse::sim {
namespace {

constexpr double kDt = 1.0 / 240.0;
// Pelvis height at which the soles of humanoid58 rest on z = 0 at q = 0 (its README).
constexpr double kStandingPelvisHeight = 0.930;
// Implicit PD: the effort limit is reached at this position error.
constexpr double kSaturationError = 0.05;
// Explicit PD: as stiff as StablePdGains allows.
constexpr double kPdFrequency = 1.0 / kDt;

std::string Humanoid58Path() {
  return std::string(REHEARSE_ASSET_DIR) + "/robots/humanoid58/humanoid58.urdf";
}

bool IsFingerJoint(const std::string& name) {
  return name.rfind("L_", 0) == 0 || name.rfind("R_", 0) == 0;
}

void StandingHumanoid58(benchmark::State& state, bool lock_fingers, bool self_collision,
                        PdMode pd_mode, int solver_iterations = 50, bool warm_start = false,
                        bool hold_supports = false, double dt_s = kDt, int release_substeps = 1) {
  const std::string path = Humanoid58Path();
  if (!std::filesystem::exists(path)) {
    state.SkipWithError(("humanoid58 asset absent: " + path).c_str());
    return;
  }
  const core::LoadedRobot loaded = core::LoadRobotModel(path);
  const core::RobotModel& model = *loaded.model;
  WorldOptions world_options;
  world_options.dt_s = dt_s;
  world_options.release_substeps = release_substeps;
  world_options.solver_iterations = solver_iterations;
  world_options.warm_start_contacts = warm_start;
  World world(world_options);
  RobotBuildOptions options;
  options.self_collision = self_collision;
  options.pd_mode = pd_mode;
  options.warm_start_implicit_pd = warm_start;
  options.hold_supports = hold_supports;
  options.support_links = {"left_ankle_roll_link", "right_ankle_roll_link"};
  const Eigen::VectorXd q0 = model.default_positions();
  if (lock_fingers) {
    for (int k = 0; k < model.num_positions(); ++k) {
      const std::string& name = model.joint(model.joint_of_q(k)).name;
      if (IsFingerJoint(name)) options.locked_joints[name] = q0[k];
    }
  }
  SimRobot& robot = AddRobot(world, model, options);
  Eigen::Isometry3d X_world_pelvis = Eigen::Isometry3d::Identity();
  X_world_pelvis.translation().z() = kStandingPelvisHeight;
  robot.SetState(X_world_pelvis, q0);
  if (pd_mode != PdMode::kExplicitTorque) {
    const Eigen::VectorXd kp = model.effort_limits() / kSaturationError;
    robot.SetPdGains(kp, kp / 20.0);
  } else {
    const PdGains gains = StablePdGains(model, q0, kDt, kPdFrequency);
    robot.SetPdGains(gains.kp, gains.kd);
  }
  robot.SetPdTargets(q0, Eigen::VectorXd::Zero(model.num_positions()));

  for (auto _ : state) {
    if (world.Step() != StepStatus::kOk) {
      state.SkipWithError("simulation state became non-finite");
      break;
    }
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["dof"] =
      static_cast<double>(model.num_positions() - static_cast<int>(options.locked_joints.size()));
  state.counters["bodies"] = robot.num_bodies();
  state.counters["pelvis_z_m"] = robot.BasePose().translation().z();
  state.counters["ground_points"] = static_cast<double>(robot.GroundContacts().size());
  state.counters["sim_s"] = world.time_s();
  if (hold_supports) {
    state.counters["held_fraction"] =
        static_cast<double>(robot.held_steps()) / static_cast<double>(world.num_steps());
  }
}

void BM_Humanoid58AllDofSelfCollision(benchmark::State& state) {
  StandingHumanoid58(state, /*lock_fingers=*/false, /*self_collision=*/true, PdMode::kImplicit);
}
void BM_Humanoid58FingersLockedNoSelfCollision(benchmark::State& state) {
  StandingHumanoid58(state, /*lock_fingers=*/true, /*self_collision=*/false, PdMode::kImplicit);
}
void BM_Humanoid58FingersLockedNoSelfCollisionWarmStarted20(benchmark::State& state) {
  StandingHumanoid58(state, /*lock_fingers=*/true, /*self_collision=*/false, PdMode::kImplicit,
                     /*solver_iterations=*/20, /*warm_start=*/true);
}
void BM_Humanoid58FingersLockedNoSelfCollisionStableContactPd(benchmark::State& state) {
  StandingHumanoid58(state, /*lock_fingers=*/true, /*self_collision=*/false, PdMode::kStableContact,
                     static_cast<int>(state.range(0)),
                     /*warm_start=*/true);
}
void BM_Humanoid58FingersLockedNoSelfCollisionHeldStance120Hz(benchmark::State& state) {
  StandingHumanoid58(state, /*lock_fingers=*/true, /*self_collision=*/false, PdMode::kStableContact,
                     /*solver_iterations=*/5, /*warm_start=*/true, /*hold_supports=*/true,
                     /*dt_s=*/1.0 / 120.0, /*release_substeps=*/2);
}
void BM_Humanoid58AllDofSelfCollisionExplicitPd(benchmark::State& state) {
  StandingHumanoid58(state, /*lock_fingers=*/false, /*self_collision=*/true,
                     PdMode::kExplicitTorque);
}
void BM_Humanoid58FingersLockedNoSelfCollisionExplicitPd(benchmark::State& state) {
  StandingHumanoid58(state, /*lock_fingers=*/true, /*self_collision=*/false,
                     PdMode::kExplicitTorque);
}

BENCHMARK(BM_Humanoid58AllDofSelfCollision)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Humanoid58FingersLockedNoSelfCollision)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Humanoid58FingersLockedNoSelfCollisionWarmStarted20)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Humanoid58FingersLockedNoSelfCollisionStableContactPd)
    ->Arg(10)
    ->Arg(5)
    ->Arg(3)
    ->Arg(2)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Humanoid58FingersLockedNoSelfCollisionHeldStance120Hz)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Humanoid58AllDofSelfCollisionExplicitPd)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Humanoid58FingersLockedNoSelfCollisionExplicitPd)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace rehearse::sim

BENCHMARK_MAIN();
