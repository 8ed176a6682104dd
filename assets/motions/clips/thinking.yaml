# Thinking pose: the right hand comes up under the chin, the head tilts and looks up a little,
# held for a moment.
description: Thinking pose with the right hand at the chin.
robot: humanoid58
duration_s: 4.0
keyframes:
  - time_s: 1.1
    joints:
      right_shoulder_pitch_joint: -0.8
      right_shoulder_roll_joint: 0.2
      right_shoulder_yaw_joint: 0.6
      right_elbow_pitch_joint: -2.2
      R_index_proximal_joint: 0.6
      R_middle_proximal_joint: 0.9
      R_ring_proximal_joint: 1.0
      R_pinky_proximal_joint: 1.0
      head_roll_joint: -0.12
      head_pitch_joint: -0.12
      head_yaw_joint: 0.1
  - {time_s: 2.8, joints: {head_roll_joint: -0.15, head_yaw_joint: 0.15}}
