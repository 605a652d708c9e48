# Quick look (scripts/run_campaign.sh --quick): the same scene, randomisation and generator as
# ../box_cup_bottle.yaml, with 2 layouts and 1 pair per filter mode (64 slots).
name: paper_box_cup_bottle_quick
scene: ../../../models/scenes/box_cup_bottle.xml
seed: 104
fingertips: microjoystick       # the paper's FSR tips (raw counts; the robot reads newtons through their inverse)
layouts: 2
randomise:
  box: {xy: [0.015, 0.015], yaw_deg: 20, colour: true}
  cup: {xy: [0.015, 0.015], yaw_deg: 180, colour: true}
  bottle: {xy: [0.015, 0.015], yaw_deg: 180, colour: true}
generator:
  name: ega
  params:
    modes: "gr,gr+pl,gr+col,gr+pl+col"
    all_eight_pairs: 1
    max_pairs: 60
    seed: 1
    min_coplanarity: 0.7       # calibrated on the paper's ungrouped pl retention (scenarios/paper/README.md)
    grasp_depth: 0.008        # fingertips 8 mm past the edge: no surface is reconstructed, so
                              # deeper jaws hit what lies beyond it (scenarios/paper/README.md)
execution:
  transfer_speed: 0.25        # faster free moves and a shorter hold than the defaults (the same
  lift_speed: 0.15            # verdicts on the cup scene, 25 % less simulated time per trial)
  hold_time: 1.0
  lift_height: 0.30           # a 200 mm plate pinched at its rim hangs below the jaws: lift it clear
verdict:
  empty_width: 0.0015         # closed to 1.5 mm or less = nothing between the jaws
camera: {width: 1280, height: 960}  # N (3D primitives) of the paper's order: docs/grasping.md "Image size"
