description: a clip with a misspelt key
robot: humanoid58
duration_s: 2.0
keyframe:
  - {time_s: 1.0, joints: {head_yaw_joint: 0.2}}
