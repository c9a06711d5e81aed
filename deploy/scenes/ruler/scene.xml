<!--
  The sensor-frame calibration of the assembly cell (Merlet, section 2.2): a straight ruler
  is fixed on the table, which lies on the 6-axis F/T sensor; the SCARA holds a probe (a
  stylus) in its gripper and hits the ruler's side face at n points. The contact positions
  give the ruler's line, the forces (sensor frame) its normal as the sensor sees it: the
  rotation between the two is the sensor's mounting yaw.

  Frames and units: SI. World = robot base frame, as phase1/scene.xml (origin on q1, z up). The
  table top is at z = 0. The arm, wrist, gripper and servos are ../scara_arm.xml and
  ../scara_actuators.xml, as in every scene (so the robot section of the config is the same,
  tool_length = 0.12); the tool in the gripper, tool.xml beside this file, is the probe. TCP (site "tcp") = the probe's tip, 0.12 m below the flange.

  The ruler (ground truth; the procedure is only told a rough line, see
  deploy/config/cell-sim-ruler.yaml): a steel bar 300 x 20 x 40 mm standing on the table,
  its long axis at 78 deg from the base x axis, centre at (0.55, 0.01). Direction
  d = (cos 78, sin 78) = (0.20791, 0.97815); its normal toward the robot's base
  n = (-sin 78, cos 78) = (-0.97815, 0.20791); the face toward the robot is the line through
  centre + 0.01 n = (0.540219, 0.012079) along d. A probe of radius 0.004 touching it has its axis (the TCP's
  x, y) on the parallel line 0.004 m further toward the robot.

  Collisions: only the probe (class "probe") and the table's geoms (class "ruler") collide;
  the arm, wrist and gripper geoms are visual (their inertia is given explicitly).
-->
<mujoco model="cell_ruler">
  <compiler angle="radian" inertiafromgeom="auto"/>

  <!-- phase1/scene.xml's integration settings (same arm, same servos, same 4 steps per 1 ms tick);
       the probe's contact is softer than the plug's (below), so this step is ample. -->
  <option timestep="0.00025" gravity="0 0 -9.81" integrator="Euler" cone="pyramidal"
          iterations="100" tolerance="1e-10"/>

  <!-- one probe against a box: a handful of contacts -->
  <size njmax="200" nconmax="50"/>

  <visual>
    <global offwidth="1280" offheight="960"/>
  </visual>

  <default>
    <!-- arm, wrist and gripper: visual only (as phase1/scene.xml) -->
    <geom contype="0" conaffinity="0" group="1" rgba="0.75 0.75 0.8 1"/>
    <default class="probe">
      <!-- the probe: a hardened steel stylus, 7850 kg/m^3. friction 0.3: steel on steel, dry
           (handbook 0.15 lubricated .. 0.6 clean dry; assumption: a workshop ruler, lightly
           oiled). Contact time constant 0.002 s = 8 steps, critically damped (assumption:
           a stiff contact next to the 2000 N/m wrist, which then sets the compliance: at
           5 N the penetration stays below 0.05 mm). -->
      <geom contype="1" conaffinity="2" group="0" density="7850" friction="0.3 0.005 0.0001"
            condim="3" solref="0.002 1" solimp="0.95 0.99 0.0005" rgba="0.2 0.4 0.9 1"/>
    </default>
    <default class="ruler">
      <!-- the table's geoms: same contact model as the probe (MuJoCo mixes per pair) -->
      <geom contype="2" conaffinity="1" group="0" friction="0.3 0.005 0.0001" condim="3"
            solref="0.002 1" solimp="0.95 0.99 0.0005" rgba="0.9 0.6 0.2 1"/>
    </default>
  </default>

  <worldbody>
    <light pos="0.5 0 1.5" dir="0 0 -1" directional="true"/>
    <!-- floor, 0.75 m below the table top (a standard work-table height; visual) -->
    <geom name="floor" type="plane" size="2 2 0.05" pos="0 0 -0.75" rgba="0.3 0.3 0.3 1"/>
    <!-- SCARA pedestal (visual): the arm is mounted on a column next to the table -->
    <geom name="pedestal" type="cylinder" size="0.1 0.65" pos="0 0 -0.1"/>

    <include file="../scara_arm.xml"/>

    <!-- ============================== the table ============================== -->
    <!-- The table plate is mounted on the 6-axis F/T sensor; the body frame is the sensor
         origin (the sensor's tool face), under the plate's centre. Site axes = base axes:
         CellSim applies the sensor's hidden yaw itself. -->
    <body name="table" pos="0.55 0 -0.02">
      <site name="ft_site" pos="0 0 0" size="0.01" rgba="0 1 0 1"/>
      <!-- aluminium plate 400 x 300 x 20 mm, 2700 kg/m^3 (6.5 kg: a realistic sensor bias,
           as phase1/scene.xml); it collides, so a probe sent too low meets it -->
      <geom name="plate" class="ruler" type="box" size="0.2 0.15 0.01" pos="0 0 0.01"
            density="2700" rgba="0.6 0.6 0.65 1"/>
      <!-- the ruler: a steel bar 300 x 20 x 40 mm (7850 kg/m^3, 1.9 kg; assumption: a
           machinist's straight edge, flat within 0.01 mm, far below anything measured
           here), clamped to the plate (rigid in its body). Centre (0, 0.01, 0.04) in the
           table frame = (0.55, 0.01, 0.02) in the base frame; long axis at 78 deg
           (1.3613568 rad) from x: set at an angle that is neither axis of either frame. -->
      <geom name="ruler" class="ruler" type="box" size="0.15 0.01 0.02" pos="0 0.01 0.04"
            euler="0 0 1.3613568166" density="7850" rgba="0.8 0.8 0.2 1"/>
    </body>
  </worldbody>


  <include file="../scara_actuators.xml"/>

  <sensor>
    <!-- the table's 6-axis sensor: force and torque of the world on the table subtree at
         ft_site (MuJoCo: includes the subtree's weight, the bias a real sensor shows) -->
    <force name="ft_force" site="ft_site"/>
    <torque name="ft_torque" site="ft_site"/>
  </sensor>
</mujoco>
