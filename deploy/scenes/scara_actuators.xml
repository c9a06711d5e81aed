<!-- The SCARA's joint servos, included by every scene. -->
<mujoco>
  <!-- joint servos: force = kp (ctrl - q) - kv qd; CellSim folds the feed-forward velocity
       into ctrl = q* + (kv/kp) qd*. Gains stiff like a real SCARA servo (assumption: 20-40 Hz
       closed-loop bandwidth with the armature above; at the TCP ~5e5 N/m laterally,
       2e5 N/m along z: 100 N along the insertion axis sags 0.5 mm). Force ranges of the
       class (assumption): J3 thrust 500 N (its weight is held by CellSim's constant
       compensation, the servo's integral term). -->
  <actuator>
    <general name="a_q1" joint="q1" gainprm="1.5e5" biastype="affine" biasprm="0 -1.5e5 -1500"
             forcelimited="true" forcerange="-400 400"/>
    <general name="a_q2" joint="q2" gainprm="8e4" biastype="affine" biasprm="0 -8e4 -500"
             forcelimited="true" forcerange="-200 200"/>
    <general name="a_q3" joint="q3" gainprm="2e5" biastype="affine" biasprm="0 -2e5 -3000"
             forcelimited="true" forcerange="-500 500"/>
    <general name="a_q4" joint="q4" gainprm="300" biastype="affine" biasprm="0 -300 -3.5"
             forcelimited="true" forcerange="-30 30"/>
  </actuator>
</mujoco>
