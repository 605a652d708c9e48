<!-- Test scene (tests/campaign/test_campaign_run.cc, divergence case): the cup scene (cup
     upright, handle on +x) plus two "traps", small static spheres whose contacts use a direct
     stiffness of 1e14 (solref < 0 means -stiffness, -damping; priority makes the trap's contact
     parameters win). Whatever first touches a trap is asked to accelerate at ~1e12 m/s^2 and MuJoCo
     flags the state as unstable (mjWARN_BADQACC); layouts and grasps that keep clear are untouched.
     The traps are world geoms, so the layout randomiser's overlap check (object vs object) ignores
     them.
     Includes are relative to this file (MuJoCo 2.2.2 resolves them from the main file's directory). -->
<mujoco model="cup_trap">
  <include file="../../models/common/options.xml"/>
  <include file="../../models/common/table_wood.xml"/>
  <include file="../../models/common/table.xml"/>
  <include file="../../models/gripper/gripper.xml"/>
  <worldbody>
    <body name="cup" pos="0.02 0.03 0.0005">
      <freejoint name="cup_free"/>
      <include file="../../models/objects/cup/cup.xml"/>
    </body>
    <!-- trap_settle: the cup wall reaches it when the cup's axis comes within 5 cm of (-0.05, 0.03) -->
    <geom name="trap_settle" type="sphere" size="0.01" pos="-0.05 0.03 0.05" priority="1"
          solref="-1e14 0" rgba="0.9 0.1 0.1 1"/>
    <!-- trap_reach: 10 cm above the table, 5 cm +x and 10 cm -y of the cup's nominal position; the
         cup cannot reach it (its axis stays >= 6 cm away), but the palm of a grasp placed at
         cup + (0, -0.10, 0.05) does when the cup was shifted by more than 1 cm in +x -->
    <geom name="trap_reach" type="sphere" size="0.01" pos="0.07 -0.07 0.10" priority="1"
          solref="-1e18 0" rgba="0.9 0.1 0.1 1"/>
  </worldbody>
</mujoco>
