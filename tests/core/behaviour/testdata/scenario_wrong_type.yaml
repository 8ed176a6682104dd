robots: [humanoid58]
rates: {control_hz: fast}
turns:
  - speech: "Hello."
