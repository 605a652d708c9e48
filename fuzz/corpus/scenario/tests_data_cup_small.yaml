# Test campaign (tests/campaign/test_campaign_run.cc, tests/apps/test_cli.cc): 2 layouts x 3 grasps
# = 6 trials on the cup scene, with a short hold so each trial is ~5 s simulated. Outcomes are mixed
# (success and closed_empty) so the report tables have more than one non-zero cell.
name: cup_small
scene: models/scenes/cup.xml
seed: 20240501
trials: 2
randomise:
  cup: {xy: [0.03, 0.03], yaw_deg: 180, colour: true}
execution: {hold_time: 0.3}
verdict: {empty_width: 0.002}
grasps:
  - name: top_across_rim
    type: top
    frame: cup
    position: [0, 0, 0.075]
    opening: 0.095
  - name: rim_pinch
    type: pinch
    frame: cup
    position: [-0.038, 0, 0.085]
    closing: [1, 0, 0]
    opening: 0.03
  - name: miss_beside
    type: miss
    frame: cup
    position: [0, -0.10, 0.05]
    opening: 0.06
