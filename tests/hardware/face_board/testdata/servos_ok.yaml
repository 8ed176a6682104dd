# Three servos, out of id order; the second mirrored.
servos:
  - {id: 2, joint: jaw_joint, range: [0.0, 0.35], neutral: 0.0, direction: 1, pwm_us: [1500, 2000]}
  - {id: 0, joint: brow_left_joint, range: [-0.3, 0.3], neutral: 0.05, direction: 1,
     pwm_us: [1100, 1900]}
  - id: 1
    joint: brow_right_joint
    range: [-0.3, 0.3]
    neutral: -0.05
    direction: -1
    pwm_us: [1100, 1900]
