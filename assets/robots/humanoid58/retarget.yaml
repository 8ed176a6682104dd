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
