# Scripted grasps on the cup scene: a top-down grasp across the rim and a side grasp of the wall.
name: cup_scripted
scene: ../models/scenes/cup.xml
seed: 7
trials: 10
randomise:
  cup: {xy: [0.03, 0.03], yaw_deg: 180}
grasps:
  - name: top_across
    type: top
    frame: cup
    position: [0, 0, 0.075]
    approach: [0, 0, -1]
    closing: [0, 1, 0]
    opening: 0.095
