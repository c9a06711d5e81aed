<mujoco>
                <!-- the jaws of the parallel gripper, closed on the filter's body: they
                     collide (they are what meets the manifold's front face at the end).
                     16 mm along the filter, 36 mm across it (20 mm filter + two 8 mm
                     fingers), 24 mm high (assumption: the gripper class of phase 1). -->
                <geom name="jaws" class="filter" type="box" size="0.008 0.018 0.012" pos="0 0 -0.12"/>
                <!-- the filter, rigid in the jaws; body frame = the grasp point on its axis
                     = TCP; its axis is the body's x axis (the tool's x: axis_angle = 0) -->
                <body name="filter" pos="0 0 -0.12">
                  <site name="tcp" pos="0 0 0" size="0.002" rgba="1 0 0 1"/>
                  <!-- body: diameter 20 mm, from 0.03 m behind the grasp to 0.09 m ahead,
                       rounded tip (its extremity 0.10 m ahead of the grasp). Assumption:
                       the paper's filter is "long" with no dimension given; 0.13 m overall
                       is of a washing machine's drain-pump filter. -->
                  <geom name="filter_body" class="filter" type="capsule" size="0.01"
                        fromto="-0.03 0 0 0.09 0 0"/>
                  <!-- its front part (a handle collar behind the jaws; visual, never reaches
                       the manifold) -->
                  <geom type="cylinder" size="0.022 0.005" pos="-0.045 0 0" euler="0 1.5708 0"
                        rgba="0.2 0.4 0.9 1"/>
                </body>
</mujoco>
