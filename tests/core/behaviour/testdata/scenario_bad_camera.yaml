robots: [humanoid58]
camera: overhead
turns:
  - speech: "Hello."
