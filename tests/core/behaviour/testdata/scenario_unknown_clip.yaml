robots: [humanoid58]
turns:
  - motion: {clip: moonwalk}
