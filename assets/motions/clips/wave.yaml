# Greeting wave: the right upper arm rises out to the side, the forearm stands up beside the
# head and swings side to side four times; the head tilts toward the hand.
description: Greeting wave with the right hand raised beside the head.
robot: humanoid58
duration_s: 4.2
keyframes:
  - time_s: 0.9
    joints:
      right_shoulder_roll_joint: -1.3
      right_shoulder_yaw_joint: -1.57
      right_elbow_pitch_joint: -1.5
      head_roll_joint: 0.08
      head_yaw_joint: -0.12
  - {time_s: 1.25, joints: {right_elbow_pitch_joint: -1.15}}
  - {time_s: 1.6, joints: {right_elbow_pitch_joint: -1.85}}
  - {time_s: 1.95, joints: {right_elbow_pitch_joint: -1.15}}
  - {time_s: 2.3, joints: {right_elbow_pitch_joint: -1.85}}
  - {time_s: 2.65, joints: {right_elbow_pitch_joint: -1.15}}
  - {time_s: 3.0, joints: {right_elbow_pitch_joint: -1.5}}
