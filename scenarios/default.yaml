# The scenario `rehearse run` plays with no argument: a short greeting (about 10 s).
name: default
description: The robot greets the user with a wave and a nod.
robots: [humanoid58]
random_seed: 1
duration_s: 10
rates: {control_hz: 100, render_fps: 30}
camera: front
resolution: [640, 480]
condition: DMVF
checks: all
on_violation: skip
output: output/default
turns:
  - user: "Hello, GR1, happy to meet you."
    speech: "Hello! Nice to meet you too. I am GR1, and today we rehearse together."
    motion:
      clips:
        - {clip: wave, start_s: 0.0}
        - {clip: nod, start_s: 3.9}
    face: none
