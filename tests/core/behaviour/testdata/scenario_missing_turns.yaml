robots: [humanoid58]
condition: VF
