# Bad input: randomises a body the cup scene does not have ("mug").
name: bad_body
scene: models/scenes/cup.xml
randomise:
  mug: {xy: [0.01, 0.01]}
grasps:
  - {name: g, position: [0, 0, 0.1]}
