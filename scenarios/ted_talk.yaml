# Study situation 6 (discourse-oriented co-speech gestures): a TED-style talk with measured
# presentation, beat and pointing gestures over two turns.
name: ted_talk
description: TED-style talk - measured presentation, beat and pointing gestures.
robots: [humanoid58]
random_seed: 16
rates: {control_hz: 100, render_fps: 30}
camera: three_quarter
resolution: [640, 480]
condition: DMVF
on_violation: skip
output: output/ted_talk
turns:
  - user: "Could you give us a short talk about robots in everyday life?"
    speech: "Thank you all for being here. Today I want to talk about something simple: robots are not coming some day, they are already here, in our homes, our hospitals and our schools."
    motion:
      clips:
        - {clip: present, start_s: 0.0}
        - {clip: beat, start_s: 3.0}
        - {clip: point, start_s: 7.2}
  - user: "And what should we do about it?"
    speech: "We should design them together, with care. Because the question is not what robots can do, the question is what we want them to do for us."
    motion:
      clips:
        - {clip: thinking, start_s: 0.0}
        - {clip: beat, start_s: 4.2}
        - {clip: nod, start_s: 8.4}
