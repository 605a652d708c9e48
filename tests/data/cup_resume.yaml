# Test campaign for kill / resume (tests/apps/test_cli.cc): 5 layouts x 2 grasps = 10 trials.
name: cup_resume
scene: ../../models/scenes/cup.xml
seed: 77
layouts: 5
randomise:
  cup: {xy: [0.03, 0.03], yaw_deg: 90}
execution: {hold_time: 0.3}
verdict: {empty_width: 0.002}
grasps:
  - name: top_across_rim
    type: top
    frame: cup
    position: [0, 0, 0.075]
    opening: 0.095
  - name: miss_beside
    type: miss
    frame: cup
    position: [0, -0.10, 0.05]
    opening: 0.06
