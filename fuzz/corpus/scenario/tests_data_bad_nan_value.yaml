# Bad input: settle_time is not a finite number.
name: bad_nan
scene: models/scenes/cup.xml
settle_time: .nan
grasps:
  - {name: g, position: [0, 0, 0.1]}
