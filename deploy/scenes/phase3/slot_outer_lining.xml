<!-- The outer face's lining of phase3/scene.xml's slot: none in the clean scene, only a site
     marking the face (no mass, no contact; MuJoCo refuses an empty include). phase3_dust/
     lines it with dust. -->
<mujoco>
  <site name="slot_outer_face" pos="-0.0025 0 0" size="0.0005" group="4"/>
</mujoco>
