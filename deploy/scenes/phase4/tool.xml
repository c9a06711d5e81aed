<mujoco>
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
</mujoco>
