<!--
  Phase 1 of the assembly cell (Merlet, "C-surface" force feedback, section 2.3): the plug,
  held by the SCARA's gripper behind a passive compliant wrist, is pushed onto the filter's
  two elastic pins (zero clearance: it snaps in by deflecting the pins) until it rests on the
  filter's front part.

  Frames and units: SI. World = robot base frame: origin on the shoulder axis (q1), z up,
  x along the arm at q1 = 0. The table top is at z = 0; the parts sit at z = 0 .. 0.06.
  The pins' axis (the insertion axis) is the vertical line x = 0.55, y = 0; the seat (top of
  the front part) is at z = 0.04; the plug is seated when its bottom face (the TCP) is there.
  Arm kinematics match cell::ScaraKinematics: l1 = 0.45, l2 = 0.35, qpos(q3) = height of the
  flange above the base origin, TCP = plug bottom centre, tool_length = 0.12 below the flange.

  Collisions: only the plug (class "plug") and the table's parts (class "part") collide; the
  arm, wrist and gripper geoms are visual (their inertia is given explicitly).
  The plug's ring of 12 segments (30 deg apart) was generated once by a script; edit the
  numbers here and keep the comments.
-->
<mujoco model="cell_phase1">
  <compiler angle="radian" inertiafromgeom="auto"/>

  <!-- timestep 0.00025 s: the stiffest oscillators are the pins (sqrt(k / m) = 2200 rad/s,
       0.56 rad per step) and the contacts (timeconst = 2 timestep); one 1 ms tick = 4 steps.
       Euler is implicit in joint damping; pyramidal cones, default solver (assumption:
       MuJoCo defaults are adequate for a handful of contacts). -->
  <option timestep="0.00025" gravity="0 0 -9.81" integrator="Euler" cone="pyramidal"
          iterations="100" tolerance="1e-10"/>

  <!-- room for the plug's 36 boxes against the pins and the front part -->
  <size njmax="1000" nconmax="200"/>

  <visual>
    <global offwidth="1280" offheight="960"/>
  </visual>

  <default>
    <!-- arm, wrist and gripper: visual only -->
    <geom contype="0" conaffinity="0" group="1" rgba="0.75 0.75 0.8 1"/>
    <default class="plug">
      <!-- plug: moulded plastic, density 1200 kg/m^3 (assumption: PA/POM-class polymer).
           friction 0.25: plastic on plastic, dry (handbook range 0.2..0.35; assumption).
           solref timeconst = 2 timestep (the stiffest MuJoCo allows at this step, for the
           zero-clearance fit: penetration must stay well under the 0.6 mm pin interference;
           measured ~0.001 mm at 76 N), critically damped; solimp 0.95..0.99 over 0.5 mm. -->
      <geom contype="1" conaffinity="2" group="0" density="1200" friction="0.25 0.005 0.0001"
            condim="3" solref="0.0005 1" solimp="0.95 0.99 0.0005" rgba="0.2 0.4 0.9 1"/>
      <!-- the plug's rounded bottom rim (capsules): the only plug geoms that touch the flat
           faces (conaffinity bit 4). MuJoCo 2.2.2's box-box test gives spurious deep contacts
           between the plug's small boxes and large flat boxes, so those pairs are masked. -->
      <default class="plug_foot">
        <geom conaffinity="6"/>
      </default>
    </default>
    <default class="seat">
      <!-- flat faces (table plate, the filter's front part) meet the plug's flat bottom in
           dozens of box-box contacts at once; MuJoCo's impedance is per contact, so these
           faces take precedence (priority) with a softer time constant 0.004 1 s
           (critically damped): the penetration under 100 N stays below 0.01 mm and the
           Z axis (13 kg with its armature) does not chatter on the seat. -->
      <geom contype="4" conaffinity="0" group="0" priority="1" friction="0.25 0.005 0.0001"
            condim="3" solref="0.004 1" solimp="0.95 0.99 0.0005" rgba="0.9 0.6 0.2 1"/>
    </default>
    <default class="part">
      <!-- the table's parts: same contact model as the plug (MuJoCo mixes per pair) -->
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
    <!-- The table plate is mounted on the 6-axis F/T sensor; the body frame is the sensor
         origin (the sensor's tool face), under the plate's centre, below the pins' axis.
         Site axes = base axes: CellSim applies the sensor's hidden yaw itself. -->
    <body name="table" pos="0.55 0 -0.02">
      <site name="ft_site" pos="0 0 0" size="0.01" rgba="0 1 0 1"/>
      <!-- aluminium plate 400 x 300 x 20 mm, 2700 kg/m^3 (6.5 kg: a realistic sensor bias) -->
      <geom name="plate" class="seat" type="box" size="0.2 0.15 0.01" pos="0 0 0.01"
            density="2700" rgba="0.6 0.6 0.65 1"/>
      <!-- fixture block holding the filter, aluminium 60 x 60 x 25 mm -->
      <geom name="fixture" class="seat" type="box" size="0.03 0.03 0.0125" pos="0 0 0.0325"
            density="2700" rgba="0.5 0.5 0.55 1"/>
      <!-- the filter's body and its front part (plastic, 1200 kg/m^3): the front part is a
           50 x 50 x 10 mm block whose top face (z = 0.04) stops the plug -->
      <geom name="filter_body" class="seat" type="cylinder" size="0.02 0.0025"
            pos="0 0 0.0475" density="1200"/>
      <geom name="front_part" class="seat" type="box" size="0.025 0.025 0.005"
            pos="0 0 0.055" density="1200"/>
      <!-- the two elastic pins (a split snap-fit, two plastic prongs): each is a slide along
           x toward the other, with a spring for its bending stiffness.
           stiffness 100000 N/m (assumption, set so that the snap-in needs ~80 N vertical
           force, the paper 2.3.1); damping 8 N s/m (assumption: polymer, lightly
           damped); mass 0.02 kg (a lumped effective mass of the prong and its root; more
           than the prong's few grams so that contact and pin stay resolvable at this
           timestep; its effect on quasi-static forces is nil).
           travel: inward 0.0012 m (the prongs' heads then nearly touch: 3 mm gap between
           the heads' inner faces), outward 0.0003 m (the prong's root against the filter's
           body). Shaft radius 0.001 m at 0.0035 m from the axis (9 mm across the
           shafts, 0.5 mm clearance in the hole); head (barb) a sphere of radius 0.0021 m
           on top (11.2 mm across: 0.6 mm interference per pin), centre at z = 0.051. -->
      <body name="pin_a" pos="-0.0035 0 0.056">
        <inertial pos="0 0 0.006" mass="0.02" diaginertia="1e-7 1e-7 1e-8"/>
        <joint name="pin_a" type="slide" axis="1 0 0" limited="true" range="-0.0003 0.0012"
               stiffness="100000" damping="8" solreflimit="0.0005 1"/>
        <geom class="part" type="capsule" fromto="0 0 0 0 0 0.015" size="0.001"/>
        <geom class="part" type="sphere" pos="0 0 0.015" size="0.0021"/>
      </body>
      <body name="pin_b" pos="0.0035 0 0.056">
        <inertial pos="0 0 0.006" mass="0.02" diaginertia="1e-7 1e-7 1e-8"/>
        <joint name="pin_b" type="slide" axis="-1 0 0" limited="true" range="-0.0003 0.0012"
               stiffness="100000" damping="8" solreflimit="0.0005 1"/>
        <geom class="part" type="capsule" fromto="0 0 0 0 0 0.015" size="0.001"/>
        <geom class="part" type="sphere" pos="0 0 0.015" size="0.0021"/>
      </body>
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
