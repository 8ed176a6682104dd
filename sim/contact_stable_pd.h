#pragma once

#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace rehearse::sim {

/// One rigid body of a floating-base kinematic tree at its current configuration, everything in
/// the world frame. Bodies are listed parents first; body 0 is the floating base.
struct TreeBody {
  /// Parent body (index into the tree); -1 for the base.
  int parent = -1;
  /// Joint coordinate (column among the n joint coordinates) moving this body relative to its
  /// parent; -1 for the base and for bodies welded to their parent.
  int coordinate = -1;
  /// The joint slides along axis_world (true) or turns about it (false).
  bool prismatic = false;
  /// Mass (kg); 0 for massless bodies.
  double mass_kg = 0.0;
  /// Centre of mass (m).
  Eigen::Vector3d p_world_com = Eigen::Vector3d::Zero();
  /// Rotational inertia about the centre of mass, world axes (kg·m²).
  Eigen::Matrix3d I_world_com = Eigen::Matrix3d::Zero();
  /// Unit joint axis.
  Eigen::Vector3d axis_world = Eigen::Vector3d::UnitZ();
  /// A point on the joint axis (m).
  Eigen::Vector3d p_world_joint = Eigen::Vector3d::Zero();
};

/// Stable PD with a contact-aware prediction: the PD torque of each joint evaluated at the end
/// of the step, τ = kp (q̄ − q − dt (q̇ + dt q̈)) + kd (v̄ − q̇ − dt q̈) + τ_ff (the law that
/// PdMode::kImplicit solves inside Bullet), where q̈ is the linearised prediction of the next
/// step's accelerations with the support bodies held still:
///
///     [M + dt·Kd + dt²·Kp   Jᵀ] [q̈]   [−h + τ₀ + τ_ff]
///     [J                     0] [λ] = [−J q̇ / dt     ]
///
/// with M the floating-base mass matrix, h the gravity generalized force (Coriolis and J̇q̇ are
/// neglected), τ₀ = kp (q̄ − q − dt q̇) + kd (v̄ − q̇), the gains zero on the base, and J the
/// 6-row Jacobians of the support bodies. The supports end the step at rest, J (q̇ + dt q̈) = 0,
/// as Bullet's velocity-level contacts make them; asking only J q̈ = 0 lets a foot that lands
/// with some velocity take an impulse the prediction never saw, and the legs oscillate. Holding the
/// feet still is what makes the ankle see the whole body as its load: with the free-floating M it
/// sees only the foot and the prediction cancels nearly all of its torque.
///
/// Coordinates: the 6 base coordinates come first, the angular then linear spatial velocity of
/// the base at the reference point p_world_ref (world frame); then the n joint coordinates.
///
/// Owns its work space: one object per robot, reused every step (no allocation once sized).
class ContactStablePd {
 public:
  /// Computes M (6 + n square) and h (6 + n) for `bodies` at their current configuration,
  /// spatial quantities taken at p_world_ref, with gravity gravity_world (m/s²).
  void ComputeDynamics(const std::vector<TreeBody>& bodies, int num_coordinates,
                       const Eigen::Vector3d& p_world_ref, const Eigen::Vector3d& gravity_world);

  /// Joint torques (n) for the gains kp, kd (n, joint units), position error
  /// q_ref − q (n), joint velocities v and targets v_ref (n), feed-forward tau_ff (n), base
  /// velocity [ω; v at p_world_ref] (world frame, rad/s and m/s) and time step dt_s, with the
  /// bodies listed in `supports` held still (6 constraint rows each), using the M and h of the last
  /// ComputeDynamics. Unclamped: the caller clamps at the effort limits.
  const Eigen::VectorXd& Torques(const std::vector<TreeBody>& bodies,
                                 const std::vector<int>& supports, const Eigen::VectorXd& kp,
                                 const Eigen::VectorXd& kd, const Eigen::VectorXd& q_error,
                                 const Eigen::VectorXd& v, const Eigen::VectorXd& v_ref,
                                 const Eigen::VectorXd& tau_ff,
                                 const Eigen::Matrix<double, 6, 1>& base_velocity, double dt_s);

  /// The same prediction with the torques clamped at `effort_limit` (n, N·m or N; a limit ≤ 0
  /// or non-finite means none) and the held supports asked to end the step with the spatial
  /// velocities `support_velocity` (6 per support, [ω; v at p_world_ref], world frame; nullptr:
  /// at rest). A joint whose PD torque exceeds its limit gets the limit as a given torque and
  /// the system is solved again, so the predicted accelerations and support wrenches are those
  /// of the torques actually applied; up to kMaxClampPasses solves, after which the remaining
  /// excess is clamped without a new solve (consistent() is then false). saturated() tells
  /// which joints were clamped.
  const Eigen::VectorXd& ClampedTorques(const std::vector<TreeBody>& bodies,
                                        const std::vector<int>& supports, const Eigen::VectorXd& kp,
                                        const Eigen::VectorXd& kd, const Eigen::VectorXd& q_error,
                                        const Eigen::VectorXd& v, const Eigen::VectorXd& v_ref,
                                        const Eigen::VectorXd& tau_ff,
                                        const Eigen::Matrix<double, 6, 1>& base_velocity,
                                        double dt_s, const Eigen::VectorXd& effort_limit,
                                        const Eigen::VectorXd* support_velocity);

  /// The torques of the last Torques or ClampedTorques (n).
  const Eigen::VectorXd& torques() const { return tau_; }

  /// Solves ClampedTorques makes at most.
  static constexpr int kMaxClampPasses = 4;

  /// The wrench each support receives from its hold in the last Torques or ClampedTorques, 6
  /// per support in the order of `supports`: [moment about p_world_ref (N·m); force (N)], world
  /// frame. Empty without supports.
  const Eigen::VectorXd& support_wrenches() const { return f_; }
  /// ClampedTorques: which joints (n) were clamped at their effort limit.
  const Eigen::ArrayX<bool>& saturated() const { return fixed_; }
  /// ClampedTorques: whether the torques, accelerations and wrenches come from one solve (no
  /// clamp left after the last pass).
  bool consistent() const { return consistent_; }

  /// The mass matrix of the last ComputeDynamics (kg, kg·m, kg·m²).
  const Eigen::MatrixXd& mass_matrix() const { return M_; }
  /// The gravity generalized force h of the last ComputeDynamics (M q̈ + h = τ).
  const Eigen::VectorXd& bias() const { return h_; }
  /// Predicted accelerations q̈ (6 + n) of the last Torques.
  const Eigen::VectorXd& accelerations() const { return qdd_; }

  /// The 6 × (6 + n) Jacobian of body `body`'s spatial velocity [ω; v at p_world_ref]: the
  /// identity on the base coordinates and the joint axes of the body's ancestors.
  static void BodyJacobian(const std::vector<TreeBody>& bodies, int body, int num_coordinates,
                           const Eigen::Vector3d& p_world_ref, Eigen::Ref<Eigen::MatrixXd> J);

 private:
  // Solves the held system for the torque split in tau_pd_ (PD part, joints free) and tau_
  // (joints in fixed_, given torques), with J_ and velocity_ already filled; writes qdd_, f_
  // and the torques of the free joints into tau_.
  void Solve(const std::vector<int>& supports, const Eigen::VectorXd* support_velocity,
             double dt_s);
  void FillSupportJacobians(const std::vector<TreeBody>& bodies, const std::vector<int>& supports,
                            const Eigen::VectorXd& v,
                            const Eigen::Matrix<double, 6, 1>& base_velocity);

  int n_ = 0;
  bool consistent_ = true;
  Eigen::VectorXd tau_pd_, damping_;
  Eigen::ArrayX<bool> fixed_;
  Eigen::Vector3d p_ref_ = Eigen::Vector3d::Zero();
  Eigen::MatrixXd M_, A_, J_, Y_, S_;
  Eigen::VectorXd h_, b_, qdd_, f_, tau_, velocity_, rhs_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::LDLT<Eigen::MatrixXd> ldlt_;
  // Composite inertias per body: mass, first moment about p_ref, rotational inertia about p_ref.
  std::vector<double> composite_mass_;
  std::vector<Eigen::Vector3d> composite_moment_;
  std::vector<Eigen::Matrix3d> composite_inertia_;
  // Motion subspace of each body's joint at p_ref.
  std::vector<Eigen::Matrix<double, 6, 1>> subspaces_;
};

}  // namespace rehearse::sim
