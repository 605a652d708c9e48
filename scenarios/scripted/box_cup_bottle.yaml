# Scripted grasps on the box, cup and bottle scene (three objects in a row, 4+ cm apart).
name: box_cup_bottle_scripted
scene: ../../models/scenes/box_cup_bottle.xml
seed: 14
layouts: 10
randomise:
  box: {xy: [0.01, 0.01], yaw_deg: 10}
  cup: {xy: [0.01, 0.01], yaw_deg: 180}
  bottle: {xy: [0.01, 0.01], yaw_deg: 180}
grasps:
  - name: box_top             # from above across the 60 mm side
    type: top
    frame: box
    position: [0, 0, 0.09]
    approach: [0, 0, -1]
    closing: [1, 0, 0]
    opening: 0.09
  - name: cup_top_across_rim
    type: top
    frame: cup
    position: [0, 0, 0.075]
    approach: [0, 0, -1]
    closing: [0, 1, 0]
    opening: 0.095
  - name: bottle_side         # horizontal from the front (-y, the cameras' side), across the 65 mm body
    type: side
    frame: world
    target: bottle
    position: [0.115, 0.03, 0.09]
    approach: [0, 1, 0]
    closing: [1, 0, 0]
    opening: 0.095
  - name: bottle_neck_top     # from above on the 27 mm neck
    type: top
    frame: bottle
    position: [0, 0, 0.195]
    approach: [0, 0, -1]
    closing: [0, 1, 0]
    opening: 0.06
