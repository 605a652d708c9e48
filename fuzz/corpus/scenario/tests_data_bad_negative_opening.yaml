# Bad input: a negative opening.
name: bad_opening
scene: models/scenes/cup.xml
grasps:
  - {name: g, position: [0, 0, 0.1], opening: -0.02}
