robot: humanoid58
keyframes:
  - {time_s: 1.0, joints: {head_yaw_joint: 0.2}}
