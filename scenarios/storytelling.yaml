# Study situation 7 (discourse-oriented co-speech gestures): casual storytelling about
# dragons, with freer gestures - thinking, a wide presentation, dragon wings, a shrug.
name: storytelling
description: Storytelling about dragons - thinking, presenting, dragon wings and a shrug.
robots: [humanoid58]
random_seed: 17
rates: {control_hz: 100, render_fps: 30}
camera: front
resolution: [640, 480]
condition: DMVF
on_violation: skip
output: output/storytelling
turns:
  - user: "Could you tell me a story about dragons?"
    speech: "Hmm, let me think. Long ago, high in the mountains, there lived a dragon with shining green scales, and every night it flew over the sleeping villages."
    motion:
      clips:
        - {clip: thinking, start_s: 0.0}
        - {clip: present, start_s: 3.8}
        - {clip: bird_flight, start_s: 6.8}
  - user: "Was the dragon dangerous?"
    speech: "Nobody really knew! Some said it guarded a treasure, others said it was only lonely. Maybe it just wanted a friend."
    motion:
      clips:
        - {clip: shrug, start_s: 0.0}
        - {clip: beat, start_s: 2.8}
        - {clip: head_shake, start_s: 6.6}
