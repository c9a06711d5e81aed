<!--
  Phase 3 of the assembly cell (Merlet, "C-surface" force feedback, section 2.5): the pump
  motor, grasped with the gripper's centre on the axis of the motor's cylinder, is inserted
  vertically into the manifold: first its key (tab) into a prismatic slide, then, 12 mm
  later, its cylinder (spigot) into a cylindrical seat with an O-ring; two insertions, not
  synchronous. The controller is Phase 1's active compliance (all three axes force
  controlled). phase3_dust/scene.xml is this scene with plastic dust in the slide (the paper's one failure):
  it includes this file and lines the slot's two faces (slot_inner_lining.xml,
  slot_outer_lining.xml, empty here).

  Frames and units: SI. World = robot base frame, as phase1/scene.xml. The arm, wrist and servos
  are ../scara_arm.xml and ../scara_actuators.xml, as in every scene (tool_length = 0.12);
  the tool in the gripper is tool.xml beside this file. The
  TCP (site "tcp") is the bottom of the motor's spigot, on the motor's (and the gripper's) axis.

  Geometry (base frame): the seat's axis is the vertical line x = 0.55, y = 0 (the insertion
  axis); the seat's floor at z = 0.04: the motor is assembled when the TCP is there.
    - motor (motor-local, origin = TCP): spigot = a turned cylinder of radius 12 mm (the
      cylinder of a small drain-pump motor, assumption: 24 mm), flat-ended with its edge
      broken by a 2 mm round (the lead-in), 25 mm to the housing; built as 12 vertical
      capsules of radius 2 mm on a 10 mm circle, one facing each flat of the bore (MuJoCo
      2.2 collides cylinders by the general convex routine, one point a pair; capsule-box is
      exact): its envelope toward each flat is the 12 mm cylinder. The flat end matters: a
      tilted cylinder jams in the bore once its tilt times its depth in the bore takes up the
      clearance, while a hemispherical end would enter at any tilt. Housing 50 mm across, 45 mm high (visual); key: a tab 4 mm thick
      (along x) and 12 mm wide (along y) at x = +35 mm from the axis, 30 mm tall, reaching
      12 mm below the spigot's end (two vertical capsules of radius 2 mm at y = +-4 mm: their
      rounded ends are the tab's lead-in).
    - seat: a bore of 12.05 mm radius across flats (0.05 mm radial clearance, 0.1 mm on the
      diameter: a loose locating fit of a moulded seat on a turned spigot; ISO H7/g6 at 24 mm
      would be 0.007..0.041 mm on the diameter), 15 mm deep (z = 0.040 .. 0.055) with a 3 mm 45 deg
      chamfer (to 0.058), 12 boxes (plus 12 chamfer boxes) around the axis. Three O-ring
      pads near the bottom (below).
    - slide: a slot between two walls with faces at x = 0.5825 and 0.5875 (4 mm tab, 0.5 mm
      clearance per side, assumption), open along y (24 mm wide walls), from z = 0.020 to
      0.058 with 2 mm 45 deg chamfers on top (to 0.060): the tab enters it at TCP z = 0.072,
      the spigot meets the seat's chamfer at 0.058. The slot constrains x; the bore constrains x and y.
  Compliances (the paper's failure needs each; none exists only for it):
    - grasp pivot: the parallel gripper's two fingers close along y on the motor housing, so
      the grasp can turn about the line of the two pads (y): a hinge "grasp_pivot" at the
      fingers (70 mm above the TCP) with the pads' torsional
      stiffness 30 N m/rad (computed: two rubber pads 20 x 20 x 3 mm twisted about their
      normal, G J / t each with G = 1.7 MPa, J = a^4/6; pads and grip are assumptions) and
      damping 0.1 N m s/rad (~0.35 of critical for the motor's 7e-4 kg m^2 about the pivot).
    - the slide is a moulded bracket: the block carrying both walls turns about a hinge along
      y at its outer root (x = 0.595, z = 0.020) with stiffness 20 N m/rad (computed: E I / L of a
      5 mm x 24 mm PP section, E = 1.5 GPa, over a 20 mm root; the bracket is an assumption); its outer wall is a 5 mm x 24 mm x 38 mm PP cantilever
      that flexes along x: 3 E I / L^3 = 40000 N/m (E = 1.5 GPa, computed; a slide joint).
    - O-ring (the "large vertical force at the end"): three pads at 120 deg, 14 mm above the
      floor, on radial slides: each a sphere protruding 0.6 mm into the bore, 15000 N/m
      (assumption: a 2 mm cord at ~15 % squeeze), friction 0.6 (rubber on the motor's metal
      spigot, dry, assumption): on the spigot's cylinder 3 x 9 N x 0.6 ~ 16 N of push.
  Gravity acts on everything; the motor is 0.45 kg (assumption: small drain-pump motor).
-->
<mujoco model="cell_phase3">
  <compiler angle="radian" inertiafromgeom="auto"/>

  <!-- phase1/scene.xml's integration settings (same arm, same servos, 4 steps per 1 ms tick) -->
  <option timestep="0.00025" gravity="0 0 -9.81" integrator="Euler" cone="pyramidal"
          iterations="100" tolerance="1e-10"/>

  <size njmax="1000" nconmax="200"/>

  <visual>
    <global offwidth="1280" offheight="960"/>
  </visual>

  <default>
    <!-- arm, wrist and gripper: visual only -->
    <geom contype="0" conaffinity="0" group="1" rgba="0.75 0.75 0.8 1"/>
    <default class="motor">
      <!-- the motor's spigot and key: steel spigot, plastic key; friction 0.25 (plastic on
           plastic or steel, dry, as phase 1); contact time constant 0.0005 s = 2 steps,
           critically damped (as phase 1's plug: a locating fit, penetration must stay
           far below the seat's 0.05 mm radial clearance) -->
      <geom contype="1" conaffinity="2" group="0" density="1200" friction="0.25 0.005 0.0001"
            condim="3" solref="0.0005 1" solimp="0.95 0.99 0.0005" rgba="0.2 0.4 0.9 1"/>
    </default>
    <default class="part">
      <!-- the manifold (moulded plastic): same contact model -->
      <geom contype="2" conaffinity="1" group="0" friction="0.25 0.005 0.0001" condim="3"
            solref="0.0005 1" solimp="0.95 0.99 0.0005" rgba="0.9 0.6 0.2 1"/>
      <default class="oring">
        <!-- rubber on steel, dry (assumption: 0.6) -->
        <geom friction="0.6 0.005 0.0001" rgba="0.1 0.1 0.1 1"/>
      </default>
      <default class="dust">
        <!-- dusty plastic on plastic (assumption: 0.8) -->
        <geom friction="0.8 0.005 0.0001" rgba="0.8 0.8 0.7 1"/>
      </default>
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
         (0.55, 0, -0.02), under the seat's axis; site axes = base axes. -->
    <body name="table" pos="0.55 0 -0.02">
      <site name="ft_site" pos="0 0 0" size="0.01" rgba="0 1 0 1"/>
      <!-- aluminium plate 400 x 300 x 20 mm (visual: the motor never reaches it) -->
      <geom name="plate" type="box" size="0.2 0.15 0.01" pos="0 0 0.01" density="2700"
            rgba="0.6 0.6 0.65 1" contype="0" conaffinity="0" group="0"/>
      <!-- the manifold's body under the seat (plastic): its top is the seat's floor, z = 0.04 -->
      <geom name="seat_floor" class="part" type="box" size="0.03 0.03 0.020" pos="0 0 0.04" density="1200"/>
      <!-- the seat: a bore of 24.1 mm across flats (faces 12.05 mm from the axis), 15 mm deep, 3 mm chamfer -->
      <geom name="bore0" class="part" type="box" size="0.0015 0.00372879 0.0075" pos="0.01355 0 0.0675" euler="0 0 0"/>
      <geom name="borec0" class="part" type="box" size="0.001 0.00672879 0.00212132" pos="0.0142571 0 0.0757929" xyaxes="0.707107 0 -0.707107 -0 1 0"/>
      <geom name="bore1" class="part" type="box" size="0.0015 0.00372879 0.0075" pos="0.0117346 0.006775 0.0675" euler="0 0 0.523599"/>
      <geom name="borec1" class="part" type="box" size="0.001 0.00672879 0.00212132" pos="0.012347 0.00712855 0.0757929" xyaxes="0.612372 0.353553 -0.707107 -0.5 0.866025 0"/>
      <geom name="bore2" class="part" type="box" size="0.0015 0.00372879 0.0075" pos="0.006775 0.0117346 0.0675" euler="0 0 1.0472"/>
      <geom name="borec2" class="part" type="box" size="0.001 0.00672879 0.00212132" pos="0.00712855 0.012347 0.0757929" xyaxes="0.353553 0.612372 -0.707107 -0.866025 0.5 0"/>
      <geom name="bore3" class="part" type="box" size="0.0015 0.00372879 0.0075" pos="8.29698e-19 0.01355 0.0675" euler="0 0 1.5708"/>
      <geom name="borec3" class="part" type="box" size="0.001 0.00672879 0.00212132" pos="8.72996e-19 0.0142571 0.0757929" xyaxes="4.32978e-17 0.707107 -0.707107 -1 6.12323e-17 0"/>
      <geom name="bore4" class="part" type="box" size="0.0015 0.00372879 0.0075" pos="-0.006775 0.0117346 0.0675" euler="0 0 2.0944"/>
      <geom name="borec4" class="part" type="box" size="0.001 0.00672879 0.00212132" pos="-0.00712855 0.012347 0.0757929" xyaxes="-0.353553 0.612372 -0.707107 -0.866025 -0.5 0"/>
      <geom name="bore5" class="part" type="box" size="0.0015 0.00372879 0.0075" pos="-0.0117346 0.006775 0.0675" euler="0 0 2.61799"/>
      <geom name="borec5" class="part" type="box" size="0.001 0.00672879 0.00212132" pos="-0.012347 0.00712855 0.0757929" xyaxes="-0.612372 0.353553 -0.707107 -0.5 -0.866025 0"/>
      <geom name="bore6" class="part" type="box" size="0.0015 0.00372879 0.0075" pos="-0.01355 1.6594e-18 0.0675" euler="0 0 3.14159"/>
      <geom name="borec6" class="part" type="box" size="0.001 0.00672879 0.00212132" pos="-0.0142571 1.74599e-18 0.0757929" xyaxes="-0.707107 8.65956e-17 -0.707107 -1.22465e-16 -1 0"/>
      <geom name="bore7" class="part" type="box" size="0.0015 0.00372879 0.0075" pos="-0.0117346 -0.006775 0.0675" euler="0 0 3.66519"/>
      <geom name="borec7" class="part" type="box" size="0.001 0.00672879 0.00212132" pos="-0.012347 -0.00712855 0.0757929" xyaxes="-0.612372 -0.353553 -0.707107 0.5 -0.866025 0"/>
      <geom name="bore8" class="part" type="box" size="0.0015 0.00372879 0.0075" pos="-0.006775 -0.0117346 0.0675" euler="0 0 4.18879"/>
      <geom name="borec8" class="part" type="box" size="0.001 0.00672879 0.00212132" pos="-0.00712855 -0.012347 0.0757929" xyaxes="-0.353553 -0.612372 -0.707107 0.866025 -0.5 0"/>
      <geom name="bore9" class="part" type="box" size="0.0015 0.00372879 0.0075" pos="-2.48909e-18 -0.01355 0.0675" euler="0 0 4.71239"/>
      <geom name="borec9" class="part" type="box" size="0.001 0.00672879 0.00212132" pos="-2.61899e-18 -0.0142571 0.0757929" xyaxes="-1.29893e-16 -0.707107 -0.707107 1 -1.83697e-16 0"/>
      <geom name="bore10" class="part" type="box" size="0.0015 0.00372879 0.0075" pos="0.006775 -0.0117346 0.0675" euler="0 0 5.23599"/>
      <geom name="borec10" class="part" type="box" size="0.001 0.00672879 0.00212132" pos="0.00712855 -0.012347 0.0757929" xyaxes="0.353553 -0.612372 -0.707107 0.866025 0.5 0"/>
      <geom name="bore11" class="part" type="box" size="0.0015 0.00372879 0.0075" pos="0.0117346 -0.006775 0.0675" euler="0 0 5.75959"/>
      <geom name="borec11" class="part" type="box" size="0.001 0.00672879 0.00212132" pos="0.012347 -0.00712855 0.0757929" xyaxes="0.612372 -0.353553 -0.707107 0.5 0.866025 0"/>
      <!-- the O-ring pads (see the header) -->
      <body name="oring0" pos="7.92959e-19 0.01295 0.074">
        <inertial pos="0 0 0" mass="0.005" diaginertia="1e-8 1e-8 1e-8"/>
        <joint name="oring0" type="slide" axis="6.12323e-17 1 0" limited="true" range="-0.00005 0.0012"
               stiffness="15000" damping="2" solreflimit="0.0005 1"/>
        <geom class="oring" type="sphere" size="0.0015"/>
      </body>
      <body name="oring1" pos="-0.011215 -0.006475 0.074">
        <inertial pos="0 0 0" mass="0.005" diaginertia="1e-8 1e-8 1e-8"/>
        <joint name="oring1" type="slide" axis="-0.866025 -0.5 0" limited="true" range="-0.00005 0.0012"
               stiffness="15000" damping="2" solreflimit="0.0005 1"/>
        <geom class="oring" type="sphere" size="0.0015"/>
      </body>
      <body name="oring2" pos="0.011215 -0.006475 0.074">
        <inertial pos="0 0 0" mass="0.005" diaginertia="1e-8 1e-8 1e-8"/>
        <joint name="oring2" type="slide" axis="0.866025 -0.5 0" limited="true" range="-0.00005 0.0012"
               stiffness="15000" damping="2" solreflimit="0.0005 1"/>
        <geom class="oring" type="sphere" size="0.0015"/>
      </body>
      <!-- the slide: a bracket turning about its outer root (hinge along y), see the header -->
      <body name="slide" pos="0.045 0 0.040">
        <inertial pos="-0.007 0 0.02" mass="0.02" diaginertia="5e-6 5e-6 5e-6"/>
        <joint name="slide_flex" type="hinge" axis="0 1 0" stiffness="20" damping="0.05"
               limited="true" range="-0.2 0.2"/>
        <!-- inner wall, face at x = 0.5825 (base): 5 mm thick, 24 mm wide, z = 0.020 .. 0.058 -->
        <geom name="slot_inner" class="part" type="box" size="0.0025 0.012 0.019" pos="-0.015 0 0.019"/>
        <geom name="slot_inner_chamfer" class="part" type="box" size="0.001 0.012 0.001414"
              pos="-0.014207 0 0.038293" xyaxes="-0.7071 0 -0.7071 0 1 0"/>
        <!-- what lines the slot's inner face: nothing here, dust in phase3_dust/ (MuJoCo reads
             an include against the directory of the model loaded, so each scene brings its own) -->
        <include file="slot_inner_lining.xml"/>
        <!-- outer wall, face at x = 0.5875: a cantilever flexing along x (40000 N/m) -->
        <body name="slot_outer" pos="-0.005 0 0.019">
          <inertial pos="0 0 0" mass="0.01" diaginertia="2e-6 2e-6 2e-6"/>
          <joint name="slot_outer" type="slide" axis="1 0 0" stiffness="40000" damping="5"
                 limited="true" range="-0.00005 0.002" solreflimit="0.0005 1"/>
          <geom name="slot_outer" class="part" type="box" size="0.0025 0.012 0.019" pos="0 0 0"/>
          <geom name="slot_outer_chamfer" class="part" type="box" size="0.001 0.012 0.001414"
                pos="-0.000793 0 0.019293" xyaxes="0.7071 0 -0.7071 0 1 0"/>
          <include file="slot_outer_lining.xml"/>
        </body>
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

