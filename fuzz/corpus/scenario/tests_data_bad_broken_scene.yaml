# Bad input: the scene's XML is not well formed (broken_scene.xml).
name: bad_xml
scene: tests/data/bad/broken_scene.xml
grasps:
  - {name: g, position: [0, 0, 0.1]}
