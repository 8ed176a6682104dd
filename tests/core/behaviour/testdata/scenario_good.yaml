name: good
robots: [humanoid58]
random_seed: 3
rates: {control_hz: 50, render_fps: 25}
camera: {position: [2.0, -1.0, 1.4], target: [0.0, 0.0, 1.0], fov_deg: 40}
resolution: [320, 240]
condition: DMVF
checks: [joint_position, joint_velocity]
on_violation: render_with_violations
output: out/good
timing: {lead_in_s: 1.0, tail_s: 0.25, gap_s: 0.75, response_delay_s: 0.2}
turns:
  - user: "Hello there."
    speech: "Hi! Nice to meet you."
    motion: {clip: wave}
  - speech: "Watch this."
    motion:
      clips:
        - {clip: nod, start_s: 0.0}
        - {clip: head_shake, start_s: 1.5}
  - user: "And a file?"
    motion: {file: arm_motion.csv}
