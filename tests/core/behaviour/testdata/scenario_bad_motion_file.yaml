robots: [humanoid58]
turns:
  - motion: {file: bad_motion.csv}
