robots: [humanoid58]
turns:
  - speech: "Hello."
  - motion: {file: no_such_motion.csv}
