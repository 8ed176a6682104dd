# Retargeting of human motion onto humanoid58 (read by `core::LoadRetargetConfig`).
#
# key_points: the points matched between a human skeleton and the robot, parents first. Shape
#   adaptation re-scales each one along its parent's direction to the robot's segment length:
#   p_r[i] = p_r[parent] + (p_h[i] - p_h[parent]) / |p_h[i] - p_h[parent]| * L_r[i].
#   robot_marker names a marker of markers.yaml; weight scales its IK residual. Segments must
#   be rigid on the robot: the human pelvis maps to the robot's waist centre, which no waist
#   joint moves relative to the chest.
# ik_joints: the coordinates the per-frame IK solves (the upper body); the legs come from the
#   gait stage.
key_points:
  - {name: pelvis,         parent: "",             robot_marker: waist,          weight: 0.0}
  - {name: torso,          parent: pelvis,         robot_marker: torso,          weight: 0.5}
  - {name: neck,           parent: torso,          robot_marker: neck,           weight: 0.5}
  - {name: head,           parent: neck,           robot_marker: head,           weight: 1.0}
  - {name: left_shoulder,  parent: torso,          robot_marker: left_shoulder,  weight: 1.0}
  - {name: left_elbow,     parent: left_shoulder,  robot_marker: left_elbow,     weight: 1.0}
  - {name: left_wrist,     parent: left_elbow,     robot_marker: left_wrist,     weight: 1.0}
  - {name: right_shoulder, parent: torso,          robot_marker: right_shoulder, weight: 1.0}
  - {name: right_elbow,    parent: right_shoulder, robot_marker: right_elbow,    weight: 1.0}
  - {name: right_wrist,    parent: right_elbow,    robot_marker: right_wrist,    weight: 1.0}
ik_joints: [waist_yaw_joint, waist_pitch_joint, waist_roll_joint,
            head_yaw_joint, head_roll_joint, head_pitch_joint,
            left_shoulder_pitch_joint, left_shoulder_roll_joint, left_shoulder_yaw_joint,
            left_elbow_pitch_joint, left_wrist_yaw_joint, left_wrist_roll_joint,
            left_wrist_pitch_joint,
            right_shoulder_pitch_joint, right_shoulder_roll_joint, right_shoulder_yaw_joint,
            right_elbow_pitch_joint, right_wrist_yaw_joint, right_wrist_roll_joint,
            right_wrist_pitch_joint]
# orientations: robot links whose orientation follows a key point's skeleton joint rotation
#   when the input has rotations (BVH; HumanML3D positions have none). The target is
#   R_link(t) = R_joint(t) * R_rest_pose * R_link_neutral: R_joint(t) the joint's rotation from
#   the skeleton's rest pose (all channels zero), in the robot frame, turned with the base;
#   R_rest_pose the turn from the neutral pose (upright, facing +x, arms hanging at the sides,
#   palms to the thighs, thumbs forward) to the skeleton's rest pose, a property of the skeleton
#   kept in its joint map (`rest_pose_rpy`; the built-in maps need none, see below);
#   R_link_neutral the link's orientation with the robot in the neutral pose: `neutral_rpy`
#   [roll, pitch, yaw] (rad) if given, else by FK at q = 0, which is that pose for humanoid58
#   (identity for the head and both palm links: link frames are parallel to the pelvis at
#   q = 0, the palms face the thighs, thumbs forward, fingers down).
#   Derivation of the hands' rest offset for the CMU skeleton (tested in retarget_test.cc): CMU
#   131_01 at zero channels does not stand in a T-pose: its arms hang (LeftElbow and LeftWrist
#   offsets 0 -4.25 0 and 0 -3.28 0), the fingers point down (LFingers 0 -0.66 0) and the thumbs
#   forward and down (LThumb end 0 -0.54 0.54, +z = forward); the hand rotation is LeftWrist's
#   (lhand's channels are all zero in the file). That is the neutral pose, so R_rest_pose is
#   the identity and the palms' target at rest is their q = 0 orientation; the hand frame from
#   fingers and thumb of the skeleton and the one from the robot's knuckle marker and thumb base
#   agree to < 1 deg. A T-pose skeleton would give rest_pose_rpy {left_wrist: [1.5708, 0, 0],
#   right_wrist: [-1.5708, 0, 0]} in its joint map.
#   weight is the IK residual weight per radian (0: only measured and reported); the GA counts
#   an orientation error as ga.orientation_m_per_rad metres per radian. The hands' 0.1, on
#   131_01 (palm error mean / max, left and right; key-point error mean / max):
#     weight 0 (measured only)  107 / 180 deg, 100 / 134 deg; 1.40 / 21.1 cm
#     weight 0.05                22 /  81 deg,  10 / 100 deg; 1.45 / 21.1 cm
#     weight 0.1                 21 /  77 deg,  10 / 100 deg; 1.49 / 21.2 cm
#     weight 0.2                 18 /  70 deg,  10 /  99 deg; 1.64 / 21.2 cm
#     weight 0.3                  9 /  38 deg,   9 /  98 deg; 2.09 / 23.3 cm, and the left hand
#                                 is pulled into the pelvis (up to 44 mm) against the keep-out
#   0.05-0.2 leave the gate's upper-body checks as clean as weight 0. The large maxima are
#   wrist flexion beyond the robot's wrist (pitch +-0.61, roll +-0.96 rad).
orientations:
  - {key_point: head,        link: head_pitch_link,        weight: 0.3}
  - {key_point: left_wrist,  link: left_wrist_pitch_link,  weight: 0.1}
  - {key_point: right_wrist, link: right_wrist_pitch_link, weight: 0.1}
# keep_out: boxes on the robot (link frame: centre, half extents, grown by clearance_m) that
#   the listed key-point segments are kept out of. A target point inside a box, or an elbow ->
#   wrist segment crossing it, is moved out sideways (along the box's x or y, the shorter way)
#   before the IK, so hands brought to the hips do not push the forearms into the pelvis (the
#   robot's pelvis is wider than a human's at the same shoulder width). Boxes are those of the
#   URDF collision geometry (pelvis, head sphere, chest, thighs); clearance_m covers the forearm
#   radius (0.04 m) plus a margin. A segment's optional third value carries the check past its
#   end by that much (m): the hand beyond the wrist, along the segment, or, where the hand's
#   orientation is a target, along the hand as that target points it (a hand bent at the wrist
#   does not continue the forearm). With the hand orientations on 131_01 the fingers found the
#   head (right hand at 3.6 s, 18 mm: hence the head box), the pelvis and the thighs (left hand
#   at 2.1 s, up to 46 mm, before the check followed the hand; at 5.6 s, 15 mm, with the thigh
#   swung forward by the gait, which runs after these boxes are placed with the legs standing:
#   hence the thighs' 0.07 clearance, which nudges arms hanging at the default pose about 1 cm
#   outward). 0.16 m past the wrist reaches the fingertips.
keep_out:
  boxes:
    - {link: pelvis,          center: [0, 0, 0],   half_extents: [0.11, 0.13, 0.08], clearance_m: 0.05}
    - {link: head_pitch_link, center: [0.01, 0, 0.075], half_extents: [0.105, 0.105, 0.105], clearance_m: 0.03}
    - {link: waist_roll_link, center: [0, 0, 0.2], half_extents: [0.10, 0.13, 0.17], clearance_m: 0.03}
    - {link: left_hip_pitch_link,  center: [0, 0, -0.19], half_extents: [0.065, 0.065, 0.16], clearance_m: 0.07}
    - {link: right_hip_pitch_link, center: [0, 0, -0.19], half_extents: [0.065, 0.065, 0.16], clearance_m: 0.07}
  segments: [[left_elbow, left_wrist, 0.16], [right_elbow, right_wrist, 0.16]]
# ga: the genetic local search after the IK (the paper's Algorithm 1). Each stage is a
#   real-coded GA over its joints (elitist, so it never makes the fitness worse), minimising
#   f = 1 - 1/(N+M) [sum_j exp(-|p_j - p^_j|) + sum_m exp(-orientation_m_per_rad * angle_m)]
#   over the N weighted key points and the M orientation targets (f ~ mean error in metres for
#   small errors). Rounds of all stages repeat until every stage's f <= its threshold F_i or
#   max_rounds. Genes stay within the joint limits, within search_radius_rad of the IK result
#   and within speed_fraction * velocity limit * dt of the previous frame (no velocity spikes);
#   smoothness_weight * sum (q - q_prev)^2 [rad^2] is added to what the GA minimises.
#   Every key is optional; the values below are the defaults. `rehearse retarget --no-ga`
#   turns it off; `--seed` overrides seed.
ga:
  enabled: true
  population: 16
  generations: 8
  max_rounds: 2
  mutation_rad: 0.04
  search_radius_rad: 0.25
  speed_fraction: 0.8
  smoothness_weight: 0.01
  orientation_m_per_rad: 0.1
  stages:
    - name: body
      joints: [waist_yaw_joint, waist_pitch_joint, waist_roll_joint,
               head_yaw_joint, head_roll_joint, head_pitch_joint]
      threshold: 0.001
    - name: elbow
      joints: [left_shoulder_pitch_joint, left_shoulder_roll_joint, left_shoulder_yaw_joint,
               right_shoulder_pitch_joint, right_shoulder_roll_joint, right_shoulder_yaw_joint]
      threshold: 0.001
    - name: wrist
      joints: [left_elbow_pitch_joint, left_wrist_yaw_joint, left_wrist_roll_joint,
               left_wrist_pitch_joint,
               right_elbow_pitch_joint, right_wrist_yaw_joint, right_wrist_roll_joint,
               right_wrist_pitch_joint]
      threshold: 0.001
# seed: random seed of the genetic search (same input + config + seed = same output).
seed: 1
# gait: the kinematic gait cycle that replaces the legs in walking and turning segments (README
#   "Gait"). Footholds go along the pelvis path (averaged over a step) at each foot's
#   mid-stance, step_width_m apart across the heading and turned to it; a walk starts and ends
#   with transition_s of double support (weight shift, crouch_m knee bend) and ends with the feet
#   side by side. step_length_m is the longest distance between successive footholds,
#   step_duration_s the nominal (longest) step, min_step_duration_s the shortest, turns take at
#   most max_turn_per_step_rad per step; swing_height_m lifts the sole. With sway the base moves
#   over the support foot (cart-table zero-moment point on it). legs: the sole-centre marker and
#   the knee of each leg (the chain from the pelvis to the marker's link is the leg, 6 joints).
#   A landing foot never comes closer across the stance foot than min_step_width_m, nor turns
#   more than max_turn_per_step_rad from it (side-steps and tight turns open the feet instead
#   of crossing them). The base walks the pelvis path at most max_speed_m_s forward,
#   max_side_speed_m_s sideways and max_yaw_rate_rad_s turning, one shared budget; a faster
#   path is re-timed: the robot follows it later (never ahead of the human), catches up at up
#   to catch_up_rate x the human's pace where the human slows or stands, waits transition_s
#   before its first step when the motion starts on the move and stops transition_s before the
#   end when still walking (the report's path_retiming says how far behind it was).
#   Every key is optional; the values below are the defaults.
gait:
  step_length_m: 0.25
  step_width_m: 0.18
  step_duration_s: 0.6
  min_step_duration_s: 0.35
  double_support_fraction: 0.2
  swing_height_m: 0.05
  max_turn_per_step_rad: 0.35
  crouch_m: 0.06
  transition_s: 0.4
  min_step_width_m: 0.15
  max_speed_m_s: 0.6
  max_side_speed_m_s: 0.2
  max_yaw_rate_rad_s: 0.8
  catch_up_rate: 2.0
  sway: true
  legs:
    left: {foot_marker: left_foot, knee: left_knee_pitch_joint}
    right: {foot_marker: right_foot, knee: right_knee_pitch_joint}
