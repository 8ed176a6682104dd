robots: [humanoid58]
turns:
  - {}
