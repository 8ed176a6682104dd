#include "sim/world.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>

#include "sim/robot_builder.h"

namespace rehearse::sim {
namespace {

const SimRobot* RobotOf(const btCollisionObject* object) {
  if (object->getUserIndex2() != SimRobot::kColliderTag) return nullptr;
  return static_cast<const SimRobot*>(object->getUserPointer());
}

// Decides, before Bullet creates a pair, whether two collision objects may touch: Bullet's
// group/mask test, then the robots' own rules (self-collision filter, ground on/off).
struct RobotOverlapFilter : public btOverlapFilterCallback {
  bool needBroadphaseCollision(btBroadphaseProxy* proxy0,
                               btBroadphaseProxy* proxy1) const override {
    if ((proxy0->m_collisionFilterGroup & proxy1->m_collisionFilterMask) == 0 ||
        (proxy1->m_collisionFilterGroup & proxy0->m_collisionFilterMask) == 0) {
      return false;
    }
    const auto* object0 = static_cast<const btCollisionObject*>(proxy0->m_clientObject);
    const auto* object1 = static_cast<const btCollisionObject*>(proxy1->m_clientObject);
    const SimRobot* robot0 = RobotOf(object0);
    const SimRobot* robot1 = RobotOf(object1);
    if (robot0 != nullptr && robot0 == robot1) {
      return robot0->BodiesMayCollide(object0->getUserIndex(), object1->getUserIndex());
    }
    if (robot0 != nullptr && robot1 == nullptr) return robot0->options().ground_collision;
    if (robot1 != nullptr && robot0 == nullptr) return robot1->options().ground_collision;
    return true;
  }
};

}  // namespace

World::World(const WorldOptions& options) : options_(options), last_step_dt_s_(options.dt_s) {
  if (!(options_.dt_s > 0.0) || !std::isfinite(options_.dt_s)) {
    throw std::invalid_argument(
        "WorldOptions.dt_s: expected a positive time step in seconds, found " +
        std::to_string(options_.dt_s));
  }
  if (options_.release_substeps < 1) {
    throw std::invalid_argument("WorldOptions.release_substeps: expected at least 1, found " +
                                std::to_string(options_.release_substeps));
  }
  if (options_.solver_iterations < 1) {
    throw std::invalid_argument("WorldOptions.solver_iterations: expected at least 1, found " +
                                std::to_string(options_.solver_iterations));
  }
  collision_configuration_ = std::make_unique<btDefaultCollisionConfiguration>();
  // Several points per convex–plane pair in a single detection pass: a foot on the floor gets
  // its support polygon at once, not one point per step.
  collision_configuration_->setPlaneConvexMultipointIterations();
  dispatcher_ = std::make_unique<btCollisionDispatcher>(collision_configuration_.get());
  // One contact breaking threshold for every pair (gContactBreakingThreshold, 0.02 m) instead
  // of one scaled by shape size (about 3 mm for a 0.2 m box, less for a finger): kinematic
  // queries then see near misses up to 2 cm whatever the shapes.
  dispatcher_->setDispatcherFlags(
      dispatcher_->getDispatcherFlags() &
      ~btCollisionDispatcher::CD_USE_RELATIVE_CONTACT_BREAKING_THRESHOLD);
  broadphase_ = std::make_unique<btDbvtBroadphase>();
  solver_ = std::make_unique<btMultiBodyConstraintSolver>();
  dynamics_world_ = std::make_unique<btMultiBodyDynamicsWorld>(
      dispatcher_.get(), broadphase_.get(), solver_.get(), collision_configuration_.get());
  overlap_filter_ = std::make_unique<RobotOverlapFilter>();
  dynamics_world_->getPairCache()->setOverlapFilterCallback(overlap_filter_.get());
  dynamics_world_->setGravity(btVector3(options_.gravity_world.x(), options_.gravity_world.y(),
                                        options_.gravity_world.z()));
  dynamics_world_->getSolverInfo().m_numIterations = options_.solver_iterations;
  if (options_.warm_start_contacts) {
    dynamics_world_->getSolverInfo().m_solverMode |= SOLVER_USE_ARTICULATED_WARMSTARTING;
  }
  dynamics_world_->getDispatchInfo().m_deterministicOverlappingPairs = true;

  if (options_.ground) {
    ground_shape_ = std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0.0);
    ground_object_ = std::make_unique<btCollisionObject>();
    ground_object_->setCollisionShape(ground_shape_.get());
    ground_object_->setCollisionFlags(ground_object_->getCollisionFlags() |
                                      btCollisionObject::CF_STATIC_OBJECT);
    ground_object_->setFriction(options_.ground_friction);
    ground_object_->setRestitution(options_.ground_restitution);
    dynamics_world_->addCollisionObject(
        ground_object_.get(), btBroadphaseProxy::StaticFilter,
        btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
  }
}

World::~World() {
  robots_.clear();
  if (ground_object_) dynamics_world_->removeCollisionObject(ground_object_.get());
}

SimRobot& World::Adopt(std::unique_ptr<SimRobot> robot) {
  robots_.push_back(std::move(robot));
  return *robots_.back();
}

StepStatus World::Step() {
  bool split = false;
  if (options_.release_substeps > 1) {
    for (auto& robot : robots_) split = robot->PlanStep(options_.dt_s) || split;
  }
  const int substeps = split ? options_.release_substeps : 1;
  const double h = options_.dt_s / substeps;
  for (int i = 0; i < substeps; ++i) {
    for (auto& robot : robots_) robot->ApplyPd(h, i == 0);
    dynamics_world_->stepSimulation(h, 0);
    last_step_dt_s_ = h;
    for (auto& robot : robots_) robot->AfterStep(h);
  }
  ++num_steps_;
  if (split) ++num_split_steps_;
  StepStatus status = StepStatus::kOk;
  for (auto& robot : robots_) {
    robot->EndStep();
    if (!robot->StateIsFinite()) status = StepStatus::kNonFiniteState;
  }
  return status;
}

void World::DetectCollisions() {
  for (int i = 0; i < dispatcher_->getNumManifolds(); ++i) {
    dispatcher_->getManifoldByIndexInternal(i)->clearManifold();
  }
  dynamics_world_->performDiscreteCollisionDetection();
}

}  // namespace rehearse::sim
