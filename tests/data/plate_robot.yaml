# Test campaign for the loopback robot (tests/apps/test_cli_robot.cc): the quick paper plate campaign
# (scenarios/paper/quick/plate.yaml) cut to 1 layout and 2 filter modes, so the robot's camera, the
# perception, the EGA reflex and the FSR fingertips all cross the robot protocol (about 40 trials).
name: plate_robot
scene: ../../models/scenes/plate.xml
seed: 101
fingertips: microjoystick
layouts: 1
randomise:
  plate: {xy: [0.05, 0.05], yaw_deg: 180, colour: true}
generator:
  name: ega
  params:
    modes: "gr,gr+col"
    all_eight_pairs: 1
    max_pairs: 60
    seed: 1
    min_coplanarity: 0.7
    grasp_depth: 0.008
execution:
  transfer_speed: 0.25
  lift_speed: 0.15
  hold_time: 1.0
  lift_height: 0.30
verdict:
  empty_width: 0.0015
camera: {width: 1280, height: 960}
