<!--
  The sensor-frame calibration of the assembly cell (Merlet, section 2.2): a straight ruler
  is fixed on the table, which lies on the 6-axis F/T sensor; the SCARA holds a probe (a
  stylus) in its gripper and hits the ruler's side face at n points. The contact positions
  give the ruler's line, the forces (sensor frame) its normal as the sensor sees it: the
  rotation between the two is the sensor's mounting yaw.

  Frames and units: SI. World = robot base frame, as phase1.xml (origin on q1, z up). The
  table top is at z = 0. The arm, wrist, gripper and servos are phase1.xml's, copied
  verbatim (same names, same parameters, so CellSim loads this scene as it loads phase 1 and
  the robot section of the config is the same, tool_length = 0.12); only the plug is
  replaced by the probe. TCP (site "tcp") = the probe's tip, 0.12 m below the flange.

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

  <!-- phase1.xml's integration settings (same arm, same servos, same 4 steps per 1 ms tick);
       the probe's contact is softer than the plug's (below), so this step is ample. -->
  <option timestep="0.00025" gravity="0 0 -9.81" integrator="Euler" cone="pyramidal"
          iterations="100" tolerance="1e-10"/>

  <!-- one probe against a box: a handful of contacts -->
  <size njmax="200" nconmax="50"/>

  <visual>
    <global offwidth="1280" offheight="960"/>
  </visual>

  <default>
    <!-- arm, wrist and gripper: visual only (as phase1.xml) -->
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

    <!-- ============================== the SCARA ============================== -->
    <!-- Datasheet-class 800 mm-reach SCARA (Epson LS20-804 class; limits and speeds are of that
         class, not verified against one sheet): J1 +-132 deg, J2 +-149 deg, J3 420 mm stroke,
         J4 +-360 deg; max speeds J1 7.3 rad/s, J2 11.5 rad/s, J3 1.1 m/s, J4 41.9 rad/s (the
         speed limits are the controller's business: cell::ScaraGeometry::qd_max).
         Armature = motor rotor inertia reflected through the gearbox / ball screw
         (assumption: 1e-4 kg m^2 rotor, ratios 1:80, 1:50, 20 mm lead, 1:30). -->
    <body name="link1" pos="0 0 0">
      <!-- link 1: cast arm, 12 kg, centre of mass mid-link (assumption) -->
      <inertial pos="0.2 0 0.55" mass="12" diaginertia="0.05 0.25 0.25"/>
      <joint name="q1" type="hinge" axis="0 0 1" limited="true" range="-2.30 2.30"
             armature="0.64" damping="0"/>
      <geom type="capsule" fromto="0 0 0.55 0.45 0 0.55" size="0.06"/>
      <body name="link2" pos="0.45 0 0">
        <!-- link 2 with the J3/J4 motors at its end: 8 kg (assumption) -->
        <inertial pos="0.2 0 0.6" mass="8" diaginertia="0.03 0.12 0.12"/>
        <joint name="q2" type="hinge" axis="0 0 1" limited="true" range="-2.60 2.60"
               armature="0.25" damping="0"/>
        <geom type="capsule" fromto="0 0 0.6 0.35 0 0.6" size="0.05"/>
        <!-- the quill (ball-screw spline): body frame = flange, qpos(q3) = flange height -->
        <body name="quill" pos="0.35 0 0">
          <!-- spline shaft, 0.6 m, 2 kg (assumption) -->
          <inertial pos="0 0 0.3" mass="2" diaginertia="0.06 0.06 0.0002"/>
          <joint name="q3" type="slide" axis="0 0 1" limited="true" range="0 0.42"
                 armature="10" damping="0"/>
          <geom type="cylinder" fromto="0 0 0 0 0 0.6" size="0.0125"/>
          <body name="flange" pos="0 0 0">
            <!-- flange and the fixed plate of the wrist: 0.3 kg (assumption) -->
            <inertial pos="0 0 -0.01" mass="0.3" diaginertia="3e-4 3e-4 5e-4"/>
            <joint name="q4" type="hinge" axis="0 0 1" limited="true" range="-6.28 6.28"
                   armature="0.009" damping="0"/>
            <geom type="cylinder" fromto="0 0 0 0 0 -0.02" size="0.04"/>
            <!-- passive compliant wrist (the paper's parallel wrist used passively): two
                 horizontal slides in the tool frame with springs and dampers.
                 stiffness 2000 N/m: 5 N at full travel (assumption: soft enough that
                 the chamfer's lateral force centres the plug, see the paper's ~2 mm
                 corrections); damping 30 N s/m (about 0.6 of critical for the 0.45 kg
                 moving part: "the damping is strong", paper 2.3.1); travel -0.0025 0.0025 m (the paper:
                 ~2 mm errors corrected passively, failures beyond 3 mm).
                 Stiff limit stops (solreflimit = 2 timestep). -->
            <body name="wrist_x_plate" pos="0 0 0">
              <!-- intermediate plate, 0.1 kg (assumption) -->
              <inertial pos="0 0 -0.03" mass="0.1" diaginertia="5e-5 5e-5 1e-4"/>
              <joint name="wrist_x" type="slide" axis="1 0 0" limited="true" range="-0.0025 0.0025"
                     stiffness="2000" damping="30" solreflimit="0.0005 1"/>
              <geom type="box" size="0.035 0.035 0.005" pos="0 0 -0.03"/>
              <body name="gripper" pos="0 0 0">
                <!-- gripper (pneumatic parallel gripper class): 0.35 kg (assumption) -->
                <inertial pos="0 0 -0.07" mass="0.35" diaginertia="4e-4 4e-4 2e-4"/>
                <joint name="wrist_y" type="slide" axis="0 1 0" limited="true" range="-0.0025 0.0025"
                       stiffness="2000" damping="30" solreflimit="0.0005 1"/>
                <geom type="box" size="0.03 0.03 0.03" pos="0 0 -0.07"/>
                <!-- two fingers (phase1.xml's, visual), closed on the probe's shank -->
                <geom type="box" size="0.004 0.01 0.012" pos="0.019 0 -0.106"/>
                <geom type="box" size="0.004 0.01 0.012" pos="-0.019 0 -0.106"/>
                <!-- the probe, rigid in the fingers; body frame = its tip = TCP. A stylus
                     of 8 mm diameter with a hemispherical end, 50 mm long (a capsule from
                     the tip up; assumption: a turned steel pin, 0.02 kg). -->
                <body name="probe" pos="0 0 -0.12">
                  <site name="tcp" pos="0 0 0" size="0.002" rgba="1 0 0 1"/>
                  <geom name="probe" class="probe" type="capsule" size="0.004"
                        fromto="0 0 0.004 0 0 0.05"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>

    <!-- ============================== the table ============================== -->
    <!-- The table plate is mounted on the 6-axis F/T sensor; the body frame is the sensor
         origin (the sensor's tool face), under the plate's centre. Site axes = base axes:
         CellSim applies the sensor's hidden yaw itself. -->
    <body name="table" pos="0.55 0 -0.02">
      <site name="ft_site" pos="0 0 0" size="0.01" rgba="0 1 0 1"/>
      <!-- aluminium plate 400 x 300 x 20 mm, 2700 kg/m^3 (6.5 kg: a realistic sensor bias,
           as phase1.xml); it collides, so a probe sent too low meets it -->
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


  <!-- joint servos: force = kp (ctrl - q) - kv qd; CellSim folds the feed-forward velocity
       into ctrl = q* + (kv/kp) qd*. Gains stiff like a real SCARA servo (assumption: 20-40 Hz
       closed-loop bandwidth with the armature above; at the TCP ~5e5 N/m laterally,
       2e5 N/m along z: 100 N along the insertion axis sags 0.5 mm). Force ranges of the
       class (assumption): J3 thrust 500 N (its weight is held by CellSim's constant
       compensation, the servo's integral term). -->
  <actuator>
    <general name="a_q1" joint="q1" gainprm="1.5e5" biastype="affine" biasprm="0 -1.5e5 -1500"
             forcelimited="true" forcerange="-400 400"/>
    <general name="a_q2" joint="q2" gainprm="8e4" biastype="affine" biasprm="0 -8e4 -500"
             forcelimited="true" forcerange="-200 200"/>
    <general name="a_q3" joint="q3" gainprm="2e5" biastype="affine" biasprm="0 -2e5 -3000"
             forcelimited="true" forcerange="-500 500"/>
    <general name="a_q4" joint="q4" gainprm="300" biastype="affine" biasprm="0 -300 -3.5"
             forcelimited="true" forcerange="-30 30"/>
  </actuator>

  <sensor>
    <!-- the table's 6-axis sensor: force and torque of the world on the table subtree at
         ft_site (MuJoCo: includes the subtree's weight, the bias a real sensor shows) -->
    <force name="ft_force" site="ft_site"/>
    <torque name="ft_torque" site="ft_site"/>
  </sensor>
</mujoco>
