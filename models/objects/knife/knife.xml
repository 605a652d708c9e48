<!-- Table knife lying flat: 220 mm long along x (handle at -x, blade at +x), 0.060 kg.
     Handle 100 x 18 x 12 mm (plastic), blade 120 x 20 x 2 mm (stainless steel); both rest on the
     table, as a real knife lies on its handle and the flat of its blade.
     Frame: origin at the centre of the footprint (mid-length), on the table plane, z up.
     Include inside a body with a free joint. -->
<mujoco>
  <geom name="knife_handle" type="box" size="0.050 0.009 0.006" pos="-0.060 0 0.006" mass="0.025"
        rgba="0.12 0.10 0.09 1" friction="0.6 0.005 0.0001"/>
  <geom name="knife_blade" type="box" size="0.060 0.010 0.001" pos="0.050 0 0.001" mass="0.035"
        rgba="0.78 0.79 0.82 1" friction="0.5 0.005 0.0001"/>
</mujoco>
