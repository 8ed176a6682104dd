# Playing drums: both forearms forward at waist height like holding sticks; the hands strike
# in turn (elbow and wrist snap down), eight strokes, the head bobbing on the beat, and a
# cymbal crash with the right hand high to the right at the end.
description: Plays the drums with alternating strokes and a final cymbal crash.
robot: humanoid58
duration_s: 5.6
keyframes:
  - time_s: 0.8
    joints:
      left_shoulder_pitch_joint: -0.4
      left_shoulder_roll_joint: 0.15
      left_elbow_pitch_joint: -1.3
      left_wrist_pitch_joint: -0.3
      right_shoulder_pitch_joint: -0.4
      right_shoulder_roll_joint: -0.15
      right_elbow_pitch_joint: -1.3
      right_wrist_pitch_joint: -0.3
      L_index_proximal_joint: 1.0
      L_middle_proximal_joint: 1.0
      L_ring_proximal_joint: 1.0
      L_pinky_proximal_joint: 1.0
      R_index_proximal_joint: 1.0
      R_middle_proximal_joint: 1.0
      R_ring_proximal_joint: 1.0
      R_pinky_proximal_joint: 1.0
  - {time_s: 1.0, joints: {right_elbow_pitch_joint: -1.0, right_wrist_pitch_joint: 0.2, head_pitch_joint: 0.1}}
  - {time_s: 1.25, joints: {right_elbow_pitch_joint: -1.35, right_wrist_pitch_joint: -0.3, left_elbow_pitch_joint: -1.0, left_wrist_pitch_joint: 0.2, head_pitch_joint: 0.0}}
  - {time_s: 1.5, joints: {left_elbow_pitch_joint: -1.35, left_wrist_pitch_joint: -0.3, right_elbow_pitch_joint: -1.0, right_wrist_pitch_joint: 0.2, head_pitch_joint: 0.1}}
  - {time_s: 1.75, joints: {right_elbow_pitch_joint: -1.35, right_wrist_pitch_joint: -0.3, left_elbow_pitch_joint: -1.0, left_wrist_pitch_joint: 0.2, head_pitch_joint: 0.0}}
  - {time_s: 2.0, joints: {left_elbow_pitch_joint: -1.35, left_wrist_pitch_joint: -0.3, right_elbow_pitch_joint: -1.0, right_wrist_pitch_joint: 0.2, head_pitch_joint: 0.1}}
  - {time_s: 2.25, joints: {right_elbow_pitch_joint: -1.35, right_wrist_pitch_joint: -0.3, left_elbow_pitch_joint: -1.0, left_wrist_pitch_joint: 0.2, head_pitch_joint: 0.0}}
  - {time_s: 2.5, joints: {left_elbow_pitch_joint: -1.35, left_wrist_pitch_joint: -0.3, right_elbow_pitch_joint: -1.0, right_wrist_pitch_joint: 0.2, head_pitch_joint: 0.1}}
  - {time_s: 2.75, joints: {right_elbow_pitch_joint: -1.35, right_wrist_pitch_joint: -0.3, left_elbow_pitch_joint: -1.0, left_wrist_pitch_joint: 0.2, head_pitch_joint: 0.0}}
  - {time_s: 3.0, joints: {left_elbow_pitch_joint: -1.3, left_wrist_pitch_joint: -0.3, head_pitch_joint: 0.0}}
  - time_s: 3.6
    joints:
      right_shoulder_pitch_joint: -1.2
      right_shoulder_roll_joint: -0.6
      right_elbow_pitch_joint: -1.2
      right_wrist_pitch_joint: -0.4
      head_yaw_joint: -0.2
  - {time_s: 3.85, joints: {right_shoulder_pitch_joint: -0.9, right_elbow_pitch_joint: -0.8, right_wrist_pitch_joint: 0.3}}
  - {time_s: 4.4, joints: {right_shoulder_pitch_joint: -0.9, head_yaw_joint: 0.0}}
