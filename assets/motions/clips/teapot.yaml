# "I'm a little teapot": the left hand goes to the hip (the handle), the right arm curves out
# and up to the side with the hand bent out (the spout), then the torso tips toward the spout
# ("tip me over and pour me out") and back up.
description: 'I''m a little teapot - the handle, the spout, tipping over to pour.'
robot: humanoid58
duration_s: 7.4
keyframes:
  - time_s: 1.2
    joints:
      left_shoulder_roll_joint: 0.9
      left_shoulder_yaw_joint: -1.3
      left_elbow_pitch_joint: -1.6
      head_yaw_joint: 0.1
  - time_s: 2.5
    joints:
      right_shoulder_roll_joint: -0.9
      right_shoulder_pitch_joint: -0.5
      right_shoulder_yaw_joint: -0.8
      right_elbow_pitch_joint: -1.2
      right_wrist_roll_joint: -0.6
      head_yaw_joint: -0.15
  - {time_s: 3.3, joints: {head_yaw_joint: -0.2}}
  - {time_s: 4.6, joints: {waist_roll_joint: 0.18, head_roll_joint: 0.15}}
  - {time_s: 5.2, joints: {waist_roll_joint: 0.2}}
  - {time_s: 6.3, joints: {waist_roll_joint: 0.0, head_roll_joint: 0.0}}
