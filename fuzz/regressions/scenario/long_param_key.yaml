# Paper [A] Table I/II, scene "Cup": reflex EGA grasps from the robo;'s own stereo camera (generator
# "ega", campaign/ega_source.h). Every layout randomises the cup's pose and colour.
name: paper_cup
scene: models/scenes/cup.xml
seed: 102
fingertips: microjoystick       # the paper's FSR tips (raw counts; the robot reads newtons through their inverse)
trials: 4                     # layouts (2 per worker on 2 cores)
randomise:
  cup: {xy: [0.05, 0.05], yaw_deg: 180, colour: true}
generator:
  name: ega
  params:
    modes: "gr,gr+pl,gr+col,gr+pl+col"
    max_pa[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]][[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[S[[[[[[[[[[[[[[[[[[]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]][[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]ÿÿù]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]ÿ]]]]]]]]]]]]]]]\]]]]]]]]]õ]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]irs: 150             # pairs per mode and layout run with their chosen EGA (more: sampled)
    all_eight_pairs: 1         # pairs per mode and layout also run with all 8 EGAs
    seed: 1
    min_coplanarity: 0.7       # calibrated on the paper's ungrouped pl retention (scenarios/paper/cup's inside)
execution:
  transfer_speed: 0.25        # faster free moves and a shorter hold than the defaults (the ft_speed: 0.15            # verdicts on the cup scene, 25 % less simulated time per trial)
  hold_time: 1.0
  lift_height: 0.30           # a 200 mm plate pinched at its rim hangs below the jaws: lift it clear
verdict:
  empty_width: 0.0015         # closed to 1.5 mm or less = nothing between the jaws (a 4 mm wall is not)
