robots: [humanoid58]
turns:
  - motion:
      clips:
        - {clip: wave, start_s: 0.0}
        - {clip: nod, start_s: 1.0}
        - {clip: head_shake, start_s: 1.5}
