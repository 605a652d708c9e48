# Bad input: closing direction parallel to the approach (line 8).
name: bad_parallel
scene: models/scenes/cup.xml
grasps:
  - name: g
    position: [0, 0, 0.1]
    approach: [0, 0, -1]
    closing: [0, 0, 2]
