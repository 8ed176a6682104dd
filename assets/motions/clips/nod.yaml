# Nod: the head dips forward twice (head_pitch + looks down) and comes back up.
description: Two nods of the head (yes).
robot: humanoid58
duration_s: 2.0
keyframes:
  - {time_s: 0.35, joints: {head_pitch_joint: 0.35}}
  - {time_s: 0.7, joints: {head_pitch_joint: 0.05}}
  - {time_s: 1.05, joints: {head_pitch_joint: 0.3}}
  - {time_s: 1.45, joints: {head_pitch_joint: 0.0}}
