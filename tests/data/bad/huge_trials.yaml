# Bad input: 1073741825 layouts x 1 grasp is past the 10,000,000-trial bound (and 4 grasps would wrap 32 bits).
name: bad_huge_trials
scene: ../../../models/scenes/cup.xml
layouts: 1073741825
grasps:
  - {name: g, position: [0, 0, 0.1]}
