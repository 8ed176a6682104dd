robots: [humanoid58, r2d2]
turns:
  - speech: "Hello."
