# Bad input: `layouts` is not an integer (line 4).
name: bad_type
scene: ../../../models/scenes/cup.xml
layouts: many
grasps:
  - {name: g, position: [0, 0, 0.1]}
