# Bad input: a 0.5 m opening is beyond the jaws' stroke.
name: bad_stroke
scene: models/scenes/cup.xml
grasps:
  - {name: wide_open, position: [0, 0, 0.1], opening: 0.5}
