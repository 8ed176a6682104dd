# Idle breathing: two slow breaths; the chest rises (the torso straightens back a little), the
# arms drift out and the head lifts, then all settle again.
description: Idle breathing while standing.
robot: humanoid58
duration_s: 6.0
keyframes:
  - time_s: 1.5
    joints:
      waist_pitch_joint: -0.03
      head_pitch_joint: -0.04
      left_shoulder_roll_joint: 0.05
      right_shoulder_roll_joint: -0.05
      left_elbow_pitch_joint: -0.12
      right_elbow_pitch_joint: -0.12
  - time_s: 3.0
    joints:
      waist_pitch_joint: 0.0
      head_pitch_joint: 0.0
      left_shoulder_roll_joint: 0.01
      right_shoulder_roll_joint: -0.01
      left_elbow_pitch_joint: -0.08
      right_elbow_pitch_joint: -0.08
  - time_s: 4.5
    joints:
      waist_pitch_joint: -0.03
      head_pitch_joint: -0.04
      left_shoulder_roll_joint: 0.05
      right_shoulder_roll_joint: -0.05
      left_elbow_pitch_joint: -0.12
      right_elbow_pitch_joint: -0.12
