robots: [humanoid58]
turns:
  - speech: "Hello."
    gesture: {clip: wave}
