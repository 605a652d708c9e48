<mujoco>
  <worldbody>
    <geom type="sphere" size="0.1" frobnicate="2"/>
  </worldbody>
</mujoco>
