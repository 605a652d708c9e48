# Bad input: YAML syntax error (unclosed flow sequence) on line 4.
name: bad_syntax
scene: models/scenes/cup.xml
randomise: {cup: {xy: [0.01, 0.01}}
grasps:
  - {name: g, position: [0, 0, 0.1]}
