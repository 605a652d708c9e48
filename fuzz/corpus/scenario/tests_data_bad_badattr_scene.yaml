# Bad input: an unknown MJCF attribute (badattr_scene.xml).
name: bad_attr
scene: tests/data/bad/badattr_scene.xml
grasps:
  - {name: g, position: [0, 0, 0.1]}
