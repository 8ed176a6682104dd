robots: [humanoid58]
condition: XMVF
turns:
  - speech: "Hello."
