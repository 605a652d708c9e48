# Scripted grasps on the cup-and-knife scene. The knife (220 mm, 60 g) lies flat: its 18 x 12 mm
# handle can be pinched from above, its 2 mm blade barely.
name: cup_knife_scripted
scene: ../../models/scenes/cup_knife.xml
seed: 13
layouts: 10
randomise:
  cup: {xy: [0.02, 0.02], yaw_deg: 180}
  knife: {xy: [0.02, 0.02], yaw_deg: 20}
verdict:
  empty_width: 0.0015
grasps:
  - name: cup_top_across_rim
    type: top
    frame: cup
    position: [0, 0, 0.075]
    approach: [0, 0, -1]
    closing: [0, 1, 0]
    opening: 0.095
  - name: knife_handle_pinch
    type: pinch
    frame: knife
    position: [-0.06, 0, 0.018]
    approach: [0, 0, -1]
    closing: [0, 1, 0]
    opening: 0.04
  - name: knife_blade_pinch
    type: pinch
    frame: knife
    position: [0.05, 0, 0.016]
    approach: [0, 0, -1]
    closing: [0, 1, 0]
    opening: 0.04
