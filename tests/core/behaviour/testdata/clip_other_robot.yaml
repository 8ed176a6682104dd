robot: unitree_h1
duration_s: 2.0
keyframes:
  - {time_s: 1.0, joints: {head_yaw_joint: 0.2}}
