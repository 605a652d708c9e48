# Bad input: 1e9 s of hold.
name: bad_hold
scene: models/scenes/cup.xml
execution: {hold_time: 1e9}
grasps:
  - {name: g, position: [0, 0, 0.1]}
