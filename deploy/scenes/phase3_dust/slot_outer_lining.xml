<mujoco>
  <!-- the same dust on the outer face (see slot_inner_lining.xml) -->
  <geom name="dust_outer" class="dust" type="box" size="0.00045 0.012 0.019" pos="-0.00295 0 0"/>
</mujoco>
