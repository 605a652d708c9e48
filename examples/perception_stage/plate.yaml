# Worked example (docs/developing.md): the "ega" reflex with the table-height filter in front of it
# (generator "ega_table_filter"), on the paper's plate scene. Table I gives it the row
# "plate [table_filter]". Small: 2 layouts, up to 12 pairs per layout in the "gr" mode.
name: example_ega_table_filter_plate
scene: ../../models/scenes/plate.xml
seed: 101
layouts: 2
randomise:
  plate: {xy: [0.05, 0.05], yaw_deg: 180, colour: true}
generator:
  name: ega_table_filter
  params:
    modes: "gr"
    max_pairs: 12
    all_eight_pairs: 0
    grasp_depth: 0.008
    table_min_height: 0.005    # the stage: edges 5 mm .. 35 mm above the table are kept (the plate
    table_max_height: 0.035    # is 22 mm high: an edge higher up is a stereo mismatch)
execution:
  transfer_speed: 0.25
  lift_speed: 0.15
  hold_time: 1.0
  lift_height: 0.30
verdict:
  empty_width: 0.0015
