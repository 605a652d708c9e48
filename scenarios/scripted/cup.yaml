# Scripted grasps on the cup scene (a 150 g hollow cup, handle on its +x side).
# Grasps are placed in the cup's frame: they follow its randomised pose (the experimenter's oracle);
# the robot's verdict still comes from finger width and touch alone.
name: cup_scripted
scene: ../../models/scenes/cup.xml
seed: 11
layouts: 10
randomise:
  cup: {xy: [0.04, 0.04], yaw_deg: 180}
verdict:
  empty_width: 0.002        # a pinched 4 mm wall must not read as "closed on nothing"
grasps:
  - name: top_across_rim    # from above, the jaws straddle the whole cup 2 cm below the rim
    type: top
    frame: cup
    position: [0, 0, 0.075]
    approach: [0, 0, -1]
    closing: [0, 1, 0]
    opening: 0.095
  - name: side_wall         # horizontal, from the side opposite the handle
    type: side
    frame: cup
    position: [0, 0, 0.05]
    approach: [1, 0, 0]
    closing: [0, 1, 0]
    opening: 0.095
  - name: rim_pinch         # EGA1-like pinch of the wall at the rim, opposite the handle
    type: pinch
    frame: cup
    position: [-0.038, 0, 0.085]
    approach: [0, 0, -1]
    closing: [1, 0, 0]
    opening: 0.03
  - name: miss_beside       # deliberately 10 cm beside the cup: the jaws close on nothing
    type: miss
    frame: cup
    position: [0, -0.10, 0.05]
    approach: [0, 0, -1]
    closing: [0, 1, 0]
    opening: 0.06
