# Bad input: a valid MJCF without the gripper (nogripper_scene.xml).
name: bad_nogripper
scene: tests/data/bad/nogripper_scene.xml
grasps:
  - {name: g, position: [0, 0, 0.1]}
