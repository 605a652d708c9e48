# Bad input: mode must be close or open.
name: bad_mode
scene: models/scenes/cup.xml
grasps:
  - {name: g, position: [0, 0, 0.1], mode: squeeze}
