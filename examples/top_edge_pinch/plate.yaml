# Worked example (docs/developing.md): the "top_edge_pinch" grasp source on the paper's plate scene.
# The robot sees the plate through its own stereo camera and pinches its two highest edges from above.
name: example_top_edge_pinch_plate
scene: ../../models/scenes/plate.xml
seed: 7
layouts: 3                      # 3 x 2 pinches: well under a minute on 2 cores
randomise:
  plate: {xy: [0.05, 0.05], yaw_deg: 180, colour: true}
generator:
  name: top_edge_pinch
  params:
    pinches: 2                 # grasp slots per layout: the two highest edges, >= 3 cm apart
    grasp_depth: 0.008         # fingertips 8 mm past the edge
execution:
  lift_height: 0.30            # a plate pinched at its rim hangs below the jaws: lift it clear
verdict:
  empty_width: 0.0015          # closed to 1.5 mm or less = nothing between the jaws
