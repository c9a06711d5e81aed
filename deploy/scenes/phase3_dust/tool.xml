<!-- The motor in the gripper: phase3's (the arm includes tool.xml from the directory of the
     model loaded, so this scene names it here) -->
<mujoco>
  <include file="../phase3/tool.xml"/>
</mujoco>
