# Bad input: colour range lo > hi.
name: bad_colour
scene: models/scenes/cup.xml
randomise:
  cup: {colour: true, colour_range: [0.9, 0.1]}
grasps:
  - {name: g, position: [0, 0, 0.1]}
