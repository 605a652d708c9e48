# Bad input: 1e12 s of settling.
name: bad_settle
scene: models/scenes/cup.xml
settle_time: 1e12
grasps:
  - {name: g, position: [0, 0, 0.1]}
