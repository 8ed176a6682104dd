robots: [humanoid58]
condition: FMVF
turns:
  - motion: {file: arm_motion.csv}
