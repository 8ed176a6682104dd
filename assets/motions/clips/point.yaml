# Pointing: the right arm rises forward and out to the front right at shoulder height with
# the index finger straight and the other fingers curled; the head and the torso turn toward
# where it points.
description: Points forward to the right with the index finger.
robot: humanoid58
duration_s: 3.4
keyframes:
  - time_s: 1.0
    joints:
      right_shoulder_pitch_joint: -1.45
      right_shoulder_roll_joint: -0.35
      right_elbow_pitch_joint: -0.15
      R_middle_proximal_joint: 1.3
      R_middle_intermediate_joint: 1.3
      R_ring_proximal_joint: 1.3
      R_ring_intermediate_joint: 1.3
      R_pinky_proximal_joint: 1.3
      R_pinky_intermediate_joint: 1.3
      head_yaw_joint: -0.3
      waist_yaw_joint: -0.12
  - {time_s: 2.2, joints: {right_shoulder_pitch_joint: -1.5}}
