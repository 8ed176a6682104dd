robot: humanoid58
duration_s: 2.0
keyframes:
  - time_s: 1.0
    joints:
      head_yaw_joint: 1.55
