# Study situation 5 (dramatic expression): enacting the nursery rhyme "I'm a little teapot".
name: teapot
description: "I'm a little teapot - the handle, the spout, and tipping over to pour."
robots: [humanoid58]
random_seed: 15
rates: {control_hz: 100, render_fps: 30}
camera: front
resolution: [640, 480]
condition: DMVF
on_violation: skip
output: output/teapot
turns:
  - user: "Can you act out I'm a little teapot?"
    speech: "I'm a little teapot, short and stout. Here is my handle, here is my spout. When I get all steamed up, hear me shout: tip me over and pour me out!"
    motion: {clip: teapot}
