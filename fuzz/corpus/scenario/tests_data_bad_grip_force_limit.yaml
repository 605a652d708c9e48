# Bad input: 1000 N is above the gripper's safety limit.
name: bad_force
scene: models/scenes/cup.xml
execution: {grip_force: 1000}
grasps:
  - {name: g, position: [0, 0, 0.1]}
