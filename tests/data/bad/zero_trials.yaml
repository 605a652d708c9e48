# Bad input: layouts must be >= 1.
name: bad_zero_trials
scene: ../../../models/scenes/cup.xml
layouts: 0
grasps:
  - {name: g, position: [0, 0, 0.1]}
