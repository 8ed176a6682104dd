#include "sim/robot_builder.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>
#include <Eigen/Eigenvalues>

#include "sim/mesh_shapes.h"

namespace rehearse::sim {
namespace {

using core::Geometry;
using core::Joint;
using core::JointType;
using core::Link;
using core::ShapeType;

// Collision margin of boxes and cylinders (m). Bullet keeps it inside these shapes, so it only
// rounds their edges; it is capped for thin shapes (Bullet's default 0.04 m would turn a 24 mm
// foot plate inside out).
constexpr double kPrimitiveMargin = 0.002;

// Aborts on a programming error (wrong vector sizes); not a user-input path.
void Require(bool condition, const char* what) {
  if (!condition) {
    std::cerr << "rehearse::sim::SimRobot: " << what << "\n";
    std::abort();
  }
}

btVector3 ToBt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
Eigen::Vector3d ToEigen(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }
btQuaternion ToBt(const Eigen::Quaterniond& q) { return btQuaternion(q.x(), q.y(), q.z(), q.w()); }
Eigen::Quaterniond ToEigen(const btQuaternion& q) {
  return Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z());
}
btTransform ToBt(const Eigen::Isometry3d& X) {
  return btTransform(ToBt(Eigen::Quaterniond(X.linear()).normalized()), ToBt(X.translation()));
}

// Pose of the child link frame in the joint frame for coordinate value `value`.
Eigen::Isometry3d JointMotion(const Joint& joint, double value) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d axis = joint.axis.normalized();
  switch (joint.type) {
    case JointType::kRevolute:
    case JointType::kContinuous:
      X.linear() = Eigen::AngleAxisd(value, axis).toRotationMatrix();
      break;
    case JointType::kPrismatic:
      X.translation() = value * axis;
      break;
    case JointType::kFixed:
      break;
  }
  return X;
}

// Mass properties gathered in one frame F: mass, first moment and inertia about F's origin.
struct MassAccumulator {
  double mass = 0.0;
  Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();    // Σ m c
  Eigen::Matrix3d inertia_origin = Eigen::Matrix3d::Zero();  // about F's origin, F's axes

  void Add(const core::Inertial& inertial, const Eigen::Isometry3d& X_F_link) {
    if (!(inertial.mass_kg > 0.0)) return;
    const Eigen::Matrix3d& R = X_F_link.linear();
    const Eigen::Vector3d c = X_F_link * inertial.p_link_com;
    mass += inertial.mass_kg;
    first_moment += inertial.mass_kg * c;
    inertia_origin +=
        R * inertial.I_com_link * R.transpose() +
        inertial.mass_kg * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  }
};

std::unique_ptr<btCollisionShape> MakeShape(const Geometry& geometry, const Link& link,
                                            const RobotBuildOptions& options, bool* is_mesh) {
  *is_mesh = false;
  switch (geometry.type) {
    case ShapeType::kBox: {
      const Eigen::Vector3d half = 0.5 * geometry.box_size_m;
      auto box = std::make_unique<btBoxShape>(ToBt(half));
      box->setMargin(std::min(kPrimitiveMargin, 0.25 * half.minCoeff()));
      return box;
    }
    case ShapeType::kSphere:
      return std::make_unique<btSphereShape>(geometry.radius_m);
    case ShapeType::kCylinder: {
      const double half_length = 0.5 * geometry.length_m;
      auto cylinder = std::make_unique<btCylinderShapeZ>(
          btVector3(geometry.radius_m, geometry.radius_m, half_length));
      cylinder->setMargin(
          std::min(kPrimitiveMargin, 0.25 * std::min(geometry.radius_m, half_length)));
      return cylinder;
    }
    case ShapeType::kMesh: {
      if (geometry.mesh_path.empty()) {
        throw std::runtime_error("link '" + link.name + "': mesh '" + geometry.mesh_filename +
                                 "' was not resolved to a file");
      }
      *is_mesh = true;
      const auto hull = CachedConvexHullVertices(geometry.mesh_path, options.max_hull_vertices);
      return MakeConvexHullShape(*hull, geometry.mesh_scale, options.mesh_margin_m);
    }
  }
  return nullptr;
}

// Implicit PD on one joint as a constraint row with compliance. The impulse λ over the step
// solves λ/dt = kp (q_ref − q − dt v⁺) + kd (v_ref − v⁺), i.e. J v⁺ = b − c λ with
// γ = kp dt + kd, b = (kp (q_ref − q) + kd v_ref) / γ and compliance c = 1 / (dt γ). Bullet's
// PGS row update is Δλ = rhs − λ·cfm − (J Δv)·jacDiagABInv, hence jacDiagABInv = 1 / (d + c),
// rhs = (b − J v) jacDiagABInv and cfm = c jacDiagABInv, with d = J M⁻¹ Jᵀ.
//
// Warm start: a torque τ_w already applied explicitly this step (the last step's PD torque) is
// part of the PD impulse, λ_total = λ + τ_w dt, so the row solves only the correction λ:
// J v⁺ = b − c τ_w dt − c λ, with v (read after Bullet integrated τ_w) and bounds shifted by
// τ_w. PGS then starts from last step's answer instead of from zero.
class PdConstraint : public btMultiBodyConstraint {
 public:
  PdConstraint(btMultiBody* body, int link)
      : btMultiBodyConstraint(body, /*bodyB=*/nullptr, link, body->getLink(link).m_parent, 1, false,
                              MULTIBODY_CONSTRAINT_1DOF_JOINT_MOTOR) {}

  // Bounds are on the row's own torque (N·m), i.e. net of explicit_torque.
  void Set(double kp, double kd, double q_ref, double v_ref, double lower_torque,
           double upper_torque, double explicit_torque) {
    kp_ = kp;
    kd_ = kd;
    q_ref_ = q_ref;
    v_ref_ = v_ref;
    lower_torque_ = lower_torque;
    upper_torque_ = upper_torque;
    explicit_torque_ = explicit_torque;
    enabled_ = true;
  }
  void Disable() {
    enabled_ = false;
    internalSetAppliedImpulse(0, 0.0);
  }

  void finalizeMultiDof() override {
    allocateJacobiansMultiDof();
    jacobianA(0)[6 + m_bodyA->getLink(m_linkA).m_dofOffset] = 1;
    m_numDofsFinalized = m_jacSizeBoth;
  }

  // Every collider of a multibody lands in one island; any of them names it. There is no body
  // B (the row acts on one joint of A), so B's island is A's.
  int getIslandIdA() const override { return IslandOf(m_bodyA); }
  int getIslandIdB() const override { return IslandOf(m_bodyA); }

  void createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                            const btContactSolverInfo& info) override {
    if (m_numDofsFinalized != m_jacSizeBoth) finalizeMultiDof();
    internalSetAppliedImpulse(0, 0.0);
    const double gamma = kp_ * info.m_timeStep + kd_;
    if (!enabled_ || !(gamma > 0.0)) return;
    const double dt = info.m_timeStep;
    // The row is filled here rather than by fillMultiBodyConstraint: the row acts on one joint
    // of body A only, and Bullet's joint motors name body A as body B too, with a zero Jacobian,
    // which costs a second articulated-body response per row and a second dot product per row
    // in every solver iteration (fillMultiBodyConstraint reads a rigid solver body for a null
    // B, so it cannot be told "no B" either).
    const int ndof = m_bodyA->getNumDofs() + 6;
    const int dof = 6 + m_bodyA->getLink(m_linkA).m_dofOffset;
    btMultiBodySolverConstraint& row = rows.expandNonInitializing();
    row = btMultiBodySolverConstraint();
    row.m_multiBodyA = m_bodyA;
    row.m_linkA = m_linkA;
    row.m_multiBodyB = nullptr;
    row.m_linkB = m_linkB;
    row.m_solverBodyIdA = -1;
    row.m_solverBodyIdB = -1;
    row.m_deltaVelAindex = m_bodyA->getCompanionId();
    if (row.m_deltaVelAindex < 0) {
      row.m_deltaVelAindex = data.m_deltaVelocities.size();
      m_bodyA->setCompanionId(row.m_deltaVelAindex);
      data.m_deltaVelocities.resize(data.m_deltaVelocities.size() + ndof);
    }
    row.m_deltaVelBindex = -1;
    row.m_jacBindex = -1;
    row.m_jacAindex = data.m_jacobians.size();
    data.m_jacobians.resize(data.m_jacobians.size() + ndof);
    data.m_deltaVelocitiesUnitImpulse.resize(data.m_deltaVelocitiesUnitImpulse.size() + ndof);
    btScalar* jacobian = &data.m_jacobians[row.m_jacAindex];
    for (int i = 0; i < ndof; ++i) jacobian[i] = 0.0;
    jacobian[dof] = 1.0;
    btScalar* response = &data.m_deltaVelocitiesUnitImpulse[row.m_jacAindex];
    m_bodyA->calcAccelerationDeltasMultiDof(jacobian, response, data.scratch_r, data.scratch_v);
    const btVector3 zero(0, 0, 0);
    row.m_relpos1CrossNormal = zero;
    row.m_contactNormal1 = zero;
    row.m_relpos2CrossNormal = zero;
    row.m_contactNormal2 = zero;
    row.m_angularComponentA = zero;
    row.m_angularComponentB = zero;
    row.m_appliedImpulse = 0.0;
    row.m_appliedPushImpulse = 0.0;
    row.m_friction = 0.0;
    row.m_rhsPenetration = 0.0;
    row.m_lowerLimit = lower_torque_ * dt;
    row.m_upperLimit = upper_torque_ * dt;
    row.m_originalContactPoint = nullptr;
    row.m_overrideNumSolverIterations = -1;
    row.m_frictionIndex = -1;
    row.m_orgConstraint = this;
    row.m_orgDofIndex = 0;
    const double v = m_bodyA->getVelocityVector()[dof];
    if (!(response[dof] > SIMD_EPSILON)) {  // a massless joint: disable the row
      row.m_jacDiagABInv = 0.0;
      row.m_rhs = 0.0;
      row.m_cfm = 0.0;
      return;
    }
    row.m_jacDiagABInv = 1.0 / response[dof];
    if (!(row.m_jacDiagABInv > 0.0)) return;  // a massless joint: Bullet disabled the row
    const double d = 1.0 / row.m_jacDiagABInv;
    const double q = m_bodyA->getJointPos(m_linkA);
    const double c = 1.0 / (dt * gamma);
    const double b = (kp_ * (q_ref_ - q) + kd_ * v_ref_) / gamma - c * explicit_torque_ * dt;
    const double inverse = 1.0 / (d + c);
    row.m_jacDiagABInv = inverse;
    row.m_rhs = (b - v) * inverse;
    row.m_cfm = c * inverse;
  }

  void debugDraw(btIDebugDraw*) override {}

 private:
  static int IslandOf(const btMultiBody* body) {
    if (body->getBaseCollider() != nullptr) return body->getBaseCollider()->getIslandTag();
    for (int i = 0; i < body->getNumLinks(); ++i) {
      if (body->getLink(i).m_collider != nullptr)
        return body->getLink(i).m_collider->getIslandTag();
    }
    return -1;
  }

  bool enabled_ = false;
  double kp_ = 0.0, kd_ = 0.0, q_ref_ = 0.0, v_ref_ = 0.0;
  double lower_torque_ = 0.0, upper_torque_ = 0.0, explicit_torque_ = 0.0;
};

// A joint limit that adds its two solver rows only in steps where the joint may reach a bound.
// Bullet's own limit always adds both rows, and with 58 joints those 116 mostly idle rows cost
// a quarter of the step.
class NearLimitConstraint : public btMultiBodyJointLimitConstraint {
 public:
  NearLimitConstraint(btMultiBody* body, int link, double lower, double upper)
      : btMultiBodyJointLimitConstraint(body, link, lower, upper) {}

  void createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                            const btContactSolverInfo& info) override {
    const double q = m_bodyA->getJointPos(m_linkA);
    const double v = m_bodyA->getJointVel(m_linkA);
    // Slack for what other constraints may add to v during the solve (rad or m).
    constexpr double kSlack = 0.01;
    const double reach = 2.0 * std::abs(v) * info.m_timeStep + kSlack;
    if (q - m_lowerBound > reach && m_upperBound - q > reach) return;
    btMultiBodyJointLimitConstraint::createConstraintRows(rows, data, info);
  }
};

}  // namespace

SimRobot::SimRobot(World* world, const core::RobotModel& model, const RobotBuildOptions& options)
    : world_(world), model_(model), options_(options) {}

SimRobot::~SimRobot() {
  btMultiBodyDynamicsWorld* dynamics = world_->bullet_world();
  for (auto& limit : limits_) dynamics->removeMultiBodyConstraint(limit.get());
  for (auto& pd : pd_constraints_) {
    if (pd) dynamics->removeMultiBodyConstraint(pd.get());
  }
  for (auto& collider : colliders_) dynamics->removeCollisionObject(collider.get());
  if (multibody_) dynamics->removeMultiBody(multibody_.get());
}

SimRobot& AddRobot(World& world, const core::RobotModel& model, const RobotBuildOptions& options) {
  std::unique_ptr<SimRobot> robot(new SimRobot(&world, model, options));
  robot->Build();
  return world.Adopt(std::move(robot));
}

void SimRobot::Build() {
  const auto& links = model_.links();
  const auto& joints = model_.joints();
  const int num_links = static_cast<int>(links.size());
  const int nq = model_.num_positions();

  // Locked joints and excluded pairs name things in the model: check them first.
  locked_q_ = Eigen::VectorXd::Constant(nq, std::numeric_limits<double>::quiet_NaN());
  for (const auto& [name, value] : options_.locked_joints) {
    const int j = model_.FindJoint(name);
    if (j < 0) {
      throw std::invalid_argument(model_.source_path() + ": locked joint '" + name +
                                  "': no joint of that name in robot '" + model_.name() + "'");
    }
    const Joint& joint = joints[static_cast<size_t>(j)];
    if (joint.q_index < 0) {
      throw std::invalid_argument(model_.source_path() + ": locked joint '" + name +
                                  "': expected a moving joint, found a fixed one");
    }
    if (!std::isfinite(value)) {
      throw std::invalid_argument(model_.source_path() + ": locked joint '" + name +
                                  "': expected a finite lock position, found " +
                                  std::to_string(value));
    }
    locked_q_[joint.q_index] = value;
  }
  std::vector<std::pair<int, int>> excluded_links;
  for (const auto& [name_a, name_b] : options_.excluded_collision_pairs) {
    const int a = model_.FindLink(name_a);
    const int b = model_.FindLink(name_b);
    for (const auto& [index, name] : {std::pair{a, name_a}, std::pair{b, name_b}}) {
      if (index < 0) {
        throw std::invalid_argument(model_.source_path() + ": excluded collision pair: no link '" +
                                    name + "' in robot '" + model_.name() + "'");
      }
    }
    excluded_links.emplace_back(a, b);
  }
  std::vector<int> support_links;
  for (const std::string& name : options_.support_links) {
    const int l = model_.FindLink(name);
    if (l < 0) {
      throw std::invalid_argument(model_.source_path() + ": support link '" + name +
                                  "': no link of that name in robot '" + model_.name() + "'");
    }
    support_links.push_back(l);
  }

  // Group links into Bullet bodies. A link joins its parent's body when its joint is fixed or
  // locked and merging is on; otherwise it anchors a new body. X_anchor_link: pose of each link
  // in its body's anchor link.
  auto is_locked = [&](const Joint& joint) {
    return joint.q_index >= 0 && std::isfinite(locked_q_[joint.q_index]);
  };
  auto rigid_value = [&](const Joint& joint) {
    return is_locked(joint) ? locked_q_[joint.q_index] : 0.0;
  };
  link_body_.assign(static_cast<size_t>(num_links), -1);
  std::vector<Eigen::Isometry3d> X_anchor_link(static_cast<size_t>(num_links),
                                               Eigen::Isometry3d::Identity());
  for (int l = 0; l < num_links; ++l) {
    const Link& link = links[static_cast<size_t>(l)];
    if (l > 0) {
      const Joint& joint = joints[static_cast<size_t>(link.parent_joint)];
      const bool rigid = joint.type == JointType::kFixed || is_locked(joint);
      if (rigid && options_.merge_fixed_links) {
        const int parent = joint.parent_link;
        link_body_[static_cast<size_t>(l)] = link_body_[static_cast<size_t>(parent)];
        X_anchor_link[static_cast<size_t>(l)] = X_anchor_link[static_cast<size_t>(parent)] *
                                                joint.X_parent_joint *
                                                JointMotion(joint, rigid_value(joint));
        continue;
      }
    }
    Body body;
    body.anchor_link = l;
    if (l > 0) {
      body.joint = link.parent_joint;
      const Joint& joint = joints[static_cast<size_t>(body.joint)];
      body.parent_body = link_body_[static_cast<size_t>(joint.parent_link)];
      if (!is_locked(joint)) body.q_index = joint.q_index;
    }
    link_body_[static_cast<size_t>(l)] = static_cast<int>(bodies_.size());
    bodies_.push_back(body);
  }
  const int num_bodies = static_cast<int>(bodies_.size());

  // Mass properties per body, about its centre of mass along its principal axes: Bullet's body
  // frame. Massless bodies keep the anchor frame.
  std::vector<MassAccumulator> mass(static_cast<size_t>(num_bodies));
  for (int l = 0; l < num_links; ++l) {
    mass[static_cast<size_t>(link_body_[static_cast<size_t>(l)])].Add(
        links[static_cast<size_t>(l)].inertial, X_anchor_link[static_cast<size_t>(l)]);
  }
  for (int b = 0; b < num_bodies; ++b) {
    Body& body = bodies_[static_cast<size_t>(b)];
    const MassAccumulator& m = mass[static_cast<size_t>(b)];
    body.mass_kg = m.mass;
    if (!(m.mass > 0.0)) continue;
    const Eigen::Vector3d com = m.first_moment / m.mass;
    Eigen::Matrix3d I_com =
        m.inertia_origin -
        m.mass * (com.squaredNorm() * Eigen::Matrix3d::Identity() - com * com.transpose());
    I_com = 0.5 * (I_com + I_com.transpose());
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(I_com);
    Eigen::Matrix3d R_anchor_body = eigen.eigenvectors();
    if (R_anchor_body.determinant() < 0.0) R_anchor_body.col(2) = -R_anchor_body.col(2);
    body.X_anchor_body.linear() = R_anchor_body;
    body.X_anchor_body.translation() = com;
    body.principal_inertia = eigen.eigenvalues().cwiseMax(0.0);
  }
  X_body_link_.resize(static_cast<size_t>(num_links));
  for (int l = 0; l < num_links; ++l) {
    const Body& body = bodies_[static_cast<size_t>(link_body_[static_cast<size_t>(l)])];
    X_body_link_[static_cast<size_t>(l)] =
        body.X_anchor_body.inverse() * X_anchor_link[static_cast<size_t>(l)];
  }

  // The multibody. Bullet link i is body i + 1; parents precede children because bodies follow
  // the model's root-first link order.
  const Body& base = bodies_[0];
  multibody_ = std::make_unique<btMultiBody>(num_bodies - 1, base.mass_kg,
                                             ToBt(base.principal_inertia), options_.fixed_base,
                                             /*canSleep=*/false);
  for (int b = 1; b < num_bodies; ++b) {
    const Body& body = bodies_[static_cast<size_t>(b)];
    const Joint& joint = joints[static_cast<size_t>(body.joint)];
    // Frames: P parent link, J joint (= child link C at q = 0), Bp / Bc the Bullet body frames.
    const Eigen::Isometry3d X_Bp_J = X_body_link_[static_cast<size_t>(joint.parent_link)] *
                                     joint.X_parent_joint * JointMotion(joint, rigid_value(joint));
    const Eigen::Isometry3d& X_C_Bc = body.X_anchor_body;
    const Eigen::Matrix3d R_Bp_Bc = X_Bp_J.linear() * X_C_Bc.linear();
    const Eigen::Matrix3d R_Bc_C = X_C_Bc.linear().transpose();
    const btQuaternion rot_parent_to_this =
        ToBt(Eigen::Quaterniond(R_Bp_Bc.transpose()).normalized());
    const btVector3 parent_com_to_pivot = ToBt(X_Bp_J.translation());
    const btVector3 pivot_to_com = ToBt(R_Bc_C * X_C_Bc.translation());
    const btVector3 axis = ToBt(R_Bc_C * joint.axis.normalized());
    const int bullet_link = b - 1;
    const btScalar link_mass = body.mass_kg;
    const btVector3 inertia = ToBt(body.principal_inertia);
    if (body.q_index < 0) {
      multibody_->setupFixed(bullet_link, link_mass, inertia, body.parent_body - 1,
                             rot_parent_to_this, parent_com_to_pivot, pivot_to_com);
    } else if (joint.type == JointType::kPrismatic) {
      multibody_->setupPrismatic(bullet_link, link_mass, inertia, body.parent_body - 1,
                                 rot_parent_to_this, axis, parent_com_to_pivot, pivot_to_com,
                                 /*disableParentCollision=*/false);
    } else {
      multibody_->setupRevolute(bullet_link, link_mass, inertia, body.parent_body - 1,
                                rot_parent_to_this, axis, parent_com_to_pivot, pivot_to_com,
                                /*disableParentCollision=*/false);
    }
    multibody_->getLink(bullet_link).m_linkName =
        links[static_cast<size_t>(body.anchor_link)].name.c_str();
    multibody_->getLink(bullet_link).m_jointName = joint.name.c_str();
  }
  multibody_->setBaseName(links[0].name.c_str());
  multibody_->finalizeMultiDof();
  multibody_->setLinearDamping(0.0);
  multibody_->setAngularDamping(0.0);
  multibody_->setMaxCoordinateVelocity(options_.max_coordinate_velocity);
  multibody_->setHasSelfCollision(options_.self_collision);
  multibody_->setCanSleep(false);

  btMultiBodyDynamicsWorld* dynamics = world_->bullet_world();
  dynamics->addMultiBody(multibody_.get());

  // Colliders: one compound per body holding the shapes of all its links. They enter the world
  // only once the self-collision filter below is ready: the broadphase pairs them on insertion.
  std::vector<std::pair<int, int>> collider_filters;  // broadphase group and mask
  for (int b = 0; b < num_bodies; ++b) {
    Body& body = bodies_[static_cast<size_t>(b)];
    std::vector<std::pair<btCollisionShape*, btTransform>> children;
    for (int l = 0; l < num_links; ++l) {
      if (link_body_[static_cast<size_t>(l)] != b) continue;
      const Link& link = links[static_cast<size_t>(l)];
      const std::vector<Geometry>& geometries =
          options_.collision_geometry == CollisionGeometrySource::kVisual ? link.visuals
                                                                          : link.collisions;
      for (const Geometry& geometry : geometries) {
        bool is_mesh = false;
        shapes_.push_back(MakeShape(geometry, link, options_, &is_mesh));
        if (is_mesh) ++num_mesh_shapes_;
        children.emplace_back(shapes_.back().get(),
                              ToBt(X_body_link_[static_cast<size_t>(l)] * geometry.X_link_shape));
        body.shape_links.push_back(l);
      }
    }
    if (children.empty()) continue;
    auto compound = std::make_unique<btCompoundShape>(/*enableDynamicAabbTree=*/true,
                                                      static_cast<int>(children.size()));
    for (const auto& [shape, X_body_shape] : children) compound->addChildShape(X_body_shape, shape);
    auto collider = std::make_unique<btMultiBodyLinkCollider>(multibody_.get(), b - 1);
    collider->setCollisionShape(compound.get());
    shapes_.push_back(std::move(compound));
    collider->setFriction(options_.friction);
    collider->setRestitution(options_.restitution);
    collider->setActivationState(DISABLE_DEACTIVATION);
    collider->setUserPointer(this);
    collider->setUserIndex(b);
    collider->setUserIndex2(kColliderTag);
    // A bolted base is static for the broadphase: it never collides with the ground.
    const bool static_base = b == 0 && options_.fixed_base;
    const int group =
        static_base ? int(btBroadphaseProxy::StaticFilter) : int(btBroadphaseProxy::DefaultFilter);
    const int mask = static_base
                         ? int(btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter)
                         : int(btBroadphaseProxy::AllFilter);
    collider_filters.emplace_back(group, mask);
    body.collider = collider.get();
    if (b == 0) {
      multibody_->setBaseCollider(collider.get());
    } else {
      multibody_->getLink(b - 1).m_collider = collider.get();
    }
    colliders_.push_back(std::move(collider));
  }

  // Self-collision filter: nearest ancestor body that has geometry.
  may_collide_.assign(static_cast<size_t>(num_bodies * num_bodies), 0);
  if (options_.self_collision) {
    auto has_geometry = [&](int b) { return !bodies_[static_cast<size_t>(b)].shape_links.empty(); };
    std::vector<int> geometric_ancestor(static_cast<size_t>(num_bodies), -1);
    for (int b = 0; b < num_bodies; ++b) {
      int p = bodies_[static_cast<size_t>(b)].parent_body;
      while (p >= 0 && !has_geometry(p)) p = bodies_[static_cast<size_t>(p)].parent_body;
      geometric_ancestor[static_cast<size_t>(b)] = p;
    }
    for (int a = 0; a < num_bodies; ++a) {
      for (int b = 0; b < num_bodies; ++b) {
        const bool adjacent = geometric_ancestor[static_cast<size_t>(a)] == b ||
                              geometric_ancestor[static_cast<size_t>(b)] == a;
        may_collide_[static_cast<size_t>(a * num_bodies + b)] = a != b && !adjacent;
      }
    }
    for (const auto& [la, lb] : excluded_links) {
      const int a = link_body_[static_cast<size_t>(la)];
      const int b = link_body_[static_cast<size_t>(lb)];
      may_collide_[static_cast<size_t>(a * num_bodies + b)] = 0;
      may_collide_[static_cast<size_t>(b * num_bodies + a)] = 0;
    }
  }

  // Bullet solves a multibody's constraints (limits, implicit PD) per simulation island, and
  // islands are made of colliders: a robot without any geometry still needs one. An empty shape
  // on the base that takes part in no pair.
  if (colliders_.empty()) {
    shapes_.push_back(std::make_unique<btEmptyShape>());
    auto collider = std::make_unique<btMultiBodyLinkCollider>(multibody_.get(), -1);
    collider->setCollisionShape(shapes_.back().get());
    collider->setActivationState(DISABLE_DEACTIVATION);
    collider->setUserPointer(this);
    collider->setUserIndex(0);
    collider->setUserIndex2(kColliderTag);
    multibody_->setBaseCollider(collider.get());
    bodies_[0].collider = collider.get();
    colliders_.push_back(std::move(collider));
    collider_filters.emplace_back(0, 0);
  }
  {
    btAlignedObjectArray<btQuaternion> world_to_local;
    btAlignedObjectArray<btVector3> local_origin;
    multibody_->updateCollisionObjectWorldTransforms(world_to_local, local_origin);
  }
  for (size_t c = 0; c < colliders_.size(); ++c) {
    dynamics->addCollisionObject(colliders_[c].get(), collider_filters[c].first,
                                 collider_filters[c].second);
  }

  // Joint limits as constraints.
  body_of_q_.assign(static_cast<size_t>(nq), -1);
  for (int b = 1; b < num_bodies; ++b) {
    const Body& body = bodies_[static_cast<size_t>(b)];
    if (body.q_index < 0) continue;
    body_of_q_[static_cast<size_t>(body.q_index)] = b;
    const Joint& joint = joints[static_cast<size_t>(body.joint)];
    const bool limited = joint.type == JointType::kRevolute || joint.type == JointType::kPrismatic;
    if (options_.joint_limits && limited && std::isfinite(joint.lower) &&
        std::isfinite(joint.upper)) {
      limits_.push_back(
          std::make_unique<NearLimitConstraint>(multibody_.get(), b - 1, joint.lower, joint.upper));
      dynamics->addMultiBodyConstraint(limits_.back().get());
    }
  }

  if (options_.pd_mode == PdMode::kImplicit) {
    pd_constraints_.resize(static_cast<size_t>(nq));
    for (int k = 0; k < nq; ++k) {
      const int b = body_of_q_[static_cast<size_t>(k)];
      if (b < 0) continue;
      auto constraint = std::make_unique<PdConstraint>(multibody_.get(), b - 1);
      constraint->finalizeMultiDof();
      dynamics->addMultiBodyConstraint(constraint.get());
      pd_constraints_[static_cast<size_t>(k)] = std::move(constraint);
    }
  }

  if (options_.pd_mode == PdMode::kStableContact) {
    // The static part of the prediction's tree: parents, coordinates, masses, inertias.
    tree_.resize(static_cast<size_t>(num_bodies));
    may_support_.assign(static_cast<size_t>(num_bodies), support_links.empty() ? 1 : 0);
    held_.assign(static_cast<size_t>(num_bodies), 0);
    X_world_held_.assign(static_cast<size_t>(num_bodies), Eigen::Isometry3d::Identity());
    for (int l : support_links)
      may_support_[static_cast<size_t>(link_body_[static_cast<size_t>(l)])] = 1;
    for (int b = 0; b < num_bodies; ++b) {
      const Body& body = bodies_[static_cast<size_t>(b)];
      TreeBody& node = tree_[static_cast<size_t>(b)];
      node.parent = body.parent_body;
      node.mass_kg = body.mass_kg;
      if (body.q_index >= 0) {
        node.coordinate = static_cast<int>(q_of_coordinate_.size());
        node.prismatic = joints[static_cast<size_t>(body.joint)].type == JointType::kPrismatic;
        q_of_coordinate_.push_back(body.q_index);
      }
    }
  }

  effort_limits_ = model_.effort_limits();
  kp_ = Eigen::VectorXd::Zero(nq);
  kd_ = Eigen::VectorXd::Zero(nq);
  q_ref_ = Eigen::VectorXd::Zero(nq);
  v_ref_ = Eigen::VectorXd::Zero(nq);
  tau_ff_ = Eigen::VectorXd::Zero(nq);
  applied_torques_ = Eigen::VectorXd::Zero(nq);
  last_pd_torques_ = Eigen::VectorXd::Zero(nq);
  saturated_ = Eigen::ArrayX<bool>::Constant(nq, false);
  saturation_counts_ = Eigen::VectorXi::Zero(nq);

  SetState(Eigen::Isometry3d::Identity(), model_.default_positions());
}

void SimRobot::SetState(const Eigen::Isometry3d& X_world_root, const Eigen::VectorXd& q,
                        const Eigen::VectorXd* v, const BaseVelocity* base_velocity) {
  Require(q.size() == model_.num_positions(), "SetState: q has the wrong size");
  Require(v == nullptr || v->size() == model_.num_positions(), "SetState: v has the wrong size");
  const Eigen::Isometry3d X_world_base = X_world_root * bodies_[0].X_anchor_body;
  multibody_->setBaseWorldTransform(ToBt(X_world_base));
  for (size_t k = 0; k < body_of_q_.size(); ++k) {
    const int b = body_of_q_[k];
    if (b < 0) continue;
    const auto index = static_cast<Eigen::Index>(k);
    multibody_->setJointPos(b - 1, q[index]);
    multibody_->setJointVel(b - 1, v != nullptr ? (*v)[index] : 0.0);
  }
  if (base_velocity != nullptr && !options_.fixed_base) {
    const Eigen::Vector3d r_root_com = X_world_base.translation() - X_world_root.translation();
    multibody_->setBaseVel(
        ToBt(base_velocity->v_world_root + base_velocity->w_world_root.cross(r_root_com)));
    multibody_->setBaseOmega(ToBt(base_velocity->w_world_root));
  } else {
    multibody_->setBaseVel(btVector3(0, 0, 0));
    multibody_->setBaseOmega(btVector3(0, 0, 0));
  }
  multibody_->clearForcesAndTorques();
  ReleaseHolds();
  // A new state: last step's PD torques are no guess for it.
  if (last_pd_torques_.size() > 0) last_pd_torques_.setZero();
  btAlignedObjectArray<btQuaternion> world_to_local;
  btAlignedObjectArray<btVector3> local_origin;
  multibody_->updateCollisionObjectWorldTransforms(world_to_local, local_origin);
}

void SimRobot::BodyPosesWorld(std::vector<Eigen::Isometry3d>* X_world_body) const {
  // Bullet's forwardKinematics, from its cached joint transforms, without writing into the
  // multibody: rotations are world→local and must be inverted.
  const int num_bodies = static_cast<int>(bodies_.size());
  X_world_body->resize(static_cast<size_t>(num_bodies));
  std::vector<btQuaternion> world_to_local(static_cast<size_t>(num_bodies));
  std::vector<btVector3> origin(static_cast<size_t>(num_bodies));
  world_to_local[0] = multibody_->getWorldToBaseRot();
  origin[0] = multibody_->getBasePos();
  for (int i = 0; i + 1 < num_bodies; ++i) {
    const auto parent = static_cast<size_t>(multibody_->getParent(i) + 1);
    const auto self = static_cast<size_t>(i + 1);
    world_to_local[self] = multibody_->getParentToLocalRot(i) * world_to_local[parent];
    origin[self] =
        origin[parent] + quatRotate(world_to_local[self].inverse(), multibody_->getRVector(i));
  }
  for (size_t b = 0; b < static_cast<size_t>(num_bodies); ++b) {
    Eigen::Isometry3d& X = (*X_world_body)[b];
    X.setIdentity();
    X.linear() = ToEigen(world_to_local[b]).normalized().conjugate().toRotationMatrix();
    X.translation() = ToEigen(origin[b]);
  }
}

void SimRobot::LinkPoses(std::vector<Eigen::Isometry3d>* X_world_link) const {
  std::vector<Eigen::Isometry3d> X_world_body;
  BodyPosesWorld(&X_world_body);
  X_world_link->resize(X_body_link_.size());
  for (size_t l = 0; l < X_body_link_.size(); ++l) {
    (*X_world_link)[l] = X_world_body[static_cast<size_t>(link_body_[l])] * X_body_link_[l];
  }
}

std::vector<Eigen::Isometry3d> SimRobot::LinkPoses() const {
  std::vector<Eigen::Isometry3d> poses;
  LinkPoses(&poses);
  return poses;
}

Eigen::VectorXd SimRobot::JointPositions() const {
  Eigen::VectorXd q = locked_q_;
  for (size_t k = 0; k < body_of_q_.size(); ++k) {
    const int b = body_of_q_[k];
    if (b >= 0) q[static_cast<Eigen::Index>(k)] = multibody_->getJointPos(b - 1);
  }
  return q;
}

Eigen::VectorXd SimRobot::JointVelocities() const {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(model_.num_positions());
  for (size_t k = 0; k < body_of_q_.size(); ++k) {
    const int b = body_of_q_[k];
    if (b >= 0) v[static_cast<Eigen::Index>(k)] = multibody_->getJointVel(b - 1);
  }
  return v;
}

Eigen::Isometry3d SimRobot::BasePose() const {
  Eigen::Isometry3d X_world_base = Eigen::Isometry3d::Identity();
  X_world_base.linear() =
      ToEigen(multibody_->getWorldToBaseRot()).normalized().conjugate().toRotationMatrix();
  X_world_base.translation() = ToEigen(multibody_->getBasePos());
  return X_world_base * X_body_link_[0];
}

BaseVelocity SimRobot::BaseVelocityWorld() const {
  BaseVelocity velocity;
  if (options_.fixed_base) return velocity;
  const Eigen::Vector3d w = ToEigen(multibody_->getBaseOmega());
  const Eigen::Vector3d r_com_root = BasePose().translation() - ToEigen(multibody_->getBasePos());
  velocity.w_world_root = w;
  velocity.v_world_root = ToEigen(multibody_->getBaseVel()) + w.cross(r_com_root);
  return velocity;
}

Eigen::Vector3d SimRobot::CenterOfMassWorld() const {
  std::vector<Eigen::Isometry3d> X_world_body;
  BodyPosesWorld(&X_world_body);
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
  double total = 0.0;
  for (size_t b = 0; b < bodies_.size(); ++b) {
    weighted += bodies_[b].mass_kg * X_world_body[b].translation();
    total += bodies_[b].mass_kg;
  }
  return total > 0.0 ? Eigen::Vector3d(weighted / total) : BasePose().translation();
}

void SimRobot::SetPdGains(const Eigen::VectorXd& kp, const Eigen::VectorXd& kd) {
  Require(kp.size() == model_.num_positions() && kd.size() == model_.num_positions(),
          "SetPdGains: kp and kd need one entry per coordinate of q");
  kp_ = kp;
  kd_ = kd;
}

void SimRobot::SetPdTargets(const Eigen::VectorXd& q_ref, const Eigen::VectorXd& v_ref,
                            const Eigen::VectorXd* tau_ff) {
  const Eigen::Index nq = model_.num_positions();
  Require(q_ref.size() == nq && v_ref.size() == nq,
          "SetPdTargets: q_ref and v_ref have the wrong size");
  Require(tau_ff == nullptr || tau_ff->size() == nq, "SetPdTargets: tau_ff has the wrong size");
  q_ref_ = q_ref;
  v_ref_ = v_ref;
  if (tau_ff != nullptr) {
    tau_ff_ = *tau_ff;
  } else {
    tau_ff_.setZero();
  }
  pd_enabled_ = true;
}

void SimRobot::DisablePd() {
  pd_enabled_ = false;
  last_pd_torques_.setZero();
  for (auto& pd : pd_constraints_) {
    if (pd) static_cast<PdConstraint*>(pd.get())->Disable();
  }
}

bool SimRobot::PlanStep(double dt_s) {
  if (!pd_enabled_ || options_.pd_mode != PdMode::kStableContact || !options_.hold_supports ||
      options_.fixed_base) {
    return false;
  }
  PlanHold(dt_s);
  return !hold_planned_;
}

void SimRobot::ApplyPd(double dt_s, bool new_step) {
  applied_torques_.setZero();
  if (new_step) {
    saturated_.setConstant(false);
    step_held_ = options_.hold_supports && options_.pd_mode == PdMode::kStableContact &&
                 !options_.fixed_base;
  }
  if (!pd_enabled_) {
    ReleaseHolds();
    return;
  }
  if (options_.pd_mode == PdMode::kStableContact) {
    ApplyStableContactPd(dt_s);
    return;
  }
  const bool implicit = options_.pd_mode == PdMode::kImplicit;
  for (size_t k = 0; k < body_of_q_.size(); ++k) {
    const int b = body_of_q_[k];
    if (b < 0) continue;
    const auto i = static_cast<Eigen::Index>(k);
    const double limit =
        effort_limits_[i] > 0.0 ? effort_limits_[i] : std::numeric_limits<double>::infinity();
    if (implicit) {
      // The feed-forward part is explicit; the PD part gets what is left of the effort. With
      // warm starting, last step's PD torque is applied explicitly too and the constraint row
      // solves only the correction (see PdConstraint).
      const double ff = std::clamp(tau_ff_[i], -limit, limit);
      const double warm = options_.warm_start_implicit_pd
                              ? std::clamp(last_pd_torques_[i], -limit - ff, limit - ff)
                              : 0.0;
      static_cast<PdConstraint*>(pd_constraints_[k].get())
          ->Set(kp_[i], kd_[i], q_ref_[i], v_ref_[i], -limit - ff - warm, limit - ff - warm, warm);
      if (ff + warm != 0.0) multibody_->addJointTorque(b - 1, ff + warm);
      applied_torques_[i] = ff + warm;
      continue;
    }
    const double q = multibody_->getJointPos(b - 1);
    const double v = multibody_->getJointVel(b - 1);
    double tau = kp_[i] * (q_ref_[i] - q) + kd_[i] * (v_ref_[i] - v) + tau_ff_[i];
    if (std::abs(tau) > limit) {
      tau = std::copysign(limit, tau);
      saturated_[i] = true;
    }
    applied_torques_[i] = tau;
    multibody_->addJointTorque(b - 1, tau);
  }
}

void SimRobot::PredictStableContact() {
  // The tree at the current state: Bullet body frames are at the centre of mass along the
  // principal axes; joint axes pass through the anchor link's URDF frame origin.
  BodyPosesWorld(&X_world_body_);
  for (size_t b = 0; b < tree_.size(); ++b) {
    const Body& body = bodies_[b];
    TreeBody& node = tree_[b];
    const Eigen::Isometry3d& X = X_world_body_[b];
    node.p_world_com = X.translation();
    node.I_world_com = X.linear() * body.principal_inertia.asDiagonal() * X.linear().transpose();
    if (node.coordinate >= 0) {
      const Eigen::Isometry3d X_world_anchor =
          X * X_body_link_[static_cast<size_t>(body.anchor_link)];
      node.axis_world = X_world_anchor.linear() * model_.joint(body.joint).axis.normalized();
      node.p_world_joint = X_world_anchor.translation();
    }
  }
  // Supports: the bodies that may be one and touched the ground in the last step.
  supports_.clear();
  if (options_.fixed_base) supports_.push_back(0);
  ground_ = GroundContacts();
  for (const Contact& contact : ground_) {
    const int b = link_body_[static_cast<size_t>(contact.link_a)];
    if (may_support_[static_cast<size_t>(b)] &&
        std::find(supports_.begin(), supports_.end(), b) == supports_.end()) {
      supports_.push_back(b);
    }
  }
  std::sort(supports_.begin(), supports_.end());

  const auto n = static_cast<Eigen::Index>(q_of_coordinate_.size());
  spd_kp_.resize(n);
  spd_kd_.resize(n);
  spd_q_error_.resize(n);
  spd_v_.resize(n);
  spd_v_ref_.resize(n);
  spd_tau_ff_.resize(n);
  for (Eigen::Index c = 0; c < n; ++c) {
    const auto i = static_cast<Eigen::Index>(q_of_coordinate_[static_cast<size_t>(c)]);
    const int link = body_of_q_[static_cast<size_t>(i)] - 1;
    spd_kp_[c] = kp_[i];
    spd_kd_[c] = kd_[i];
    spd_q_error_[c] = q_ref_[i] - multibody_->getJointPos(link);
    spd_v_[c] = multibody_->getJointVel(link);
    spd_v_ref_[c] = v_ref_[i];
    spd_tau_ff_[c] = tau_ff_[i];
  }
  // Base velocity at the reference point, the base's centre of mass: Bullet's own.
  base_velocity_ << ToEigen(multibody_->getBaseOmega()), ToEigen(multibody_->getBaseVel());
  stable_pd_.ComputeDynamics(tree_, static_cast<int>(n), tree_[0].p_world_com,
                             world_->options().gravity_world);
}

void SimRobot::ApplyStableContactPd(double dt_s) {
  if (options_.hold_supports && !options_.fixed_base) {
    ApplyHeldSupportPd(dt_s);
    return;
  }
  PredictStableContact();
  const auto n = static_cast<Eigen::Index>(q_of_coordinate_.size());
  const Eigen::VectorXd& tau =
      stable_pd_.Torques(tree_, supports_, spd_kp_, spd_kd_, spd_q_error_, spd_v_, spd_v_ref_,
                         spd_tau_ff_, base_velocity_, dt_s);
  for (Eigen::Index c = 0; c < n; ++c) {
    const auto i = static_cast<Eigen::Index>(q_of_coordinate_[static_cast<size_t>(c)]);
    const double limit =
        effort_limits_[i] > 0.0 ? effort_limits_[i] : std::numeric_limits<double>::infinity();
    double torque = tau[c];
    if (std::abs(torque) > limit) {
      torque = std::copysign(limit, torque);
      saturated_[i] = true;
    }
    applied_torques_[i] = torque;
    multibody_->addJointTorque(body_of_q_[static_cast<size_t>(i)] - 1, torque);
  }
}

void SimRobot::PlanHold(double dt) {
  PredictStableContact();
  const Eigen::Vector3d& p_ref = tree_[0].p_world_com;
  // Each support ends the step at rest, less the part of its pose error (from its hold pose)
  // corrected per step. A support not held in the last step is held where it is.
  support_velocity_.resize(static_cast<Eigen::Index>(6 * supports_.size()));
  const double gain = options_.hold_correction / dt;
  for (size_t s = 0; s < supports_.size(); ++s) {
    const auto b = static_cast<size_t>(supports_[s]);
    const Eigen::Isometry3d& X = X_world_body_[b];
    if (!held_[b]) X_world_held_[b] = X;
    const Eigen::Isometry3d& X_hold = X_world_held_[b];
    const Eigen::AngleAxisd rotation(X_hold.linear() * X.linear().transpose());
    const Eigen::Vector3d w = gain * rotation.angle() * rotation.axis();
    const Eigen::Vector3d v_body = gain * (X_hold.translation() - X.translation());
    support_velocity_.segment<3>(static_cast<Eigen::Index>(6 * s)) = w;
    support_velocity_.segment<3>(static_cast<Eigen::Index>(6 * s + 3)) =
        v_body - w.cross(X.translation() - p_ref);
  }
  const auto n = static_cast<Eigen::Index>(q_of_coordinate_.size());
  spd_effort_.resize(n);
  for (Eigen::Index c = 0; c < n; ++c) {
    spd_effort_[c] = effort_limits_[q_of_coordinate_[static_cast<size_t>(c)]];
  }
  stable_pd_.ClampedTorques(tree_, supports_, spd_kp_, spd_kd_, spd_q_error_, spd_v_, spd_v_ref_,
                            spd_tau_ff_, base_velocity_, dt, spd_effort_, &support_velocity_);
  hold_planned_ = !supports_.empty() && stable_pd_.consistent() && HoldIsFeasible(ground_);
  planned_dt_s_ = dt;
  planned_ = true;
}

void SimRobot::ApplyHeldSupportPd(double dt_s) {
  if (!planned_ || planned_dt_s_ != dt_s) PlanHold(dt_s);
  planned_ = false;
  const bool hold = hold_planned_;
  const Eigen::Vector3d& p_ref = tree_[0].p_world_com;
  const Eigen::VectorXd& tau = stable_pd_.torques();
  const auto n = static_cast<Eigen::Index>(q_of_coordinate_.size());

  held_list_.clear();
  held_normal_force_n_.clear();
  for (size_t b = 0; b < bodies_.size(); ++b) {
    const bool now =
        hold && std::binary_search(supports_.begin(), supports_.end(), static_cast<int>(b));
    if ((held_[b] != 0) != now) SetContactResponse(static_cast<int>(b), !now);
    held_[b] = now ? 1 : 0;
  }
  step_held_ = step_held_ && hold;
  if (hold) {
    const Eigen::VectorXd& wrenches = stable_pd_.support_wrenches();
    for (size_t s = 0; s < supports_.size(); ++s) {
      const int b = supports_[s];
      const Eigen::Vector3d moment_ref = wrenches.segment<3>(static_cast<Eigen::Index>(6 * s));
      const Eigen::Vector3d force = wrenches.segment<3>(static_cast<Eigen::Index>(6 * s + 3));
      // Bullet takes link forces at the body's centre of mass.
      const Eigen::Vector3d& p_com = X_world_body_[static_cast<size_t>(b)].translation();
      const Eigen::Vector3d moment_com = moment_ref - (p_com - p_ref).cross(force);
      if (b == 0) {
        multibody_->addBaseForce(ToBt(force));
        multibody_->addBaseTorque(ToBt(moment_com));
      } else {
        multibody_->addLinkForce(b - 1, ToBt(force));
        multibody_->addLinkTorque(b - 1, ToBt(moment_com));
      }
      held_list_.push_back(b);
      held_normal_force_n_.push_back(force.z());
    }
  }
  const Eigen::ArrayX<bool>& clamped = stable_pd_.saturated();
  for (Eigen::Index c = 0; c < n; ++c) {
    const auto i = static_cast<Eigen::Index>(q_of_coordinate_[static_cast<size_t>(c)]);
    const double torque = tau[c];
    if (clamped[c]) {
      saturated_[i] = true;
    }
    applied_torques_[i] = torque;
    multibody_->addJointTorque(body_of_q_[static_cast<size_t>(i)] - 1, torque);
  }
}

namespace {

// A point of a support touches the floor when it is at most this far from it (m).
constexpr double kHoldTouchDistance = 1e-4;

// Twice the signed area of triangle (o, a, b): positive when b is left of o→a.
double Cross2(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Convex hull of `points`, counter-clockwise (Andrew's monotone chain); collinear points
// dropped.
std::vector<Eigen::Vector2d> ConvexHull(std::vector<Eigen::Vector2d> points) {
  std::sort(points.begin(), points.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (points.size() < 3) return points;
  std::vector<Eigen::Vector2d> hull(2 * points.size());
  size_t k = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    while (k >= 2 && Cross2(hull[k - 2], hull[k - 1], points[i]) <= 1e-12) --k;
    hull[k++] = points[i];
  }
  for (size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && Cross2(hull[k - 2], hull[k - 1], points[i]) <= 1e-12) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
  return hull;
}

}  // namespace

bool SimRobot::HoldIsFeasible(const std::vector<Contact>& ground) const {
  const double mu = world_->options().ground_friction * options_.friction;
  const Eigen::Vector3d& p_ref = tree_[0].p_world_com;
  const Eigen::VectorXd& wrenches = stable_pd_.support_wrenches();
  std::vector<Eigen::Vector2d> points;
  for (size_t s = 0; s < supports_.size(); ++s) {
    const int b = supports_[s];
    const Eigen::Vector3d n_ref = wrenches.segment<3>(static_cast<Eigen::Index>(6 * s));
    const Eigen::Vector3d force = wrenches.segment<3>(static_cast<Eigen::Index>(6 * s + 3));
    // Unilateral: the floor pushes, within the friction cone.
    if (!(force.z() > 0.0) || !(force.head<2>().norm() <= mu * force.z())) return false;
    // The support polygon: this body's points touching a level floor (a hold never starts
    // in the air).
    points.clear();
    double floor_z = 0.0;
    for (const Contact& contact : ground) {
      if (link_body_[static_cast<size_t>(contact.link_a)] != b) continue;
      if (contact.distance_m > kHoldTouchDistance) continue;
      if (contact.normal_world.z() < 0.99) return false;  // not a level floor
      points.push_back(contact.p_world_a.head<2>());
      floor_z += contact.p_world_b.z();
    }
    if (points.size() < 3) return false;
    floor_z /= static_cast<double>(points.size());
    const std::vector<Eigen::Vector2d> hull = ConvexHull(points);
    if (hull.size() < 3) return false;
    // Centre of pressure: the point of the floor about which the wrench has no horizontal
    // moment.
    const double dz = floor_z - p_ref.z();
    const Eigen::Vector3d cop(p_ref.x() + (dz * force.x() - n_ref.y()) / force.z(),
                              p_ref.y() + (n_ref.x() + dz * force.y()) / force.z(), floor_z);
    const Eigen::Vector2d c = cop.head<2>();
    double mean_radius = 0.0;
    for (size_t i = 0; i < hull.size(); ++i) {
      const Eigen::Vector2d& a = hull[i];
      const Eigen::Vector2d& e = hull[(i + 1) % hull.size()];
      const double length = (e - a).norm();
      if (!(length > 0.0)) return false;
      if (Cross2(a, e, c) / length < options_.hold_cop_margin_m) return false;
      mean_radius += (a - c).norm() / static_cast<double>(hull.size());
    }
    // Friction: lateral force and torsion about the vertical through the centre of pressure
    // inside an elliptic limit surface, the torsion capacity being μ f_z times a lever of half
    // the mean distance of the polygon's vertices from the centre of pressure (for the
    // humanoid58 sole, 0.22 m × 0.10 m, 5–35 % under the mean distance of a uniformly pressed
    // sole from it, the lever of sliding friction).
    const Eigen::Vector3d n_cop = n_ref - (cop - p_ref).cross(force);
    const double lateral = force.head<2>().norm() / (mu * force.z());
    const double torsion = std::abs(n_cop.z()) / (mu * force.z() * 0.5 * mean_radius);
    if (lateral * lateral + torsion * torsion > 1.0) return false;
  }
  return true;
}

void SimRobot::SetContactResponse(int body, bool respond) {
  btMultiBodyLinkCollider* collider = bodies_[static_cast<size_t>(body)].collider;
  if (collider == nullptr) return;
  const int flags = collider->getCollisionFlags();
  collider->setCollisionFlags(respond ? flags & ~btCollisionObject::CF_NO_CONTACT_RESPONSE
                                      : flags | btCollisionObject::CF_NO_CONTACT_RESPONSE);
}

void SimRobot::ReleaseHolds() {
  for (size_t b = 0; b < held_.size(); ++b) {
    if (held_[b]) SetContactResponse(static_cast<int>(b), true);
    held_[b] = 0;
  }
  held_list_.clear();
  held_normal_force_n_.clear();
}

void SimRobot::EndStep() {
  if (step_held_ && pd_enabled_) ++held_steps_;
  for (Eigen::Index i = 0; i < saturated_.size(); ++i) {
    if (saturated_[i]) ++saturation_counts_[i];
  }
}

void SimRobot::AfterStep(double dt_s) {
  if (!held_list_.empty()) {
    // Bullet solved no rows for held supports: their points report the hold's normal force,
    // split evenly.
    btDispatcher* dispatcher = world_->bullet_world()->getDispatcher();
    for (size_t h = 0; h < held_list_.size(); ++h) {
      const btCollisionObject* collider = bodies_[static_cast<size_t>(held_list_[h])].collider;
      int count = 0;
      for (int pass = 0; pass < 2; ++pass) {
        for (int m = 0; m < dispatcher->getNumManifolds(); ++m) {
          btPersistentManifold* manifold = dispatcher->getManifoldByIndexInternal(m);
          if (manifold->getBody0() != collider && manifold->getBody1() != collider) continue;
          for (int p = 0; p < manifold->getNumContacts(); ++p) {
            if (pass == 0) {
              ++count;
            } else {
              manifold->getContactPoint(p).m_appliedImpulse =
                  held_normal_force_n_[h] * dt_s / count;
            }
          }
        }
        if (count == 0) break;
      }
    }
  }
  if (!pd_enabled_ || options_.pd_mode != PdMode::kImplicit) return;
  const double dt = dt_s;
  for (size_t k = 0; k < pd_constraints_.size(); ++k) {
    if (!pd_constraints_[k]) continue;
    const auto i = static_cast<Eigen::Index>(k);
    const double tau_pd = pd_constraints_[k]->getAppliedImpulse(0) / dt;
    applied_torques_[i] += tau_pd;
    const double limit = effort_limits_[i];
    const double ff = limit > 0.0 ? std::clamp(tau_ff_[i], -limit, limit) : tau_ff_[i];
    last_pd_torques_[i] = applied_torques_[i] - ff;
    if (limit > 0.0 && std::abs(applied_torques_[i]) >= limit * (1.0 - 1e-9)) {
      saturated_[i] = true;
    }
  }
}

bool SimRobot::StateIsFinite() const {
  if (!ToEigen(multibody_->getBasePos()).allFinite()) return false;
  const btQuaternion& r = multibody_->getWorldToBaseRot();
  if (!std::isfinite(r.x()) || !std::isfinite(r.y()) || !std::isfinite(r.z()) ||
      !std::isfinite(r.w())) {
    return false;
  }
  const int num_dofs = multibody_->getNumDofs();
  const btScalar* velocities = multibody_->getVelocityVector();
  for (int i = 0; i < 6 + num_dofs; ++i) {
    if (!std::isfinite(velocities[i])) return false;
  }
  for (int i = 0; i < multibody_->getNumLinks(); ++i) {
    if (multibody_->getLink(i).m_dofCount > 0 && !std::isfinite(multibody_->getJointPos(i))) {
      return false;
    }
  }
  return true;
}

int SimRobot::num_collision_shapes() const {
  int count = 0;
  for (const Body& body : bodies_) count += static_cast<int>(body.shape_links.size());
  return count;
}

bool SimRobot::BodiesMayCollide(int body_a, int body_b) const {
  const int n = static_cast<int>(bodies_.size());
  if (body_a < 0 || body_b < 0 || body_a >= n || body_b >= n) return false;
  return may_collide_[static_cast<size_t>(body_a * n + body_b)] != 0;
}

int SimRobot::LinkOfShape(int body, int shape_index) const {
  const std::vector<int>& shape_links = bodies_.at(static_cast<size_t>(body)).shape_links;
  if (shape_index >= 0 && shape_index < static_cast<int>(shape_links.size())) {
    return shape_links[static_cast<size_t>(shape_index)];
  }
  // Single-shape bodies and shapes Bullet did not index: the anchor link owns them.
  return shape_links.empty() ? bodies_[static_cast<size_t>(body)].anchor_link : shape_links[0];
}

namespace {

// One manifold point seen from this robot: A is ours.
struct PointView {
  int link_a = -1;
  int link_b = kEnvironment;
  double distance_m = 0.0;
  Eigen::Vector3d p_world_a, p_world_b, normal_world;
  double impulse = 0.0;
};

}  // namespace

std::vector<Contact> SimRobot::QueryContacts(double max_distance_m) {
  world_->DetectCollisions();
  std::map<std::pair<int, int>, Contact> by_pair;
  btDispatcher* dispatcher = world_->bullet_world()->getDispatcher();
  for (int m = 0; m < dispatcher->getNumManifolds(); ++m) {
    const btPersistentManifold* manifold = dispatcher->getManifoldByIndexInternal(m);
    const btCollisionObject* object0 = manifold->getBody0();
    const btCollisionObject* object1 = manifold->getBody1();
    const bool ours0 =
        object0->getUserIndex2() == kColliderTag && object0->getUserPointer() == this;
    const bool ours1 =
        object1->getUserIndex2() == kColliderTag && object1->getUserPointer() == this;
    if (!ours0 && !ours1) continue;
    for (int p = 0; p < manifold->getNumContacts(); ++p) {
      const btManifoldPoint& point = manifold->getContactPoint(p);
      if (!(point.getDistance() < max_distance_m)) continue;
      PointView view;
      view.distance_m = point.getDistance();
      const int link0 = ours0 ? LinkOfShape(object0->getUserIndex(), point.m_index0) : kEnvironment;
      const int link1 = ours1 ? LinkOfShape(object1->getUserIndex(), point.m_index1) : kEnvironment;
      // Make A ours and, for self pairs, the lower link index.
      const bool swap = !ours0 || (ours1 && link1 < link0);
      view.link_a = swap ? link1 : link0;
      view.link_b = swap ? link0 : link1;
      view.p_world_a = ToEigen(swap ? point.getPositionWorldOnB() : point.getPositionWorldOnA());
      view.p_world_b = ToEigen(swap ? point.getPositionWorldOnA() : point.getPositionWorldOnB());
      view.normal_world = ToEigen(point.m_normalWorldOnB) * (swap ? -1.0 : 1.0);
      auto [it, inserted] = by_pair.try_emplace({view.link_a, view.link_b});
      Contact& contact = it->second;
      if (inserted || view.distance_m < contact.distance_m) {
        const int count = inserted ? 0 : contact.num_points;
        contact.link_a = view.link_a;
        contact.link_b = view.link_b;
        contact.distance_m = view.distance_m;
        contact.p_world_a = view.p_world_a;
        contact.p_world_b = view.p_world_b;
        contact.normal_world = view.normal_world;
        contact.num_points = count;
      }
      ++contact.num_points;
    }
  }
  std::vector<Contact> contacts;
  contacts.reserve(by_pair.size());
  for (auto& [key, contact] : by_pair) contacts.push_back(contact);
  return contacts;
}

std::vector<Contact> SimRobot::GroundContacts(double max_distance_m) const {
  std::vector<Contact> contacts;
  const btMultiBodyDynamicsWorld* dynamics = world_->bullet_world();
  const btDispatcher* dispatcher = dynamics->getDispatcher();
  const double dt = world_->last_step_dt_s();
  for (int m = 0; m < dispatcher->getNumManifolds(); ++m) {
    const btPersistentManifold* manifold =
        const_cast<btDispatcher*>(dispatcher)->getManifoldByIndexInternal(m);
    const btCollisionObject* object0 = manifold->getBody0();
    const btCollisionObject* object1 = manifold->getBody1();
    const bool robot0 = object0->getUserIndex2() == kColliderTag;
    const bool robot1 = object1->getUserIndex2() == kColliderTag;
    const bool ours0 = robot0 && object0->getUserPointer() == this;
    const bool ours1 = robot1 && object1->getUserPointer() == this;
    // Only pairs of one of our links with something that is no robot.
    const bool ground_pair = (ours0 && !robot1) || (ours1 && !robot0);
    if (!ground_pair) continue;
    for (int p = 0; p < manifold->getNumContacts(); ++p) {
      const btManifoldPoint& point = manifold->getContactPoint(p);
      const double force = point.getAppliedImpulse() / dt;
      if (!(point.getDistance() < max_distance_m) && !(force > 0.0)) continue;
      Contact contact;
      contact.link_a = ours0 ? LinkOfShape(object0->getUserIndex(), point.m_index0)
                             : LinkOfShape(object1->getUserIndex(), point.m_index1);
      contact.link_b = kEnvironment;
      contact.distance_m = point.getDistance();
      contact.p_world_a =
          ToEigen(ours0 ? point.getPositionWorldOnA() : point.getPositionWorldOnB());
      contact.p_world_b =
          ToEigen(ours0 ? point.getPositionWorldOnB() : point.getPositionWorldOnA());
      contact.normal_world = ToEigen(point.m_normalWorldOnB) * (ours0 ? 1.0 : -1.0);
      contact.normal_force_n = force;
      contact.num_points = 1;
      contacts.push_back(contact);
    }
  }
  std::stable_sort(contacts.begin(), contacts.end(),
                   [](const Contact& a, const Contact& b) { return a.link_a < b.link_a; });
  return contacts;
}

}  // namespace rehearse::sim
