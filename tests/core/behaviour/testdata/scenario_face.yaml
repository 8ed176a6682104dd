robots: [humanoid58, bionic_head25]
camera: face_closeup
turns:
  - user: "I lost."
    speech: "I am sorry."
    motion: {clip: nod}
    face: {blendshapes: face_good.csv}
