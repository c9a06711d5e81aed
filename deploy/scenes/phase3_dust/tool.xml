<mujoco>
                <!-- the fingers (visual) close along y on the motor's housing, 70 mm above the TCP -->
                <geom type="box" size="0.01 0.004 0.012" pos="0 0.029 -0.06"/>
                <geom type="box" size="0.01 0.004 0.012" pos="0 -0.029 -0.06"/>
                <!-- the grasp pivot (see the header): about y, at the fingers -->
                <body name="motor_grasp" pos="0 0 -0.05">
                  <joint name="grasp_pivot" type="hinge" axis="0 1 0" stiffness="30" damping="0.1"
                         limited="true" range="-0.2 0.2"/>
                  <!-- the motor; body frame = the spigot's end on its axis = TCP. 0.45 kg,
                       centre of mass 40 mm above the TCP in the housing (assumption) -->
                  <body name="motor" pos="0 0 -0.07">
                    <inertial pos="0 0 0.04" mass="0.45" diaginertia="3e-4 3e-4 1.5e-4"/>
                    <site name="tcp" pos="0 0 0" size="0.002" rgba="1 0 0 1"/>
                    <geom name="spigot0" class="motor" type="capsule" size="0.002" fromto="0.01 0 0.002 0.01 0 0.025"/>
                    <geom name="spigot1" class="motor" type="capsule" size="0.002" fromto="0.00866025 0.005 0.002 0.00866025 0.005 0.025"/>
                    <geom name="spigot2" class="motor" type="capsule" size="0.002" fromto="0.005 0.00866025 0.002 0.005 0.00866025 0.025"/>
                    <geom name="spigot3" class="motor" type="capsule" size="0.002" fromto="0 0.01 0.002 0 0.01 0.025"/>
                    <geom name="spigot4" class="motor" type="capsule" size="0.002" fromto="-0.005 0.00866025 0.002 -0.005 0.00866025 0.025"/>
                    <geom name="spigot5" class="motor" type="capsule" size="0.002" fromto="-0.00866025 0.005 0.002 -0.00866025 0.005 0.025"/>
                    <geom name="spigot6" class="motor" type="capsule" size="0.002" fromto="-0.01 0 0.002 -0.01 0 0.025"/>
                    <geom name="spigot7" class="motor" type="capsule" size="0.002" fromto="-0.00866025 -0.005 0.002 -0.00866025 -0.005 0.025"/>
                    <geom name="spigot8" class="motor" type="capsule" size="0.002" fromto="-0.005 -0.00866025 0.002 -0.005 -0.00866025 0.025"/>
                    <geom name="spigot9" class="motor" type="capsule" size="0.002" fromto="0 -0.01 0.002 0 -0.01 0.025"/>
                    <geom name="spigot10" class="motor" type="capsule" size="0.002" fromto="0.005 -0.00866025 0.002 0.005 -0.00866025 0.025"/>
                    <geom name="spigot11" class="motor" type="capsule" size="0.002" fromto="0.00866025 -0.005 0.002 0.00866025 -0.005 0.025"/>
                    <geom name="housing" type="cylinder" size="0.025 0.0225" pos="0 0 0.0475" rgba="0.3 0.3 0.35 1"/>
                    <geom name="tab_a" class="motor" type="capsule" size="0.002" fromto="0.035 0.004 -0.010 0.035 0.004 0.02"/>
                    <geom name="tab_b" class="motor" type="capsule" size="0.002" fromto="0.035 -0.004 -0.010 0.035 -0.004 0.02"/>
                    <geom name="tab_root" type="box" size="0.006 0.006 0.004" pos="0.030 0 0.024" rgba="0.2 0.4 0.9 1"/>
                  </body>
                </body>
</mujoco>
