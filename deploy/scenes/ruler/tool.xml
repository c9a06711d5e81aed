<mujoco>
                <!-- two fingers (phase 1's, visual), closed on the probe's shank -->
                <geom type="box" size="0.004 0.01 0.012" pos="0.019 0 -0.106"/>
                <geom type="box" size="0.004 0.01 0.012" pos="-0.019 0 -0.106"/>
                <!-- the probe, rigid in the fingers; body frame = its tip = TCP. A stylus
                     of 8 mm diameter with a hemispherical end, 50 mm long (a capsule from
                     the tip up; assumption: a turned steel pin, 0.02 kg). -->
                <body name="probe" pos="0 0 -0.12">
                  <site name="tcp" pos="0 0 0" size="0.002" rgba="1 0 0 1"/>
                  <geom name="probe" class="probe" type="capsule" size="0.004"
                        fromto="0 0 0.004 0 0 0.05"/>
                </body>
</mujoco>
