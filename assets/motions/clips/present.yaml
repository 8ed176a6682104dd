# Presentation gesture: the right arm opens forward and out to the right with the palm up, as
# when showing a slide; the torso and the head turn toward it.
description: Presents something to the right with an open palm.
robot: humanoid58
duration_s: 3.2
keyframes:
  - time_s: 1.0
    joints:
      right_shoulder_pitch_joint: -0.9
      right_shoulder_roll_joint: -0.6
      right_elbow_pitch_joint: -0.5
      right_wrist_yaw_joint: -1.2
      waist_yaw_joint: -0.15
      head_yaw_joint: -0.3
  - {time_s: 2.0, joints: {right_shoulder_roll_joint: -0.65}}
