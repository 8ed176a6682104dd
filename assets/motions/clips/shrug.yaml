# Shrug: both forearms come forward and turn out with the palms up, the head tilts to one
# side; "I don't know".
description: Shrug with both palms turned up and the head tilted.
robot: humanoid58
duration_s: 2.6
keyframes:
  - time_s: 0.7
    joints:
      left_shoulder_roll_joint: 0.3
      left_shoulder_yaw_joint: 0.6
      left_elbow_pitch_joint: -1.4
      left_wrist_yaw_joint: 1.3
      right_shoulder_roll_joint: -0.3
      right_shoulder_yaw_joint: -0.6
      right_elbow_pitch_joint: -1.4
      right_wrist_yaw_joint: -1.3
      head_roll_joint: 0.2
      head_pitch_joint: -0.05
  - {time_s: 1.5, joints: {head_roll_joint: 0.22}}
