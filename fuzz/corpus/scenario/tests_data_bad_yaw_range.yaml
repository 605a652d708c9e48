# Bad input: yaw half-range above 180 degrees.
name: bad_yaw
scene: models/scenes/cup.xml
randomise:
  cup: {yaw_deg: 200}
grasps:
  - {name: g, position: [0, 0, 0.1]}
