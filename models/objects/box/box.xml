<!-- Tea box (cardboard), standing upright: 60 mm (x) x 90 mm (y) x 120 mm (z), 0.100 kg.
     The 60 mm side lies along x so a 100 mm-stroke parallel gripper closing along x can hold it.
     Frame: origin at the centre of the bottom face, z up. Include inside a body with a free joint. -->
<mujoco>
  <geom name="box_shell" type="box" size="0.030 0.045 0.060" pos="0 0 0.060" mass="0.100"
        rgba="0.16 0.48 0.26 1" friction="0.6 0.005 0.0001"/>
</mujoco>
