# Basketball: knees bend a little and the right hand dribbles in front of the right hip
# (elbow and wrist pump four times); then both hands come up above the forehead to the set
# point, the knees straighten and the right arm extends with a wrist flick (the shot), the
# head following the ball up.
description: Dribbles four times with the right hand, then shoots with both hands up.
robot: humanoid58
duration_s: 6.4
keyframes:
  - time_s: 0.8
    joints:
      left_hip_pitch_joint: -0.15
      right_hip_pitch_joint: -0.15
      left_knee_pitch_joint: 0.3
      right_knee_pitch_joint: 0.3
      left_ankle_pitch_joint: -0.15
      right_ankle_pitch_joint: -0.15
      waist_pitch_joint: 0.05
      head_pitch_joint: 0.2
      right_shoulder_pitch_joint: -0.5
      right_shoulder_roll_joint: -0.2
      right_elbow_pitch_joint: -1.0
      right_wrist_pitch_joint: -0.3
      left_shoulder_pitch_joint: -0.3
      left_elbow_pitch_joint: -0.6
  - {time_s: 1.1, joints: {right_elbow_pitch_joint: -0.5, right_wrist_pitch_joint: 0.3}}
  - {time_s: 1.4, joints: {right_elbow_pitch_joint: -1.0, right_wrist_pitch_joint: -0.3}}
  - {time_s: 1.7, joints: {right_elbow_pitch_joint: -0.5, right_wrist_pitch_joint: 0.3}}
  - {time_s: 2.0, joints: {right_elbow_pitch_joint: -1.0, right_wrist_pitch_joint: -0.3}}
  - {time_s: 2.3, joints: {right_elbow_pitch_joint: -0.5, right_wrist_pitch_joint: 0.3}}
  - {time_s: 2.6, joints: {right_elbow_pitch_joint: -1.0, right_wrist_pitch_joint: -0.3}}
  - {time_s: 2.9, joints: {right_elbow_pitch_joint: -0.5, right_wrist_pitch_joint: 0.3}}
  - {time_s: 3.2, joints: {right_elbow_pitch_joint: -1.0, right_wrist_pitch_joint: -0.3}}
  - time_s: 4.1
    joints:
      right_shoulder_pitch_joint: -2.2
      right_shoulder_roll_joint: -0.1
      right_elbow_pitch_joint: -1.5
      right_wrist_pitch_joint: -0.4
      left_shoulder_pitch_joint: -2.0
      left_shoulder_roll_joint: 0.1
      left_elbow_pitch_joint: -1.6
      waist_pitch_joint: 0.0
      head_pitch_joint: -0.25
  - time_s: 4.6
    joints:
      left_hip_pitch_joint: 0.0
      right_hip_pitch_joint: 0.0
      left_knee_pitch_joint: 0.0
      right_knee_pitch_joint: 0.0
      left_ankle_pitch_joint: 0.0
      right_ankle_pitch_joint: 0.0
      right_shoulder_pitch_joint: -2.6
      right_elbow_pitch_joint: -0.15
      right_wrist_pitch_joint: 0.5
      left_shoulder_pitch_joint: -2.2
      left_elbow_pitch_joint: -0.9
      head_pitch_joint: -0.35
  - {time_s: 5.1, joints: {right_wrist_pitch_joint: 0.55}}
