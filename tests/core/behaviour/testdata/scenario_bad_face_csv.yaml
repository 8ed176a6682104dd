robots: [humanoid58, bionic_head25]
turns:
  - speech: "I am sorry."
    face: {blendshapes: face_bad.csv}
