# Study situation 4 (musical performance): playing the drums, ending with a cymbal crash.
name: drums
description: Playing drums - alternating strokes and a cymbal crash, with a nod to finish.
robots: [humanoid58]
random_seed: 14
rates: {control_hz: 100, render_fps: 30}
camera: three_quarter
resolution: [640, 480]
condition: DMVF
on_violation: skip
output: output/drums
turns:
  - user: "Can you play the drums for me?"
    speech: "Let's rock! Boom, tap, boom, tap, here comes the beat, and a big crash on the cymbal!"
    motion:
      clips:
        - {clip: drums, start_s: 0.0}
        - {clip: nod, start_s: 5.2}
