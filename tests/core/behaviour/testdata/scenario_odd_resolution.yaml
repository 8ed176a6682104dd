robots: [humanoid58]
resolution: [641, 480]
turns:
  - speech: "Hello."
