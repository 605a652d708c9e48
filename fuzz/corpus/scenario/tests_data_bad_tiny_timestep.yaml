# Bad input: a timestep of 1e-300 s would never finish a trial.
name: bad_timestep
scene: models/scenes/cup.xml
timestep: 1e-300
grasps:
  - {name: g, position: [0, 0, 0.1]}
