# Greeting wave: the right upper arm rises forward and out to the side, the forearm stands up
# beside the head (hand at head height, 0.6 m to the right) and swings side to side five
# times; the head tilts toward the hand.
description: Greeting wave with the right hand raised beside the head.
robot: humanoid58
duration_s: 4.6
keyframes:
  - time_s: 1.2
    joints:
      right_shoulder_roll_joint: -1.0
      right_shoulder_pitch_joint: -0.9
      right_shoulder_yaw_joint: -1.0
      right_elbow_pitch_joint: -1.5
      head_roll_joint: 0.08
      head_yaw_joint: -0.12
  - {time_s: 1.55, joints: {right_elbow_pitch_joint: -1.15}}
  - {time_s: 1.9, joints: {right_elbow_pitch_joint: -1.85}}
  - {time_s: 2.25, joints: {right_elbow_pitch_joint: -1.15}}
  - {time_s: 2.6, joints: {right_elbow_pitch_joint: -1.85}}
  - {time_s: 2.95, joints: {right_elbow_pitch_joint: -1.15}}
  - {time_s: 3.3, joints: {right_elbow_pitch_joint: -1.5}}
