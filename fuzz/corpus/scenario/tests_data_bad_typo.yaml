# Bad input: misspelt key execution.grip_forse (line 5).
name: bad_typo
scene: models/scenes/cup.xml
execution:
  grip_forse: 10
grasps:
  - {name: g, position: [0, 0, 0.1]}
