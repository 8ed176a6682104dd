robot: humanoid58
duration_s: long
keyframes:
  - {time_s: 1.0, joints: {head_yaw_joint: 0.2}}
