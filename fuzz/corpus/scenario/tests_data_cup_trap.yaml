# Test campaign for simulation divergence (tests/campaign/test_campaign_run.cc), on cup_trap.xml:
# 4 layouts x 2 grasps. With this seed the cup lands on trap_settle in one layout (both of its
# trials diverge while settling) and the "beside" grasp's palm hits trap_reach in another (that
# trial diverges during execution); the test recomputes which from the layout seeds.
name: cup_trap
scene: tests/data/cup_trap.xml
seed: 328
trials: 4
randomise:
  cup: {xy: [0.04, 0.04]}
execution: {hold_time: 0.2}
verdict: {empty_width: 0.002}
grasps:
  - name: top_across_rim
    type: top
    frame: cup
    position: [0, 0, 0.075]
    opening: 0.095
  - name: beside
    type: miss
    frame: cup
    position: [0, -0.10, 0.05]
    opening: 0.06
