# Study situation 1 (social etiquette): the standardised greeting of the expressive-behaviour
# study, answered with a wave, a nod and an open-handed presentation of itself.
name: greeting
description: Greeting - the user says hello and the robot waves, nods and introduces itself.
robots: [humanoid58]
random_seed: 11
rates: {control_hz: 100, render_fps: 30}
camera: front
resolution: [640, 480]
condition: DMVF
on_violation: skip
output: output/greeting
turns:
  - user: "Hello, GR1, happy to meet you."
    speech: "Hello there! I am very happy to meet you too. Welcome, and thank you for coming to see me today."
    motion:
      clips:
        - {clip: wave, start_s: 0.0}
        - {clip: nod, start_s: 3.9}
        - {clip: present, start_s: 5.6}
