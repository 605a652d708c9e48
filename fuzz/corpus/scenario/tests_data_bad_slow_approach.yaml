# Bad input: an approach at 1e-9 m/s takes 1e8 s.
name: bad_slow
scene: models/scenes/cup.xml
execution: {approach_speed: 1e-9}
grasps:
  - {name: g, position: [0, 0, 0.1]}
