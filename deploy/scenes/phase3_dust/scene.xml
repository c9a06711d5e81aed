<!--
  Phase 3 with plastic dust in the slide (Merlet, section 2.5: dust "reduce greatly the
  clearance", the paper's one failure). A variant, not a copy: phase3/scene.xml as it is,
  with the slot's two faces lined by the dust of slot_inner_lining.xml and
  slot_outer_lining.xml beside this file (phase3/ has empty ones). Configuration:
  deploy/config/cell-sim-phase3-dust.yaml.
-->
<mujoco model="cell_phase3_dust">
  <include file="../phase3/scene.xml"/>
</mujoco>
