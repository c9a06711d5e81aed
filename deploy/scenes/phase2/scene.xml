<!--
  Phase 2 of the assembly cell (Merlet, "C-surface" force feedback, section 2.4): the long
  filter, held by the SCARA's gripper on its body near its front part (the paper: "our
  gripper does not enable to grasp the front part"), goes tip first into a curved passage of
  the manifold until the gripper meets the manifold's front face. Only x, y and theta move;
  z is held constant. The controllers know only a start near the entry and a rough direction.

  Frames and units: SI. World = robot base frame, as phase1/scene.xml (origin on q1, z up). The
  arm, wrist and servos are ../scara_arm.xml and ../scara_actuators.xml, as in every scene
  (so the robot section of the config is the same, tool_length = 0.12); the tool in the
  gripper is tool.xml beside this file. The TCP (site "tcp") is the grasp point: on the filter's axis,
  under the wrist axis, 0.12 m below the flange.

  Geometry (base frame, all in the plane z = 0.06 of the filter's axis):
    - filter: a cylinder of diameter 20 mm with a rounded tip (a capsule), along the tool's
      x axis from 0.03 m behind the grasp point to its extremity 0.10 m ahead of it.
    - manifold front face: the plane x = 0.55, facing -x; the passage's mouth in it spans
      y = -0.016 .. +0.0135 (29.5 mm for the 20 mm filter).
    - passage: the annulus between two arcs centred on C = (0.55, 0.20): inner wall radius
      0.1865 m, outer wall radius 0.216 m, from the mouth (angle 0: tangent to +x at the
      mouth) over 0.8 rad toward +y (a left turn). A filter whose axis lies on the nominal
      arc of radius 0.20 (y = 0 at the mouth) has 3.5 mm to the inner wall and 6.0 mm to the
      outer wall: the paper's two clearances, one on each side (assumption: the paper gives
      the two numbers, not the drawing). A straight filter fits a curved passage only as a
      chord: 0.09 m inserted leaves 4.4 mm of the 9.5 mm; so an insertion must turn the
      filter as it goes (about half the arc angle it covers), rotating about C: theta about
      linear in time, the grasp point on an arc of circle. No fixed compliance frame.
    - the gripper's jaws (collide, 16 mm along the filter, 36 mm across) meet the front face
      when the filter is inserted: the end of the task ("the insertion is performed until
      the gripper hits the manifold").
  Walls are chains of boxes (16 segments of 0.05 rad per wall; faces within 0.02 mm of the
  arcs) and flat plates; the filter is a capsule: all primitive collisions.
  The arc segments were generated once by a script; edit the numbers here, keep the comments.
-->
<mujoco model="cell_phase2">
  <compiler angle="radian" inertiafromgeom="auto"/>

  <!-- phase1/scene.xml's integration settings (same arm, same servos, same 4 steps per 1 ms tick);
       the filter's contacts are softer than the plug's (below), so this step is ample. -->
  <option timestep="0.00025" gravity="0 0 -9.81" integrator="Euler" cone="pyramidal"
          iterations="100" tolerance="1e-10"/>

  <size njmax="500" nconmax="100"/>

  <visual>
    <global offwidth="1280" offheight="960"/>
  </visual>

  <default>
    <!-- arm, wrist and gripper body: visual only (as phase1/scene.xml) -->
    <geom contype="0" conaffinity="0" group="1" rgba="0.75 0.75 0.8 1"/>
    <default class="filter">
      <!-- the filter and the gripper's jaws: moulded plastic, density 1200 kg/m^3 (assumption,
           as the plug of phase 1; the filter is solid here, 0.05 kg: its weight is carried
           by the Z axis and is nil in the planar task). friction 0.25: plastic on plastic,
           dry (as phase 1; handbook 0.2..0.35). Contact time constant 0.002 s = 8 steps,
           critically damped (assumption: a stiff moulded part; at 5..60 N the penetration
           stays below 0.05 mm, negligible against the 3.5 mm clearance). -->
      <geom contype="1" conaffinity="2" group="0" density="1200" friction="0.25 0.005 0.0001"
            condim="3" solref="0.002 1" solimp="0.95 0.99 0.0005" rgba="0.2 0.4 0.9 1"/>
    </default>
    <default class="part">
      <!-- the manifold (moulded plastic, as the filter): same contact model -->
      <geom contype="2" conaffinity="1" group="0" friction="0.25 0.005 0.0001" condim="3"
            solref="0.002 1" solimp="0.95 0.99 0.0005" density="1200" rgba="0.9 0.6 0.2 0.6"/>
    </default>
  </default>

  <worldbody>
    <light pos="0.5 0 1.5" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="2 2 0.05" pos="0 0 -0.75" rgba="0.3 0.3 0.3 1"/>
    <geom name="pedestal" type="cylinder" size="0.1 0.65" pos="0 0 -0.1"/>

    <include file="../scara_arm.xml"/>

    <!-- ============================== the table ============================== -->
    <!-- The table plate on the 6-axis F/T sensor, as phase 1: the body frame is the sensor
         origin (0.60, 0.05, -0.02), under the plate's centre, near the manifold; site axes =
         base axes (CellSim applies the sensor's hidden yaw). The config's c-surface and
         hybrid strategies are told this origin (sensor_x/y/z) to take torques about the
         grasp point. -->
    <body name="table" pos="0.60 0.05 -0.02">
      <site name="ft_site" pos="0 0 0" size="0.01" rgba="0 1 0 1"/>
      <!-- aluminium plate 400 x 300 x 20 mm, as phase 1 (visual: the filter stays 40 mm above) -->
      <geom name="plate" type="box" size="0.2 0.15 0.01" pos="0 0 0.01" density="2700"
            rgba="0.6 0.6 0.65 1" contype="0" conaffinity="0" group="0"/>
      <!-- the manifold's base, under the passage (plastic; visual: below the filter) -->
      <geom name="manifold_base" type="box" size="0.09 0.12 0.005" pos="0.02 0.0 0.025"
            density="1200" rgba="0.9 0.6 0.2 1" contype="0" conaffinity="0" group="0"/>
      <!-- the manifold's front face (x = 0.55 base), 5 mm plates either side of the mouth,
           60 mm high around the filter's plane; mouth y = -0.016 .. +0.0135 (base) -->
      <geom name="front_outer" class="part" type="box" size="0.0025 0.037 0.03"
            pos="-0.0475 -0.103 0.08"/>
      <geom name="front_inner" class="part" type="box" size="0.0025 0.04325 0.03"
            pos="-0.0475 0.00675 0.08"/>
      <!-- outer wall of the passage: its face on the arc of radius 0.216 m about C -->
      <geom name="outer0" class="part" type="box" size="0.00583 0.0025 0.03" pos="-0.04454 -0.06843 0.080" euler="0 0 0.02500"/>
      <geom name="outer1" class="part" type="box" size="0.00583 0.0025 0.03" pos="-0.03363 -0.06789 0.080" euler="0 0 0.07500"/>
      <geom name="outer2" class="part" type="box" size="0.00583 0.0025 0.03" pos="-0.02276 -0.06680 0.080" euler="0 0 0.12500"/>
      <geom name="outer3" class="part" type="box" size="0.00583 0.0025 0.03" pos="-0.01196 -0.06516 0.080" euler="0 0 0.17500"/>
      <geom name="outer4" class="part" type="box" size="0.00583 0.0025 0.03" pos="-0.00125 -0.06299 0.080" euler="0 0 0.22500"/>
      <geom name="outer5" class="part" type="box" size="0.00583 0.0025 0.03" pos="0.00933 -0.06029 0.080" euler="0 0 0.27500"/>
      <geom name="outer6" class="part" type="box" size="0.00583 0.0025 0.03" pos="0.01977 -0.05706 0.080" euler="0 0 0.32500"/>
      <geom name="outer7" class="part" type="box" size="0.00583 0.0025 0.03" pos="0.03003 -0.05332 0.080" euler="0 0 0.37500"/>
      <geom name="outer8" class="part" type="box" size="0.00583 0.0025 0.03" pos="0.04009 -0.04906 0.080" euler="0 0 0.42500"/>
      <geom name="outer9" class="part" type="box" size="0.00583 0.0025 0.03" pos="0.04993 -0.04431 0.080" euler="0 0 0.47500"/>
      <geom name="outer10" class="part" type="box" size="0.00583 0.0025 0.03" pos="0.05952 -0.03907 0.080" euler="0 0 0.52500"/>
      <geom name="outer11" class="part" type="box" size="0.00583 0.0025 0.03" pos="0.06883 -0.03336 0.080" euler="0 0 0.57500"/>
      <geom name="outer12" class="part" type="box" size="0.00583 0.0025 0.03" pos="0.07784 -0.02720 0.080" euler="0 0 0.62500"/>
      <geom name="outer13" class="part" type="box" size="0.00583 0.0025 0.03" pos="0.08654 -0.02058 0.080" euler="0 0 0.67500"/>
      <geom name="outer14" class="part" type="box" size="0.00583 0.0025 0.03" pos="0.09490 -0.01355 0.080" euler="0 0 0.72500"/>
      <geom name="outer15" class="part" type="box" size="0.00583 0.0025 0.03" pos="0.10289 -0.00610 0.080" euler="0 0 0.77500"/>
      <!-- inner wall of the passage: its face on the arc of radius 0.1865 m about C -->
      <geom name="inner0" class="part" type="box" size="0.00504 0.0025 0.03" pos="-0.04540 -0.03394 0.080" euler="0 0 0.02500"/>
      <geom name="inner1" class="part" type="box" size="0.00504 0.0025 0.03" pos="-0.03621 -0.03348 0.080" euler="0 0 0.07500"/>
      <geom name="inner2" class="part" type="box" size="0.00504 0.0025 0.03" pos="-0.02706 -0.03256 0.080" euler="0 0 0.12500"/>
      <geom name="inner3" class="part" type="box" size="0.00504 0.0025 0.03" pos="-0.01796 -0.03119 0.080" euler="0 0 0.17500"/>
      <geom name="inner4" class="part" type="box" size="0.00504 0.0025 0.03" pos="-0.00895 -0.02936 0.080" euler="0 0 0.22500"/>
      <geom name="inner5" class="part" type="box" size="0.00504 0.0025 0.03" pos="-0.00004 -0.02709 0.080" euler="0 0 0.27500"/>
      <geom name="inner6" class="part" type="box" size="0.00504 0.0025 0.03" pos="0.00875 -0.02437 0.080" euler="0 0 0.32500"/>
      <geom name="inner7" class="part" type="box" size="0.00504 0.0025 0.03" pos="0.01739 -0.02121 0.080" euler="0 0 0.37500"/>
      <geom name="inner8" class="part" type="box" size="0.00504 0.0025 0.03" pos="0.02587 -0.01763 0.080" euler="0 0 0.42500"/>
      <geom name="inner9" class="part" type="box" size="0.00504 0.0025 0.03" pos="0.03415 -0.01363 0.080" euler="0 0 0.47500"/>
      <geom name="inner10" class="part" type="box" size="0.00504 0.0025 0.03" pos="0.04222 -0.00922 0.080" euler="0 0 0.52500"/>
      <geom name="inner11" class="part" type="box" size="0.00504 0.0025 0.03" pos="0.05007 -0.00441 0.080" euler="0 0 0.57500"/>
      <geom name="inner12" class="part" type="box" size="0.00504 0.0025 0.03" pos="0.05766 0.00078 0.080" euler="0 0 0.62500"/>
      <geom name="inner13" class="part" type="box" size="0.00504 0.0025 0.03" pos="0.06498 0.00635 0.080" euler="0 0 0.67500"/>
      <geom name="inner14" class="part" type="box" size="0.00504 0.0025 0.03" pos="0.07202 0.01228 0.080" euler="0 0 0.72500"/>
      <geom name="inner15" class="part" type="box" size="0.00504 0.0025 0.03" pos="0.07875 0.01855 0.080" euler="0 0 0.77500"/>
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

