<!-- Cameras. MuJoCo cameras look along their local -z with +y up and +x to the right of the image.
     Intrinsics come from fovy only (degrees, vertical): f_px = (height / 2) / tan(fovy / 2).

     stereo_rig: a static body 0.60 m in front of the table centre (y = -0.60) and 0.60 m above the
     table top, pitched down 45 degrees, so its optical axes cross the table plane at the origin
     (0.849 m away). It carries two cameras with PARALLEL optical axes and a 0.12 m baseline along the
     rig's x axis (world +x): stereo_left at x = -0.06, stereo_right at x = +0.06. The whole working
     area, |x|, |y| <= 0.25 m on the table, is in view of both at fovy 45 degrees and a 4:3 image.
     The rig's frame: x = (1, 0, 0), y = (0, cos 45, sin 45), z = (0, -sin 45, cos 45) in the world.

     overview: an oblique bird's-eye view from the front right (1.4 m from the origin), for pictures.
     Include at top level, once. -->
<mujoco>
  <worldbody>
    <body name="stereo_rig" pos="0 -0.60 0.60" xyaxes="1 0 0 0 0.70710678 0.70710678">
      <camera name="stereo_left" pos="-0.06 0 0" fovy="45"/>
      <camera name="stereo_right" pos="0.06 0 0" fovy="45"/>
    </body>
    <camera name="overview" pos="0.8 -0.8 0.9" xyaxes="0.7071 0.7071 0 -0.4247 0.4247 0.7995" fovy="45"/>
  </worldbody>
</mujoco>
