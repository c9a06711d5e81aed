<!--
  Phase 4 of the assembly cell (Merlet, "C-surface" force feedback, section 2.6): the plug is
  screwed into the manifold, the insertion axis vertical. The gripper holds the plug's
  square drive (its moulded handle) "as in Phase 1" but not on the plug's axis: the plug's
  axis is 2 mm from the gripper's z axis (the paper: "a small distance", no value;
  assumption), so turning the gripper about its own axis moves the grasp on a circle about
  the plug's axis, which the thread holds still: the lateral forces follow a sine of the
  rotation angle unless x, y follow.

  Frames and units: SI. World = robot base frame, as phase1.xml. The arm, wrist and servos
  are phase1.xml's, copied verbatim (same names, same parameters; tool_length = 0.12). The
  TCP (site "tcp") is on the gripper's axis at the bottom of its palm (the face that pushes
  on the plug's drive).

  The thread: the plug is a body of the table (the manifold) on two joints along the
  vertical line x = 0.55, y = 0 (the plug's axis): a hinge "thread" and a slide
  "thread_z", coupled by an equality constraint thread_z = pitch / (2 pi) * thread with
  pitch 4 mm, right-handed (turning clockwise seen from above, thread < 0, screws
  the plug down; assumption: a coarse plastic thread of a drain-filter cap, the paper gives
  none). The constraint is as stiff as the contacts (time constant 2 steps, impedance
  0.99..0.999: measured ~0.05 mm of axial give under 6 N, the flanks of a plastic thread),
  so the plug advances only by turning and carries the axial force. The hinge has the screwing torque: frictionloss 0.1 N m
  (assumption: the seal's and the flanks' drag of a hand-tight plastic cap) and damping
  0.05 N m s/rad; armature 1e-4 kg m^2 and 0.05 kg on the slide (lumped effective inertia of
  the plug and its seal, so that a contact-driven body stays resolvable at this time step;
  no effect on the quasi-static forces). At the start the plug is engaged in the thread;
  slide range 10 mm down (2.5 turns: far more than the robot's 150 deg).

  The engagement: the plug's drive is a square boss 10 x 10 mm, 6 mm high, centred on its
  axis, its top at z = 0.06. The gripper's closed jaws form a square socket of eight
  vertical pins (capsules of radius 1.5 mm, two per face, 3 mm either side of the face's
  middle, 0.1 mm clearance) around a point 2 mm along the tool's x from the gripper's
  axis, and a palm (a sphere of 3 mm, its bottom at the TCP) that pushes on the boss's top:
  x, y and the rotation are transmitted through contacts, the axial force through the palm.
  The pins' rounded ends are the lead-in that captures the boss from a start error of up
  to ~1.5 mm. Friction 0.25 (plastic on plastic, dry, as phase 1).
-->
<mujoco model="cell_phase4">
  <compiler angle="radian" inertiafromgeom="auto"/>

  <!-- phase1.xml's integration settings (same arm, same servos, 4 steps per 1 ms tick) -->
  <option timestep="0.00025" gravity="0 0 -9.81" integrator="Euler" cone="pyramidal"
          iterations="100" tolerance="1e-10"/>

  <size njmax="500" nconmax="100"/>

  <visual>
    <global offwidth="1280" offheight="960"/>
  </visual>

  <default>
    <!-- arm, wrist and gripper: visual only -->
    <geom contype="0" conaffinity="0" group="1" rgba="0.75 0.75 0.8 1"/>
    <default class="drive">
      <!-- the gripper's socket pins and palm (steel on plastic, friction 0.25 as phase 1);
           contact time constant 0.0005 s = 2 steps, critically damped (as phase 1) -->
      <geom contype="1" conaffinity="2" group="0" friction="0.25 0.005 0.0001" condim="3"
            solref="0.0005 1" solimp="0.95 0.99 0.0005" rgba="0.2 0.4 0.9 1"/>
    </default>
    <default class="part">
      <!-- the plug's drive (moulded plastic): same contact model -->
      <geom contype="2" conaffinity="1" group="0" friction="0.25 0.005 0.0001" condim="3"
            solref="0.0005 1" solimp="0.95 0.99 0.0005" rgba="0.9 0.6 0.2 1"/>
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
                <!-- the jaws (visual) and the socket they form (collide), see the header -->
                <geom type="box" size="0.012 0.012 0.01" pos="0.002 0 -0.105"/>
                <geom name="palm" class="drive" type="sphere" size="0.003" pos="0.002 0 -0.117"/>
                <geom name="drive_pin0" class="drive" type="capsule" size="0.0015" fromto="0.0086 0.003 -0.1165 0.0086 0.003 -0.1235"/>
                <geom name="drive_pin1" class="drive" type="capsule" size="0.0015" fromto="0.0086 -0.003 -0.1165 0.0086 -0.003 -0.1235"/>
                <geom name="drive_pin2" class="drive" type="capsule" size="0.0015" fromto="-0.0046 0.003 -0.1165 -0.0046 0.003 -0.1235"/>
                <geom name="drive_pin3" class="drive" type="capsule" size="0.0015" fromto="-0.0046 -0.003 -0.1165 -0.0046 -0.003 -0.1235"/>
                <geom name="drive_pin4" class="drive" type="capsule" size="0.0015" fromto="0.005 0.0066 -0.1165 0.005 0.0066 -0.1235"/>
                <geom name="drive_pin5" class="drive" type="capsule" size="0.0015" fromto="-0.001 0.0066 -0.1165 -0.001 0.0066 -0.1235"/>
                <geom name="drive_pin6" class="drive" type="capsule" size="0.0015" fromto="0.005 -0.0066 -0.1165 0.005 -0.0066 -0.1235"/>
                <geom name="drive_pin7" class="drive" type="capsule" size="0.0015" fromto="-0.001 -0.0066 -0.1165 -0.001 -0.0066 -0.1235"/>
                <site name="tcp" pos="0 0 -0.12" size="0.002" rgba="1 0 0 1"/>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>

    <!-- ============================== the table ============================== -->
    <!-- The table plate on the 6-axis F/T sensor, as phase 1: body frame = sensor origin
         (0.55, 0, -0.02), under the plug's axis; site axes = base axes. -->
    <body name="table" pos="0.55 0 -0.02">
      <site name="ft_site" pos="0 0 0" size="0.01" rgba="0 1 0 1"/>
      <geom name="plate" type="box" size="0.2 0.15 0.01" pos="0 0 0.01" density="2700"
            rgba="0.6 0.6 0.65 1" contype="0" conaffinity="0" group="0"/>
      <!-- the manifold around the plug's seat (plastic; visual: the plug is held by its thread) -->
      <geom name="manifold" type="box" size="0.04 0.04 0.02" pos="0 0 0.04" density="1200"
            rgba="0.9 0.6 0.2 0.6" contype="0" conaffinity="0" group="0"/>
      <!-- the plug: body frame on its axis at the top of its drive (z = 0.06 base) -->
      <body name="plug" pos="0 0 0.08">
        <joint name="thread_z" type="slide" axis="0 0 1" limited="true" range="-0.01 0.0005"
               armature="0.05" damping="0"/>
        <joint name="thread" type="hinge" axis="0 0 1" frictionloss="0.1" damping="0.05"
               armature="1e-4"/>
        <inertial pos="0 0 -0.01" mass="0.03" diaginertia="4e-6 4e-6 6e-6"/>
        <geom name="drive" class="part" type="box" size="0.005 0.005 0.003" pos="0 0 -0.003"/>
        <!-- the cap and its thread (visual) -->
        <geom type="cylinder" size="0.02 0.004" pos="0 0 -0.01" rgba="0.2 0.4 0.9 1"/>
        <geom type="cylinder" size="0.014 0.008" pos="0 0 -0.022" rgba="0.2 0.4 0.9 0.5"/>
      </body>
    </body>
  </worldbody>

  <!-- the thread (see the header): thread_z = pitch / (2 pi) * thread, pitch 4 mm -->
  <equality>
    <joint joint1="thread_z" joint2="thread" polycoef="0 0.000636620 0 0 0" solref="0.0005 1" solimp="0.99 0.999 0.001"/>
  </equality>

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

