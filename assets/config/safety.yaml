# Rehearse safety gate: the default parameters of every check.
# Copy this file, change what you need (any subset of keys), and pass it with
#   rehearse validate --config my_safety.yaml ...
# Unknown sections or keys are refused. Units are in the key names.

joint_position:
  margin_rad: 0.0               # positions closer than this to a URDF limit fail (rad or m)

joint_velocity:
  limit_scale: 1.0              # fraction of each URDF velocity limit allowed
  overrides: {}                 # joint_name: limit (rad/s or m/s), replaces the scaled limit

joint_acceleration:
  default_limit_rad_s2: 150.0   # URDF has no acceleration limits: one for every revolute joint
  default_limit_m_s2: 20.0      # ... and one for every prismatic joint
  overrides: {}                 # joint_name: limit

self_collision:
  penetration_tolerance_m: 0.005  # deeper overlap between two links fails
  allowed_pairs: []               # "link_a|link_b" pairs that may touch

ground:
  foot_links: []                # empty: links named *ankle_roll*, *foot*, *ankle_link*
  penetration_tolerance_m: 0.01 # any link deeper than this below the floor fails
  contact_distance_m: 0.005     # a non-foot link this close to the floor touches it (fails)

balance:
  contact_distance_m: 0.005     # foot points this close to the floor support the robot
  margin_m: 0.0                 # centre of mass must be this far inside the support polygon
  zmp_window_s: 0.1             # with a base trajectory: zero-moment point, c'' over +/-0.05 s (0: off)

physics_replay:
  rate_hz: 120.0                # fixed time step of 1/120 s
  release_rate_hz: 240.0        # steps where a foot cannot be held: substeps of 1/240 s
  hold_stance: true             # stance feet held by the stable PD while friction allows
  solver_iterations: 5          # standing free: contacts only (stable PD outside the solver)
  assisted_solver_iterations: 20  # base on its own trajectory: PD rows in the solver too
  stiffness_per_effort: 20.0    # kp = this * effort limit: the limit is reached at 0.05 rad error
  damping_s: 0.05               # kd = this * kp
  settle_s: 0.5                 # hold the first frame this long before playing
  max_pelvis_drop_m: 0.25       # fall: pelvis this far below its commanded height
  max_tilt_rad: 0.7             # fall: torso tilted this far from upright
  fail_on_non_foot_contact: true
  max_tracking_error_rad: 0.35  # any joint further than this from its command fails
  lock_fingers: true            # hand joints (L_*, R_*) rigid during the replay
  assist_linear_stiffness: 20000.0  # soft base constraint for motions with a base trajectory
  assist_linear_damping: 1000.0     # explicit: more than about root mass / time step diverges
  assist_angular_stiffness: 2000.0
  assist_angular_damping: 40.0      # ... and root inertia / time step here
