# Face scenario: the robot consoles someone who is sad about losing a game - gentle nods and an
# open hand offered on the body, and a caring expression on the bionic head mounted on
# the humanoid's neck.
name: consoling
description: Consoling - the user lost a game; the robot answers gently with face and body.
robots: [humanoid58, bionic_head25]
random_seed: 18
rates: {control_hz: 100, render_fps: 30}
camera: face_closeup
resolution: [640, 480]
condition: DMVF
on_violation: skip
output: output/consoling
turns:
  - user: "I lost my game today. I feel so sad."
    speech: "Oh, I am sorry to hear that. Losing is hard, but you played, and you learned something. Next time, you will be even better."
    motion:
      clips:
        - {clip: nod, start_s: 0.0}
        - {clip: present, start_s: 2.2}
        - {clip: nod, start_s: 5.6}
    face: {blendshapes: data/consoling_face.csv}
