# Bad input: a grasp placed in the frame of a body the cup scene does not have ("bottle").
name: bad_frame
scene: models/scenes/cup.xml
grasps:
  - {name: g, position: [0, 0, 0.1]}
  - {name: on_bottle, frame: bottle, position: [0, 0, 0.1]}
