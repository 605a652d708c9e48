# Scripted grasps on the plate scene (a 200 mm, 350 g porcelain plate with a 45-degree rim).
# The plate is too wide for the 100 mm stroke, so it can only be pinched at its rim.
name: plate_scripted
scene: ../../models/scenes/plate.xml
seed: 12
layouts: 10
randomise:
  plate: {xy: [0.04, 0.04], yaw_deg: 180}
verdict:
  empty_width: 0.002
grasps:
  - name: rim_pinch_radial    # EGA1-like: pinch the rim from above, jaws closing radially
    type: pinch
    frame: plate
    position: [0.092, 0, 0.022]
    approach: [0, 0, -1]
    closing: [1, 0, 0]
    opening: 0.04
  - name: rim_pinch_tangential  # jaws along the rim: the pads meet the rim's faces at a grazing angle
    type: pinch
    frame: plate
    position: [0.092, 0, 0.022]
    approach: [0, 0, -1]
    closing: [0, 1, 0]
    opening: 0.04
  - name: top_centre          # from above at the centre: nothing fits between the jaws
    type: top
    frame: plate
    position: [0, 0, 0.03]
    approach: [0, 0, -1]
    closing: [0, 1, 0]
    opening: 0.08
