robots: [humanoid58]
checks: [joint_position, teleport]
turns:
  - speech: "Hello."
