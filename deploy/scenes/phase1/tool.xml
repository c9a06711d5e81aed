<mujoco>
                <!-- two fingers holding the plug by its rim -->
                <geom type="box" size="0.004 0.01 0.012" pos="0.019 0 -0.106"/>
                <geom type="box" size="0.004 0.01 0.012" pos="-0.019 0 -0.106"/>
                <!-- the plug, rigid in the fingers; body frame = its bottom face centre = TCP.
                     A 12-sided ring built from boxes (meshes would collide as convex hulls):
                     hole 0.005 m radius across flats (10 mm: less than the 11.2 mm across
                     the pins' heads, zero clearance), outer radius 0.015 m, thickness
                     0.008 m, a 45 deg entry chamfer of 0.004 m on the bottom of the hole
                     (assumption: a funnel-shaped lead-in of the moulded part; it sets the
                     capture range, the paper gives no drawing). Flats face +-x, the pins. -->
                <body name="plug" pos="0 0 -0.12">
                  <site name="tcp" pos="0 0 0" size="0.002" rgba="1 0 0 1"/>
              <geom class="plug" type="box" size="0.005 0.00409962 0.002" pos="0.01 0 0.006" euler="0 0 0"/>
              <geom class="plug_foot" type="capsule" size="0.002" fromto="0.012 -0.00321539 0.002 0.012 0.00321539 0.002"/>
              <geom class="plug" type="box" size="0.003 0.00409962 0.001" pos="0.012 0 0.003" euler="0 0 0"/>
              <geom class="plug" type="box" size="0.00141421 0.00245977 0.00282843" pos="0.008 0 0.003" xyaxes="0.707107 0 0.707107 -0 1 0"/>
              <geom class="plug" type="box" size="0.005 0.00409962 0.002" pos="0.00866025 0.005 0.006" euler="0 0 0.523599"/>
              <geom class="plug_foot" type="capsule" size="0.002" fromto="0.012 0.00321539 0.002 0.00878461 0.00878461 0.002"/>
              <geom class="plug" type="box" size="0.003 0.00409962 0.001" pos="0.0103923 0.006 0.003" euler="0 0 0.523599"/>
              <geom class="plug" type="box" size="0.00141421 0.00245977 0.00282843" pos="0.0069282 0.004 0.003" xyaxes="0.612372 0.353553 0.707107 -0.5 0.866025 0"/>
              <geom class="plug" type="box" size="0.005 0.00409962 0.002" pos="0.005 0.00866025 0.006" euler="0 0 1.0472"/>
              <geom class="plug_foot" type="capsule" size="0.002" fromto="0.00878461 0.00878461 0.002 0.00321539 0.012 0.002"/>
              <geom class="plug" type="box" size="0.003 0.00409962 0.001" pos="0.006 0.0103923 0.003" euler="0 0 1.0472"/>
              <geom class="plug" type="box" size="0.00141421 0.00245977 0.00282843" pos="0.004 0.0069282 0.003" xyaxes="0.353553 0.612372 0.707107 -0.866025 0.5 0"/>
              <geom class="plug" type="box" size="0.005 0.00409962 0.002" pos="6.12323e-19 0.01 0.006" euler="0 0 1.5708"/>
              <geom class="plug_foot" type="capsule" size="0.002" fromto="0.00321539 0.012 0.002 -0.00321539 0.012 0.002"/>
              <geom class="plug" type="box" size="0.003 0.00409962 0.001" pos="7.34788e-19 0.012 0.003" euler="0 0 1.5708"/>
              <geom class="plug" type="box" size="0.00141421 0.00245977 0.00282843" pos="4.89859e-19 0.008 0.003" xyaxes="4.32978e-17 0.707107 0.707107 -1 6.12323e-17 0"/>
              <geom class="plug" type="box" size="0.005 0.00409962 0.002" pos="-0.005 0.00866025 0.006" euler="0 0 2.0944"/>
              <geom class="plug_foot" type="capsule" size="0.002" fromto="-0.00321539 0.012 0.002 -0.00878461 0.00878461 0.002"/>
              <geom class="plug" type="box" size="0.003 0.00409962 0.001" pos="-0.006 0.0103923 0.003" euler="0 0 2.0944"/>
              <geom class="plug" type="box" size="0.00141421 0.00245977 0.00282843" pos="-0.004 0.0069282 0.003" xyaxes="-0.353553 0.612372 0.707107 -0.866025 -0.5 0"/>
              <geom class="plug" type="box" size="0.005 0.00409962 0.002" pos="-0.00866025 0.005 0.006" euler="0 0 2.61799"/>
              <geom class="plug_foot" type="capsule" size="0.002" fromto="-0.00878461 0.00878461 0.002 -0.012 0.00321539 0.002"/>
              <geom class="plug" type="box" size="0.003 0.00409962 0.001" pos="-0.0103923 0.006 0.003" euler="0 0 2.61799"/>
              <geom class="plug" type="box" size="0.00141421 0.00245977 0.00282843" pos="-0.0069282 0.004 0.003" xyaxes="-0.612372 0.353553 0.707107 -0.5 -0.866025 0"/>
              <geom class="plug" type="box" size="0.005 0.00409962 0.002" pos="-0.01 1.22465e-18 0.006" euler="0 0 3.14159"/>
              <geom class="plug_foot" type="capsule" size="0.002" fromto="-0.012 0.00321539 0.002 -0.012 -0.00321539 0.002"/>
              <geom class="plug" type="box" size="0.003 0.00409962 0.001" pos="-0.012 1.46958e-18 0.003" euler="0 0 3.14159"/>
              <geom class="plug" type="box" size="0.00141421 0.00245977 0.00282843" pos="-0.008 9.79717e-19 0.003" xyaxes="-0.707107 8.65956e-17 0.707107 -1.22465e-16 -1 0"/>
              <geom class="plug" type="box" size="0.005 0.00409962 0.002" pos="-0.00866025 -0.005 0.006" euler="0 0 3.66519"/>
              <geom class="plug_foot" type="capsule" size="0.002" fromto="-0.012 -0.00321539 0.002 -0.00878461 -0.00878461 0.002"/>
              <geom class="plug" type="box" size="0.003 0.00409962 0.001" pos="-0.0103923 -0.006 0.003" euler="0 0 3.66519"/>
              <geom class="plug" type="box" size="0.00141421 0.00245977 0.00282843" pos="-0.0069282 -0.004 0.003" xyaxes="-0.612372 -0.353553 0.707107 0.5 -0.866025 0"/>
              <geom class="plug" type="box" size="0.005 0.00409962 0.002" pos="-0.005 -0.00866025 0.006" euler="0 0 4.18879"/>
              <geom class="plug_foot" type="capsule" size="0.002" fromto="-0.00878461 -0.00878461 0.002 -0.00321539 -0.012 0.002"/>
              <geom class="plug" type="box" size="0.003 0.00409962 0.001" pos="-0.006 -0.0103923 0.003" euler="0 0 4.18879"/>
              <geom class="plug" type="box" size="0.00141421 0.00245977 0.00282843" pos="-0.004 -0.0069282 0.003" xyaxes="-0.353553 -0.612372 0.707107 0.866025 -0.5 0"/>
              <geom class="plug" type="box" size="0.005 0.00409962 0.002" pos="-1.83697e-18 -0.01 0.006" euler="0 0 4.71239"/>
              <geom class="plug_foot" type="capsule" size="0.002" fromto="-0.00321539 -0.012 0.002 0.00321539 -0.012 0.002"/>
              <geom class="plug" type="box" size="0.003 0.00409962 0.001" pos="-2.20436e-18 -0.012 0.003" euler="0 0 4.71239"/>
              <geom class="plug" type="box" size="0.00141421 0.00245977 0.00282843" pos="-1.46958e-18 -0.008 0.003" xyaxes="-1.29893e-16 -0.707107 0.707107 1 -1.83697e-16 0"/>
              <geom class="plug" type="box" size="0.005 0.00409962 0.002" pos="0.005 -0.00866025 0.006" euler="0 0 5.23599"/>
              <geom class="plug_foot" type="capsule" size="0.002" fromto="0.00321539 -0.012 0.002 0.00878461 -0.00878461 0.002"/>
              <geom class="plug" type="box" size="0.003 0.00409962 0.001" pos="0.006 -0.0103923 0.003" euler="0 0 5.23599"/>
              <geom class="plug" type="box" size="0.00141421 0.00245977 0.00282843" pos="0.004 -0.0069282 0.003" xyaxes="0.353553 -0.612372 0.707107 0.866025 0.5 0"/>
              <geom class="plug" type="box" size="0.005 0.00409962 0.002" pos="0.00866025 -0.005 0.006" euler="0 0 5.75959"/>
              <geom class="plug_foot" type="capsule" size="0.002" fromto="0.00878461 -0.00878461 0.002 0.012 -0.00321539 0.002"/>
              <geom class="plug" type="box" size="0.003 0.00409962 0.001" pos="0.0103923 -0.006 0.003" euler="0 0 5.75959"/>
              <geom class="plug" type="box" size="0.00141421 0.00245977 0.00282843" pos="0.0069282 -0.004 0.003" xyaxes="0.612372 -0.353553 0.707107 0.5 0.866025 0"/>
                </body>
</mujoco>
