#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

class btBroadphaseInterface;
class btCollisionDispatcher;
class btCollisionObject;
class btCollisionShape;
class btDefaultCollisionConfiguration;
class btMultiBodyConstraintSolver;
class btMultiBodyDynamicsWorld;
struct btOverlapFilterCallback;

namespace rehearse::core {
class RobotModel;
}

namespace rehearse::sim {

class SimRobot;
struct RobotBuildOptions;

/// Settings of a World, fixed at construction.
struct WorldOptions {
  /// Fixed physics time step (s). Every Step() advances exactly this much; Bullet never
  /// substeps.
  double dt_s = 1.0 / 240.0;
  /// Iterations of the sequential-impulse constraint solver per step (contacts, limits).
  int solver_iterations = 50;
  /// Start each step's contact impulses on multibodies from the last step's (Bullet's
  /// SOLVER_USE_ARTICULATED_WARMSTARTING, factor 0.85; off in Bullet by default). Resting
  /// contacts then converge in far fewer iterations; see
  /// RobotBuildOptions::warm_start_implicit_pd for the PD rows.
  bool warm_start_contacts = false;
  /// A step in which a robot that holds its supports itself (RobotBuildOptions::hold_supports)
  /// has to release them to Bullet's contacts is taken as this many equal substeps instead of
  /// one: stiff ankles against Bullet's contact solve need a shorter step than the held stance.
  /// 1: never split.
  int release_substeps = 1;
  /// Gravity in the world frame (m/s²); the world is z-up.
  Eigen::Vector3d gravity_world{0.0, 0.0, -9.81};
  /// Whether there is a static ground plane z = 0 (normal +z).
  bool ground = true;
  /// Coulomb friction coefficient of the ground. Bullet multiplies the two bodies' coefficients,
  /// so the effective foot–floor friction is ground_friction × RobotBuildOptions::friction.
  double ground_friction = 1.0;
  /// Restitution of the ground (0 = perfectly inelastic).
  double ground_restitution = 0.0;
};

/// Outcome of one physics step (control path: never throws).
enum class [[nodiscard]] StepStatus{
    kOk,
    /// Some robot's state holds NaN or Inf after the step (the simulation blew up, typically
    /// from gains too stiff for dt or a degenerate model). The world keeps stepping garbage.
    kNonFiniteState,
};

/// A Bullet Featherstone world: broadphase (btDbvtBroadphase), dispatcher, multibody constraint
/// solver, gravity, an optional static ground plane at z = 0, and the robots added to it.
///
/// Deterministic: two worlds built with the same options, robots and calls produce bit-identical
/// states (single-threaded, fixed step, no random solver ordering, no sleeping).
///
/// Collision filtering is ours (see RobotBuildOptions): an overlap filter on the pair cache
/// rejects robot link pairs that may not collide before Bullet builds any contact for them.
/// Every pair keeps contact points up to 0.02 m apart (Bullet's gContactBreakingThreshold,
/// instead of its default threshold scaled by shape size), and convex–plane pairs get several
/// points in one pass, so a kinematic query sees a foot's corners at once.
///
/// Not copyable or movable: robots and Bullet objects hold pointers into it.
class World {
 public:
  /// Builds the world. Throws std::invalid_argument when dt_s is not positive and finite or
  /// solver_iterations < 1.
  explicit World(const WorldOptions& options = {});
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Advances the simulation by dt_s: applies every robot's PD control (explicit torques from
  /// the current state, or the implicit PD constraints; see PdMode), then calls
  /// `stepSimulation(dt_s, 0)` (one step, no Bullet substeps). When a robot holding its
  /// supports has to release them in this step and release_substeps > 1, the step is made of
  /// release_substeps calls of dt_s / release_substeps, each with the PD control of its own
  /// substep (forces added before Step() act in the first only). Bullet clears joint torques
  /// and base forces added before the call afterwards.
  StepStatus Step();

  /// Runs Bullet's collision detection at the current poses without advancing time
  /// (`performDiscreteCollisionDetection`, after clearing every cached contact point so that the
  /// result does not depend on earlier calls). Used by kinematic replay; see
  /// SimRobot::QueryContacts. Clearing the caches costs the next Step its warm start.
  void DetectCollisions();

  const WorldOptions& options() const { return options_; }
  /// Fixed time step (s).
  double dt_s() const { return options_.dt_s; }
  /// Simulated time since construction: num_steps() × dt_s (s).
  double time_s() const { return static_cast<double>(num_steps_) * options_.dt_s; }
  /// Number of Step() calls so far.
  int64_t num_steps() const { return num_steps_; }
  /// Number of Step() calls taken in release_substeps substeps.
  int64_t num_split_steps() const { return num_split_steps_; }
  /// Length of Bullet's last step (s): dt_s, or dt_s / release_substeps after a split step
  /// (contact impulses of the last step are over this time).
  double last_step_dt_s() const { return last_step_dt_s_; }

  /// Robots in the order they were added; owned by the world, valid for its lifetime.
  int num_robots() const { return static_cast<int>(robots_.size()); }
  SimRobot& robot(int i) { return *robots_.at(static_cast<size_t>(i)); }
  const SimRobot& robot(int i) const { return *robots_.at(static_cast<size_t>(i)); }

  /// The Bullet world, for code inside sim/ that needs Bullet directly (renderer, debugging).
  /// Owned by this World. Adding or removing objects through it bypasses our bookkeeping.
  btMultiBodyDynamicsWorld* bullet_world() { return dynamics_world_.get(); }
  const btMultiBodyDynamicsWorld* bullet_world() const { return dynamics_world_.get(); }
  /// The ground collision object, or nullptr when options().ground is false.
  const btCollisionObject* ground_object() const { return ground_object_.get(); }

 private:
  friend SimRobot& AddRobot(World& world, const core::RobotModel& model,
                            const RobotBuildOptions& options);
  SimRobot& Adopt(std::unique_ptr<SimRobot> robot);

  WorldOptions options_;
  int64_t num_steps_ = 0;
  int64_t num_split_steps_ = 0;
  double last_step_dt_s_ = 0.0;
  // Destruction order matters: robots remove their objects from the dynamics world first,
  // then the world goes, then what it points to.
  std::unique_ptr<btDefaultCollisionConfiguration> collision_configuration_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btMultiBodyConstraintSolver> solver_;
  std::unique_ptr<btOverlapFilterCallback> overlap_filter_;
  std::unique_ptr<btMultiBodyDynamicsWorld> dynamics_world_;
  std::unique_ptr<btCollisionShape> ground_shape_;
  std::unique_ptr<btCollisionObject> ground_object_;
  std::vector<std::unique_ptr<SimRobot>> robots_;
};

}  // namespace rehearse::sim
