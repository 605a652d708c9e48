# Bad input: the scene file does not exist.
name: bad_scene
scene: ../../../models/scenes/no_such_scene.xml
grasps:
  - {name: g, position: [0, 0, 0.1]}
