#pragma once

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "core/robot/robot_model.h"
#include "sim/contact_stable_pd.h"
#include "sim/world.h"

class btCollisionShape;
class btMultiBody;
class btMultiBodyJointLimitConstraint;
class btMultiBodyConstraint;
class btMultiBodyLinkCollider;

namespace rehearse::sim {

/// Which URDF geometry becomes the robot's colliders.
enum class CollisionGeometrySource {
  /// The `<collision>` elements (the normal case).
  kCollision,
  /// The `<visual>` elements (meshes become convex hulls), for models whose collision geometry
  /// is missing or too coarse.
  kVisual,
};

/// How SimRobot turns PD gains into joint torques.
enum class PdMode {
  /// τ = kp (q_ref − q) + kd (v_ref − v) from the state at the start of each step, clamped to
  /// the effort limit and applied with addJointTorque. What a real joint controller running at
  /// the step rate does; diverges when kp or kd is too stiff for the joint's effective inertia
  /// at this dt (see StablePdGains in pd_gains.h).
  kExplicitTorque,
  /// The same PD law evaluated at the end of the step, τ = kp (q_ref − q⁺) + kd (v_ref − v⁺),
  /// solved by Bullet's constraint solver together with contacts and limits (one 1-DoF
  /// constraint row per joint whose impulse is bounded by effort_limit·dt). Unconditionally
  /// stable, so real actuator gains work at 240 Hz on 15 g finger links; the applied torque is
  /// the solver's impulse / dt (approximate to the solver's convergence).
  kImplicit,
  /// Stable PD with a contact-aware prediction (ContactStablePd in sim/contact_stable_pd.h):
  /// each step, before Bullet steps, the PD law of kImplicit, τ = kp (q_ref − q⁺) + kd (v_ref −
  /// v⁺), is evaluated with q⁺ and v⁺ predicted from the floating-base mass matrix and gravity,
  /// holding still the support links that touched the ground in the last step; the torque is
  /// clamped to the effort limit and applied with addJointTorque. Bullet's solver then sees
  /// only contacts and limits (no PD rows), so a step costs far less than with kImplicit. Stable
  /// at real actuator gains where kExplicitTorque diverges; the torque is exact (no solver
  /// convergence), the prediction approximate (Coriolis terms neglected, a support held still
  /// even when it is about to slide or lift).
  kStableContact,
};

/// How AddRobot turns a RobotModel into a Bullet multibody.
struct RobotBuildOptions {
  /// Bolt the root link to the world (true) or give the robot a free-floating base. A bolted
  /// root is static for the broadphase: it never collides with (or reports contact with) the
  /// ground.
  bool fixed_base = false;
  /// Fixed joints (and locked joints) merge their child link into the parent body: masses,
  /// inertias and colliders combined into one Bullet body (fewer bodies, faster). When false
  /// every model link is its own Bullet link joined by a Bullet fixed joint.
  bool merge_fixed_links = true;
  /// Joints (by name) simulated as fixed at the given position (rad or m), e.g. the fingers in
  /// fast physics replay. They keep their coordinate in q and report the lock value.
  std::map<std::string, double> locked_joints;
  /// Where colliders come from.
  CollisionGeometrySource collision_geometry = CollisionGeometrySource::kCollision;
  /// Collisions between links of this robot. A pair of bodies is skipped when one is the
  /// nearest ancestor *that has collision geometry* of the other (so adjacent links and links
  /// joined through geometry-less dummy links never produce permanent contacts), and when it
  /// is listed in excluded_collision_pairs.
  bool self_collision = true;
  /// Further link pairs (by link name) that never collide with each other.
  std::vector<std::pair<std::string, std::string>> excluded_collision_pairs;
  /// Collisions with the ground plane (and any other non-robot object).
  bool ground_collision = true;
  /// Position limits of revolute and prismatic joints as btMultiBodyJointLimitConstraint
  /// (continuous and locked joints have none).
  bool joint_limits = true;
  /// Friction coefficient of every link (multiplied by the ground's, see WorldOptions).
  double friction = 1.0;
  /// Restitution of every link.
  double restitution = 0.0;
  /// Collision margin of mesh convex hulls (m). Bullet inflates hulls outwards by it, so reported
  /// distances to hulls are this much smaller than the geometric distance.
  double mesh_margin_m = 0.001;
  /// Meshes whose exact hull has more vertices than this are simplified (see
  /// CachedConvexHullVertices).
  int max_hull_vertices = 100;
  /// How PD targets become torques (SetPdTargets).
  PdMode pd_mode = PdMode::kExplicitTorque;
  /// PdMode::kImplicit only: warm-start the PD rows. Each step applies the last step's PD torque
  /// (still within ±effort_limit) explicitly and the constraint solver solves only the
  /// correction, so the same PD law converges in far fewer solver iterations (with
  /// WorldOptions::warm_start_contacts, humanoid58 standing at 240 Hz: 20 iterations reach what
  /// 50 do not). The applied torque, its clamp and saturation are unchanged. SetState and
  /// DisablePd reset the warm start.
  bool warm_start_implicit_pd = false;
  /// PdMode::kStableContact only: links (by name) that the prediction holds still while any
  /// link of their Bullet body touched the ground in the last step (normally the feet). Empty:
  /// every body that touched the ground.
  std::vector<std::string> support_links;
  /// PdMode::kStableContact only: hold the supports with the prediction's own constraint
  /// instead of Bullet's contacts while a hold is physically possible. Each step the prediction
  /// (with the torques clamped at the effort limits and re-solved, see
  /// ContactStablePd::ClampedTorques) gives the wrench that keeps every support at the pose it
  /// had when its hold began. When, for every support, that wrench pushes (normal force > 0),
  /// stays inside the Coulomb friction cone (ground friction × friction), keeps its centre of
  /// pressure inside the support's polygon of ground contact points (at least
  /// hold_cop_margin_m from its edges) and its torsion within friction, the wrench is applied to
  /// the supports as an external force and Bullet solves no contact rows for them in that step
  /// (their colliders answer no contact); otherwise every support is released to Bullet's
  /// contacts for the step, as without this option, and the World takes that step in
  /// WorldOptions::release_substeps substeps. A support point counts for the polygon when it
  /// is within 0.1 mm of the floor, so a hold never starts in the air. Contacts of other links
  /// are untouched.
  /// A held support ends the step at rest, pulled back to its hold pose (drift from the
  /// neglected Coriolis terms) at hold_correction per step. Held support points report the
  /// support's normal force split evenly (GroundContacts).
  bool hold_supports = false;
  /// hold_supports: the centre of pressure must stay this far inside the support polygon (m).
  double hold_cop_margin_m = 0.005;
  /// hold_supports: the fraction of a held support's pose error removed per step (0–1).
  double hold_correction = 0.2;
  /// Bullet clamps every generalized velocity (joint rad/s or m/s, base m/s and rad/s) to this
  /// after each constraint impulse; Bullet's default of 100 is too low for a falling robot.
  double max_coordinate_velocity = 1000.0;
};

/// Linear and angular velocity of the root link frame, both in the world frame.
struct BaseVelocity {
  /// Velocity of the root link frame origin (m/s).
  Eigen::Vector3d v_world_root = Eigen::Vector3d::Zero();
  /// Angular velocity of the root link (rad/s).
  Eigen::Vector3d w_world_root = Eigen::Vector3d::Zero();
};

/// A contact between a link of this robot (A) and another link of it or the environment (B).
struct Contact {
  /// Model link index of A (index into RobotModel::links()).
  int link_a = -1;
  /// Model link index of B, or kEnvironment (-1) for the ground or any non-robot object.
  int link_b = -1;
  /// Signed distance (m) between the colliders: negative is penetration. For a query this is
  /// the minimum over the pair's points.
  double distance_m = 0.0;
  /// Witness points on A and on B in the world frame (m), those of the minimum distance.
  Eigen::Vector3d p_world_a = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_world_b = Eigen::Vector3d::Zero();
  /// Contact normal in the world frame, pointing from B towards A (unit).
  Eigen::Vector3d normal_world = Eigen::Vector3d::UnitZ();
  /// Normal force (N) from the last Step() (applied impulse over the last Bullet step); on a
  /// support held by RobotBuildOptions::hold_supports, the hold's normal force split evenly
  /// over the support's points; 0 for kinematic queries.
  double normal_force_n = 0.0;
  /// How many contact points the pair has under the distance threshold (1 for single points).
  int num_points = 1;
};

/// link_b of a contact with the ground or another non-robot object.
inline constexpr int kEnvironment = -1;

/// A robot in a World: a btMultiBody built from a RobotModel (see AddRobot). Owned by the World.
///
/// Frames: Bullet wants each body's frame at its centre of mass with axes along the principal
/// axes of inertia; URDF link frames are neither. SimRobot keeps the pose of every model link in
/// its Bullet body, and everything it reports (LinkPoses, BasePose, BaseVelocity, contacts) is
/// in URDF link frames, never Bullet's COM frames.
///
/// Coordinates: q and v are in the model's q order (RobotModel::num_positions()), joint angles
/// and velocities equal to Bullet's (revolute: rad about the URDF axis; prismatic: m along it).
///
/// Vectors of the wrong size are programming errors: the methods abort with a message.
class SimRobot {
 public:
  ~SimRobot();
  SimRobot(const SimRobot&) = delete;
  SimRobot& operator=(const SimRobot&) = delete;

  /// The model this robot was built from (a copy owned by the robot).
  const core::RobotModel& model() const { return model_; }
  const RobotBuildOptions& options() const { return options_; }
  World& world() { return *world_; }

  /// Sets the pose of the root link frame in the world, the joint positions q (model order;
  /// coordinates of locked joints are ignored and keep their lock value), the joint velocities
  /// (`v`, same order; zero when nullptr) and the base velocity (zero when nullptr), and moves
  /// every collider to match, so that QueryContacts can run without stepping (kinematic
  /// replay). With a fixed base the base pose is where the base is bolted from now on.
  void SetState(const Eigen::Isometry3d& X_world_root, const Eigen::VectorXd& q,
                const Eigen::VectorXd* v = nullptr, const BaseVelocity* base_velocity = nullptr);

  /// World pose of every model link's URDF frame, (*X_world_link)[i] for model().links()[i],
  /// including links merged into a parent body and links behind locked joints. Resized as
  /// needed. Computed from Bullet's current state.
  void LinkPoses(std::vector<Eigen::Isometry3d>* X_world_link) const;
  /// Convenience form of LinkPoses.
  std::vector<Eigen::Isometry3d> LinkPoses() const;

  /// Joint positions (rad or m) in model q order; locked joints report their lock value.
  Eigen::VectorXd JointPositions() const;
  /// Joint velocities (rad/s or m/s) in model q order; 0 for locked joints.
  Eigen::VectorXd JointVelocities() const;
  /// Pose of the root link frame in the world.
  Eigen::Isometry3d BasePose() const;
  /// Velocity of the root link frame in the world (zero for a fixed base).
  BaseVelocity BaseVelocityWorld() const;
  /// Centre of mass of the whole robot in the world (m).
  Eigen::Vector3d CenterOfMassWorld() const;

  /// PD gains per coordinate of q: kp in N·m/rad (revolute) or N/m (prismatic), kd in
  /// N·m·s/rad or N·s/m. Gains of locked joints are ignored. Both default to zero.
  void SetPdGains(const Eigen::VectorXd& kp, const Eigen::VectorXd& kd);
  /// Targets for PD tracking (model q order) and an optional feed-forward torque. From the next
  /// Step() on, every step applies τ = kp (q_ref − q) + kd (v_ref − v) + τ_ff, clamped to
  /// ±effort_limit of the joint: computed from the state at the start of the step and applied
  /// with addJointTorque (PdMode::kExplicitTorque), solved at the end of the step
  /// (PdMode::kImplicit), or evaluated at the predicted end of the step and applied with
  /// addJointTorque (PdMode::kStableContact).
  void SetPdTargets(const Eigen::VectorXd& q_ref, const Eigen::VectorXd& v_ref,
                    const Eigen::VectorXd* tau_ff = nullptr);
  /// Stops PD control: no joint torques from the next step on (the joints go limp).
  void DisablePd();
  /// Whether PD control is active.
  bool pd_enabled() const { return pd_enabled_; }
  /// Torque (N·m) or force (N) applied at each coordinate in the last step, after clamping; 0
  /// for locked joints and when PD is disabled.
  const Eigen::VectorXd& applied_torques() const { return applied_torques_; }
  /// Which coordinates were clamped at their effort limit in the last step.
  const Eigen::ArrayX<bool>& saturated() const { return saturated_; }
  /// Number of steps each coordinate has been clamped since construction or the last
  /// ResetSaturationCounts().
  const Eigen::VectorXi& saturation_counts() const { return saturation_counts_; }
  void ResetSaturationCounts() { saturation_counts_.setZero(); }

  /// Contacts of this robot at the current poses without stepping: runs
  /// World::DetectCollisions() (which clears cached contact points first) and returns one entry
  /// per touching pair (self pairs once, with link_a < link_b; pairs with the ground, and with
  /// any other robot, with link_b = kEnvironment), keeping only points with distance <
  /// max_distance_m, sorted by (link_a, link_b). Pairs the self-collision filter skips are never
  /// reported. Bullet only reports points closer than its contact breaking threshold (0.02 m),
  /// so max_distance_m above that finds nothing more.
  std::vector<Contact> QueryContacts(double max_distance_m = 0.0);

  /// Contact points of this robot with the ground (and other non-robot objects) from the last
  /// Step(), one entry per point, with its normal force, keeping points with distance <
  /// max_distance_m or a positive normal force. Positions are those at the start of that step.
  /// For support polygons and "which link touches the floor".
  std::vector<Contact> GroundContacts(double max_distance_m = 1e-3) const;

  /// Number of Bullet bodies (base + links) and of collision shapes, after merging.
  int num_bodies() const { return static_cast<int>(bodies_.size()); }
  int num_collision_shapes() const;
  /// Number of colliders that are convex hulls of meshes.
  int num_mesh_shapes() const { return num_mesh_shapes_; }
  /// Bullet body holding model link `link` (0 = base), for tests and debugging.
  int body_of_link(int link) const { return link_body_.at(static_cast<size_t>(link)); }
  /// Whether Bullet bodies a and b may collide under the self-collision filter.
  bool BodiesMayCollide(int body_a, int body_b) const;

  /// Every collider of a SimRobot has this user index 2, the robot as user pointer and its
  /// body index as user index.
  static constexpr int kColliderTag = 0x5e7;

  /// PdMode::kStableContact: the prediction of the last step (mass matrix, gravity term,
  /// predicted accelerations in the coordinates of its tree of Bullet bodies), for tests and
  /// debugging.
  const ContactStablePd& stable_pd() const { return stable_pd_; }
  /// PdMode::kStableContact: the Bullet bodies held still in the last step's prediction.
  const std::vector<int>& stable_pd_supports() const { return supports_; }

  /// PdMode::kStableContact with hold_supports: the Bullet bodies held by the prediction's
  /// constraint (not by Bullet's contacts) in the last step; empty when they were released.
  const std::vector<int>& held_supports() const { return held_list_; }
  /// Number of World steps since construction in which the supports were held throughout
  /// (hold_supports).
  int64_t held_steps() const { return held_steps_; }

  /// The Bullet multibody (owned by this robot), for code inside sim/.
  btMultiBody* bullet_multibody() { return multibody_.get(); }
  const btMultiBody* bullet_multibody() const { return multibody_.get(); }

 private:
  friend class World;
  friend SimRobot& AddRobot(World& world, const core::RobotModel& model,
                            const RobotBuildOptions& options);

  // One Bullet body: a model link (the anchor) and the links merged into it.
  struct Body {
    int anchor_link = -1;
    int parent_body = -1;
    // Model joint between the parent body and the anchor; -1 for the base.
    int joint = -1;
    // Coordinate of q driven by this body's Bullet joint; -1 for base, fixed and locked.
    int q_index = -1;
    // Pose of the Bullet body (COM, principal axes) frame in the anchor link frame.
    Eigen::Isometry3d X_anchor_body = Eigen::Isometry3d::Identity();
    double mass_kg = 0.0;
    Eigen::Vector3d principal_inertia = Eigen::Vector3d::Zero();
    // Model link of each child shape of the collider's compound, in order.
    std::vector<int> shape_links;
    btMultiBodyLinkCollider* collider = nullptr;
  };

  SimRobot(World* world, const core::RobotModel& model, const RobotBuildOptions& options);
  void Build();
  // Stable PD with held supports: plans the step of dt_s (prediction and hold decision) and
  // returns whether the supports must be released, i.e. the world should take the step in
  // substeps (WorldOptions::release_substeps). False for every other PD mode.
  bool PlanStep(double dt_s);
  // Applies PD control for a step (or substep) of dt_s; new_step is false for the second and
  // later substeps of one World::Step (saturation flags accumulate over them).
  void ApplyPd(double dt_s, bool new_step);
  // Counts the saturations of the Step that just ended.
  void EndStep();
  void PredictStableContact();
  void ApplyStableContactPd(double dt_s);
  void PlanHold(double dt_s);
  void ApplyHeldSupportPd(double dt_s);
  void ReleaseHolds();
  void AfterStep(double dt_s);
  bool StateIsFinite() const;
  // Model link of child shape `shape_index` of body `body` (-1 when unknown).
  int LinkOfShape(int body, int shape_index) const;
  void BodyPosesWorld(std::vector<Eigen::Isometry3d>* X_world_body) const;

  World* world_;
  core::RobotModel model_;
  RobotBuildOptions options_;
  std::vector<Body> bodies_;
  std::vector<int> link_body_;
  // Pose of each model link frame in its Bullet body frame.
  std::vector<Eigen::Isometry3d> X_body_link_;
  // Lock value per coordinate of q (NaN when not locked).
  Eigen::VectorXd locked_q_;
  // Body driven by each coordinate of q (-1 when locked).
  std::vector<int> body_of_q_;
  std::vector<char> may_collide_;  // num_bodies² flags
  int num_mesh_shapes_ = 0;

  std::unique_ptr<btMultiBody> multibody_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders_;
  std::vector<std::unique_ptr<btMultiBodyJointLimitConstraint>> limits_;
  // PdMode::kImplicit: one PD constraint per coordinate of q (nullptr for locked joints).
  std::vector<std::unique_ptr<btMultiBodyConstraint>> pd_constraints_;

  bool pd_enabled_ = false;
  Eigen::VectorXd kp_, kd_, q_ref_, v_ref_, tau_ff_, effort_limits_;
  Eigen::VectorXd applied_torques_;
  // PD torque (without feed-forward) of the last step, the warm start of the next.
  Eigen::VectorXd last_pd_torques_;
  Eigen::ArrayX<bool> saturated_;
  Eigen::VectorXi saturation_counts_;

  // PdMode::kStableContact: the tree of Bullet bodies handed to the prediction, which body may
  // be a support, the q index of each joint coordinate of the tree, and work space.
  ContactStablePd stable_pd_;
  std::vector<TreeBody> tree_;
  std::vector<char> may_support_;
  std::vector<int> supports_;
  std::vector<int> q_of_coordinate_;
  std::vector<Eigen::Isometry3d> X_world_body_;
  Eigen::VectorXd spd_kp_, spd_kd_, spd_q_error_, spd_v_, spd_v_ref_, spd_tau_ff_, spd_effort_;
  // hold_supports: per body whether it is held and its hold pose; the held bodies of the last
  // step with the normal force of each; the end-of-step velocity asked of each support.
  bool HoldIsFeasible(const std::vector<Contact>& ground) const;
  void SetContactResponse(int body, bool respond);
  std::vector<Contact> ground_;
  Eigen::Matrix<double, 6, 1> base_velocity_ = Eigen::Matrix<double, 6, 1>::Zero();
  bool planned_ = false;
  bool hold_planned_ = false;
  double planned_dt_s_ = 0.0;
  std::vector<char> held_;
  std::vector<Eigen::Isometry3d> X_world_held_;
  std::vector<int> held_list_;
  std::vector<double> held_normal_force_n_;
  int64_t held_steps_ = 0;
  bool step_held_ = false;
  Eigen::VectorXd support_velocity_;
};

/// Builds a Bullet multibody for `model` in `world` and returns it (owned by the world, valid
/// for the world's lifetime), at the model's default configuration with the root at the world
/// origin (use SetState to place it).
///
/// Joints: revolute, continuous and prismatic become Bullet joints of the same kind; fixed
/// joints are merged or kept (merge_fixed_links); locked joints become fixed at their lock
/// value. Masses and inertias of merged links are combined about the common centre of mass and
/// diagonalised; Bullet's damping is set to 0. Meshes become convex hulls (mesh_shapes.h).
///
/// Throws std::invalid_argument when a locked joint or an excluded pair names an unknown joint
/// or link, or a locked joint is fixed; std::runtime_error when a mesh cannot be read (message
/// names the file).
SimRobot& AddRobot(World& world, const core::RobotModel& model,
                   const RobotBuildOptions& options = {});

}  // namespace rehearse::sim
