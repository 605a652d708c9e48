# The same layouts and reflex as plate.yaml without the perception stage (generator "ega"), for the
# comparison in docs/developing.md: run both into one database and report, and Table I has the rows
# "plate" and "plate [table_filter]" side by side.
name: example_ega_plain_plate
scene: ../../models/scenes/plate.xml
seed: 101
layouts: 2
randomise:
  plate: {xy: [0.05, 0.05], yaw_deg: 180, colour: true}
generator:
  name: ega
  params:
    modes: "gr"
    max_pairs: 12
    all_eight_pairs: 0
    grasp_depth: 0.008
execution:
  transfer_speed: 0.25
  lift_speed: 0.15
  hold_time: 1.0
  lift_height: 0.30
verdict:
  empty_width: 0.0015
