<!--
  Phase 4 of the assembly cell (Merlet, "C-surface" force feedback, section 2.6): the plug is
  screwed into the manifold, the insertion axis vertical. The gripper holds the plug's
  square drive (its moulded handle) "as in Phase 1" but not on the plug's axis: the plug's
  axis is 2 mm from the gripper's z axis (the paper: "a small distance", no value;
  assumption), so turning the gripper about its own axis moves the grasp on a circle about
  the plug's axis, which the thread holds still: the lateral forces follow a sine of the
  rotation angle unless x, y follow.

  Frames and units: SI. World = robot base frame, as phase1/scene.xml. The arm, wrist and servos
  are ../scara_arm.xml and ../scara_actuators.xml, as in every scene (tool_length = 0.12);
  the tool in the gripper is tool.xml beside this file. The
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

  <!-- phase1/scene.xml's integration settings (same arm, same servos, 4 steps per 1 ms tick) -->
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

    <include file="../scara_arm.xml"/>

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

  <include file="../scara_actuators.xml"/>

  <sensor>
    <!-- the table's 6-axis sensor: force and torque of the world on the table subtree at
         ft_site (MuJoCo: includes the subtree's weight, the bias a real sensor shows) -->
    <force name="ft_force" site="ft_site"/>
    <torque name="ft_torque" site="ft_site"/>
  </sensor>
</mujoco>

