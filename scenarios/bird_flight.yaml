# Study situation 3 (animal mimicry): avian flight, both arms flapping like wings.
name: bird_flight
description: Bird flight - the robot spreads its arms and flaps them like wings.
robots: [humanoid58]
random_seed: 13
rates: {control_hz: 100, render_fps: 30}
camera: front
resolution: [640, 480]
condition: DMVF
on_violation: skip
output: output/bird_flight
turns:
  - user: "Can you show me how a bird flies?"
    speech: "I would love to! A bird spreads its wings wide, and flaps them, up and down, up and down, and then it glides on the wind."
    motion: {clip: bird_flight}
