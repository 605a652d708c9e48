# Bad input: a position with two numbers.
name: bad_vector
scene: models/scenes/cup.xml
grasps:
  - {name: g, position: [0, 0.1]}
