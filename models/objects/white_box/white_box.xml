<!-- Closed white box (white-painted card or plastic): 150 mm (x) x 100 mm (y) x 80 mm (z), 0.200 kg.
     Pure white, for the "white box on a black surface" surface-verification scene.
     Frame: origin at the centre of the bottom face, z up. Include inside a body with a free joint. -->
<mujoco>
  <geom name="white_box_shell" type="box" size="0.075 0.050 0.040" pos="0 0 0.040" mass="0.200"
        rgba="1 1 1 1" friction="0.6 0.005 0.0001"/>
</mujoco>
