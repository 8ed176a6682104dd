description: two joints; the head holds its value through the second keyframe
robot: humanoid58
duration_s: 3.0
keyframes:
  - {time_s: 1.0, joints: {head_yaw_joint: 0.4, right_elbow_pitch_joint: -1.0}}
  - {time_s: 2.0, joints: {right_elbow_pitch_joint: -0.5}}
