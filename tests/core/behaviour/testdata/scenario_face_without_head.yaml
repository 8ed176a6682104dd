robots: [humanoid58]
turns:
  - speech: "Hello."
    face: {blendshapes: face_good.csv}
