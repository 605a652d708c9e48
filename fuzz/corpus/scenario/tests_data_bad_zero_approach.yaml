# Bad input: a zero approach direction.
name: bad_approach
scene: models/scenes/cup.xml
grasps:
  - {name: g, position: [0, 0, 0.1], approach: [0, 0, 0]}
