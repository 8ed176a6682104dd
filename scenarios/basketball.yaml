# Study situation 2 (common-sense gestures): the user asks for basketball gestures; the robot
# dribbles and shoots.
name: basketball
description: Basketball gestures - dribbling four times, then a two-handed shot.
robots: [humanoid58]
random_seed: 12
rates: {control_hz: 100, render_fps: 30}
camera: three_quarter
resolution: [640, 480]
condition: DMVF
on_violation: skip
output: output/basketball
turns:
  - user: "Could you show me some basketball gestures?"
    speech: "Of course! First I dribble the ball, low and steady, right beside me. Then I bring it up over my head, and shoot!"
    motion: {clip: basketball}
