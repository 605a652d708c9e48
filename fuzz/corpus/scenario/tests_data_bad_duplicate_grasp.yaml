# Bad input: two grasps named g.
name: bad_dup
scene: models/scenes/cup.xml
grasps:
  - {name: g, position: [0, 0, 0.1]}
  - {name: g, position: [0, 0, 0.2]}
