# Beat gestures: both forearms forward at waist height beat down and up in the rhythm of
# speech, five strokes, the head nodding lightly with them.
description: Rhythmic two-handed beat gestures for emphasis.
robot: humanoid58
duration_s: 4.0
keyframes:
  - time_s: 0.7
    joints:
      left_shoulder_pitch_joint: -0.3
      left_elbow_pitch_joint: -1.3
      left_wrist_yaw_joint: 0.5
      right_shoulder_pitch_joint: -0.3
      right_elbow_pitch_joint: -1.3
      right_wrist_yaw_joint: -0.5
  - {time_s: 0.95, joints: {left_elbow_pitch_joint: -1.0, right_elbow_pitch_joint: -1.0, head_pitch_joint: 0.1}}
  - {time_s: 1.3, joints: {left_elbow_pitch_joint: -1.35, right_elbow_pitch_joint: -1.35, head_pitch_joint: 0.0}}
  - {time_s: 1.55, joints: {left_elbow_pitch_joint: -1.0, right_elbow_pitch_joint: -1.0, head_pitch_joint: 0.1}}
  - {time_s: 1.9, joints: {left_elbow_pitch_joint: -1.35, right_elbow_pitch_joint: -1.35, head_pitch_joint: 0.0}}
  - {time_s: 2.15, joints: {left_elbow_pitch_joint: -1.0, right_elbow_pitch_joint: -1.0, head_pitch_joint: 0.1}}
  - {time_s: 2.5, joints: {left_elbow_pitch_joint: -1.35, right_elbow_pitch_joint: -1.35, head_pitch_joint: 0.0}}
  - {time_s: 2.75, joints: {left_elbow_pitch_joint: -1.0, right_elbow_pitch_joint: -1.0, head_pitch_joint: 0.1}}
  - {time_s: 3.1, joints: {left_elbow_pitch_joint: -1.3, right_elbow_pitch_joint: -1.3, head_pitch_joint: 0.0}}
