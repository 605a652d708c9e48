# Bad input: the scene is a directory, not an MJCF file.
name: bad_scene_dir
scene: models/scenes
grasps:
  - {name: g, position: [0, 0, 0.1]}
