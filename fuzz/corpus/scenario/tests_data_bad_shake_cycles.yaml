# Bad input: 2e9 shake cycles.
name: bad_shake
scene: models/scenes/cup.xml
execution: {shake: true, shake_cycles: 2000000000}
grasps:
  - {name: g, position: [0, 0, 0.1]}
