# Bird flight: both arms spread out to the sides like wings and flap down and up five times,
# elbows soft, the torso leaning a little forward and the head up, gliding at the end.
description: Flaps both arms like wings (bird flight).
robot: humanoid58
duration_s: 6.2
keyframes:
  - time_s: 1.0
    joints:
      left_shoulder_roll_joint: 1.5
      right_shoulder_roll_joint: -1.5
      left_elbow_pitch_joint: -0.2
      right_elbow_pitch_joint: -0.2
      waist_pitch_joint: 0.1
      head_pitch_joint: -0.15
  - {time_s: 1.45, joints: {left_shoulder_roll_joint: 0.9, right_shoulder_roll_joint: -0.9, left_elbow_pitch_joint: -0.4, right_elbow_pitch_joint: -0.4}}
  - {time_s: 1.9, joints: {left_shoulder_roll_joint: 1.8, right_shoulder_roll_joint: -1.8, left_elbow_pitch_joint: -0.15, right_elbow_pitch_joint: -0.15}}
  - {time_s: 2.35, joints: {left_shoulder_roll_joint: 0.9, right_shoulder_roll_joint: -0.9, left_elbow_pitch_joint: -0.4, right_elbow_pitch_joint: -0.4}}
  - {time_s: 2.8, joints: {left_shoulder_roll_joint: 1.8, right_shoulder_roll_joint: -1.8, left_elbow_pitch_joint: -0.15, right_elbow_pitch_joint: -0.15}}
  - {time_s: 3.25, joints: {left_shoulder_roll_joint: 0.9, right_shoulder_roll_joint: -0.9, left_elbow_pitch_joint: -0.4, right_elbow_pitch_joint: -0.4}}
  - {time_s: 3.7, joints: {left_shoulder_roll_joint: 1.8, right_shoulder_roll_joint: -1.8, left_elbow_pitch_joint: -0.15, right_elbow_pitch_joint: -0.15}}
  - {time_s: 4.15, joints: {left_shoulder_roll_joint: 0.9, right_shoulder_roll_joint: -0.9, left_elbow_pitch_joint: -0.4, right_elbow_pitch_joint: -0.4}}
  - {time_s: 4.6, joints: {left_shoulder_roll_joint: 1.5, right_shoulder_roll_joint: -1.5, left_elbow_pitch_joint: -0.2, right_elbow_pitch_joint: -0.2}}
