# Head shake: the head turns left and right (head_yaw + looks left) three times, looking a
# little down.
description: Head shake from side to side (no).
robot: humanoid58
duration_s: 2.4
keyframes:
  - {time_s: 0.3, joints: {head_yaw_joint: 0.4, head_pitch_joint: 0.1}}
  - {time_s: 0.7, joints: {head_yaw_joint: -0.4}}
  - {time_s: 1.1, joints: {head_yaw_joint: 0.35}}
  - {time_s: 1.5, joints: {head_yaw_joint: -0.3}}
  - {time_s: 1.85, joints: {head_yaw_joint: 0.0}}
