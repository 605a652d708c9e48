<!-- Parallel-jaw gripper on a free-floating 6-DoF mount (see README.md in this folder).
     Frames: the mount body's frame IS the tool centre point (TCP): z = approach, y = closing line
     (left finger at +y), x = y × z. The mocap body gripper_target is the Cartesian pose setpoint;
     a weld pulls the mount onto it (the "arm"). Include at top level of a scene. -->
<mujoco model="gripper">
  <default>
    <default class="gripper">
      <!-- finger damping is implicit in the integrator; it carries most of the jaw servo damping -->
      <joint damping="20" armature="0.01"/>
      <geom contype="1" conaffinity="1" condim="4" friction="0.8 0.01 0.001" solref="0.004 1"
            solimp="0.95 0.99 0.001" rgba="0.25 0.25 0.28 1"/>
      <site group="4" rgba="1 0.2 0.2 0.6"/>
      <default class="gripper_pad">
        <!-- rubber pads: high friction, torsional and rolling friction resist object swing -->
        <geom condim="6" friction="1.2 0.02 0.002" rgba="0.1 0.1 0.1 1"/>
      </default>
      <default class="gripper_cell">
        <site type="sphere" size="0.002" rgba="0.9 0.8 0.1 1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="gripper_target" mocap="true" pos="0 0 0.40" quat="0 1 0 0">
      <site name="gripper_target_site" type="sphere" size="0.004" group="5" rgba="0 1 0 0.5"/>
    </body>

    <!-- parked 0.40 m above the table, approach pointing down -->
    <body name="gripper_mount" pos="0 0 0.40" quat="0 1 0 0" childclass="gripper">
      <freejoint name="gripper_free"/>
      <inertial pos="0 0 -0.09" mass="0.05" diaginertia="2e-5 2e-5 2e-5"/>
      <site name="gripper_tcp" type="sphere" size="0.003" rgba="0 0.6 1 1"/>

      <body name="gripper_palm">
        <!-- flange / wrist force-torque sensor at the back of the palm -->
        <site name="gripper_ft" pos="0 0 -0.085" type="cylinder" size="0.02 0.003"/>
        <geom name="gripper_palm_col" type="box" pos="0 0 -0.065" size="0.03 0.075 0.02" mass="0.70"/>
        <geom name="gripper_flange" type="cylinder" pos="0 0 -0.095" size="0.03 0.01" mass="0.0"
              contype="0" conaffinity="0" rgba="0.5 0.5 0.55 1"/>
        <!-- hand-eye fiducial: a magenta ball on the flange, centre (0, 0, -0.113) in the TCP frame
             (docs/objectbirth.md); massless and collision-free, so the physics is unchanged -->
        <geom name="gripper_marker" type="sphere" pos="0 0 -0.113" size="0.008" mass="0.0"
              contype="0" conaffinity="0" rgba="1 0 1 1"/>

        <!-- left finger at +y; joint value = half the opening width -->
        <body name="gripper_finger_left">
          <joint name="gripper_finger_left_joint" type="slide" axis="0 1 0" range="0 0.05" limited="true"/>
          <geom name="gripper_finger_left_col" type="box" pos="0 0.012 -0.015" size="0.01 0.006 0.03"
                mass="0.08"/>
          <geom name="gripper_pad_left" class="gripper_pad" type="box" pos="0 0.003 0" size="0.01 0.003 0.015"
                mass="0.02"/>
          <!-- tip frame: z = inward pad normal (-y), x = north (approach, +z), y = east -->
          <site name="gripper_pad_left" pos="0 0 0" xyaxes="0 0 1 -1 0 0" type="box" size="0.015 0.01 0.0005"/>
          <site name="gripper_pad_left_n" class="gripper_cell" pos="0 0 0.008"/>
          <site name="gripper_pad_left_s" class="gripper_cell" pos="0 0 -0.008"/>
          <site name="gripper_pad_left_e" class="gripper_cell" pos="-0.008 0 0"/>
          <site name="gripper_pad_left_w" class="gripper_cell" pos="0.008 0 0"/>
        </body>

        <body name="gripper_finger_right">
          <joint name="gripper_finger_right_joint" type="slide" axis="0 -1 0" range="0 0.05" limited="true"/>
          <geom name="gripper_finger_right_col" type="box" pos="0 -0.012 -0.015" size="0.01 0.006 0.03"
                mass="0.08"/>
          <geom name="gripper_pad_right" class="gripper_pad" type="box" pos="0 -0.003 0" size="0.01 0.003 0.015"
                mass="0.02"/>
          <site name="gripper_pad_right" pos="0 0 0" xyaxes="0 0 1 1 0 0" type="box" size="0.015 0.01 0.0005"/>
          <site name="gripper_pad_right_n" class="gripper_cell" pos="0 0 0.008"/>
          <site name="gripper_pad_right_s" class="gripper_cell" pos="0 0 -0.008"/>
          <site name="gripper_pad_right_e" class="gripper_cell" pos="0.008 0 0"/>
          <site name="gripper_pad_right_w" class="gripper_cell" pos="-0.008 0 0"/>
        </body>
      </body>
    </body>
  </worldbody>

  <tendon>
    <!-- the opening width between the pads: q_left + q_right -->
    <fixed name="gripper_width">
      <joint joint="gripper_finger_left_joint" coef="1"/>
      <joint joint="gripper_finger_right_joint" coef="1"/>
    </fixed>
  </tendon>

  <equality>
    <!-- the "arm": a compliant weld, like an arm under Cartesian impedance control (about 1.5 kN/m:
         ~1 mm sag holding 150 g). A stiff weld (solimp 0.95) fights the contact solver and gives
         80-200 N impact spikes at 2-5 cm/s; this one gives ~6 N at 5 cm/s. -->
    <weld name="gripper_weld" body1="gripper_target" body2="gripper_mount" solref="0.02 1"
          solimp="0.5 0.7 0.01"/>
    <!-- the jaws are mechanically coupled (rack and pinion): they move symmetrically -->
    <joint name="gripper_coupling" joint1="gripper_finger_left_joint" joint2="gripper_finger_right_joint"
           polycoef="0 1 0 0 0" solref="0.004 1"/>
  </equality>

  <actuator>
    <!-- jaw force (N, per jaw, + opens); the gripper's firmware controller lives in the sim driver -->
    <motor name="gripper_jaws" tendon="gripper_width" gear="1" ctrlrange="-60 60" ctrllimited="true"/>
  </actuator>

  <sensor>
    <force name="gripper_ft_force" site="gripper_ft"/>
    <torque name="gripper_ft_torque" site="gripper_ft"/>
  </sensor>
</mujoco>
