<mujoco>
  <worldbody>
    <geom type="plane" size="1 1 0.1"/>
  </worldbody>
</mujoco>
