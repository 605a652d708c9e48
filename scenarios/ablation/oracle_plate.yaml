# Oracle ablation of paper_plate (same seed, so the same layouts): the reflex fed with ground-truth
# 3D primitives (generator ega_oracle, evaluation/oracle_source.h). Evaluation only.
name: oracle_plate
scene: ../../models/scenes/plate.xml
seed: 101
fingertips: microjoystick       # the paper's FSR tips (raw counts; the robot reads newtons through their inverse)
layouts: 4                     # 2 per worker on 2 cores
randomise:
  plate: {xy: [0.05, 0.05], yaw_deg: 180, colour: true}
generator:
  name: ega_oracle
  params:
    modes: "gr,gr+pl,gr+col,gr+pl+col"
    max_pairs: 150             # pairs per mode and layout run with their chosen EGA (more: sampled)
    all_eight_pairs: 1         # pairs per mode and layout also run with all 8 EGAs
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
  empty_width: 0.0015         # closed to 1.5 mm or less = nothing between the jaws (a 2 mm edge is not)
camera: {width: 1280, height: 960}  # N (3D primitives) of the paper's order: docs/grasping.md "Image size"
