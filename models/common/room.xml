<!-- The room: floor 0.75 m below the table top, and the lights. Include at top level, once. -->
<mujoco>
  <asset>
    <!-- plain and matte on purpose: a patterned floor would fill the top of the stereo images with
         edges that have nothing to do with the objects -->
    <material name="world_floor" rgba="0.40 0.41 0.43 1" specular="0.05" shininess="0.1"/>
  </asset>
  <worldbody>
    <geom name="floor" type="plane" pos="0 0 -0.75" size="3 3 0.05" material="world_floor"/>
    <!-- key light: a spot 2 m up in front and to the right of the table, casting the shadows. Its cone
         (24 deg half-angle) just covers the table top, which keeps the 2048^2 shadow map fine enough
         to avoid most shadow acne on the segmented cup and plate. Plus a soft directional fill. -->
    <light name="light_key" pos="0.5 -0.7 1.8" dir="-0.25 0.35 -1" directional="false" castshadow="true"
           diffuse="0.55 0.55 0.55" specular="0.2 0.2 0.2" cutoff="24" exponent="1"/>
    <light name="light_fill" pos="-0.8 0.6 1.6" dir="0.4 -0.3 -1" directional="true" castshadow="false"
           diffuse="0.25 0.25 0.25" specular="0.05 0.05 0.05"/>
  </worldbody>
</mujoco>
