<!-- The SCARA of every scene: its links, joints, the passive compliant wrist and the
     gripper's body. Each scene includes this file in its worldbody; the tool the gripper
     holds is the scene's own tool.xml, in the scene's directory (MuJoCo resolves an
     include against the directory of the model being loaded). The servos are
     scara_actuators.xml. Checked against the robot section of each cell configuration
     by the tests (test_cell_sim). -->
<mujoco>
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
                <include file="tool.xml"/>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
</mujoco>
