# Benchmark campaign for `testbed bench`: the cup scene, one scripted grasp, many layouts.
name: bench_cup
scene: ../models/scenes/cup.xml
seed: 5
layouts: 200
randomise:
  cup: {xy: [0.04, 0.04], yaw_deg: 180}
grasps:
  - name: top_across_rim
    type: top
    frame: cup
    position: [0, 0, 0.075]
    approach: [0, 0, -1]
    closing: [0, 1, 0]
    opening: 0.095
