# The simulated cell for Phase 2 (paper 2.4): the filter into the manifold's curved passage,
# deploy/scenes/phase2/scene.xml. Starts from cell-sim.yaml (same robot, sensor and servo) and
# sets only what differs: the scene, the start, the Phase 2 strategies' defaults and the
# learning thresholds. A null (~) unsets what the base sets.
base: cell-sim.yaml

sim:
  scene: ../scenes/phase2/scene.xml        # relative to this file
  # the start (the only a-priori position): grasp point at (0.446, -0.022, 0.06), theta = 0:
  # the filter's tip 4 mm before the front face and 6 mm beside the mouth (the Figure 5
  # situation: the tip will meet a face whose normal lies along the filter's axis)
  initial_joints: [-0.8513599072, 1.9809280807, 0.18, -1.1295681734]

force:
  strategies:
    guarded:
      seat_z: ~                      # no seat in this cell: z is constant
    active-compliance:
      seat_z: ~
    # Phase 2: the same rough direction, speed, gains and end-of-task rules for the three
    # strategies; sensor_* = the F/T sensor's origin (phase2/scene.xml: body 'table').
    c-surface:
      dir_x: 1.0                     # rough direction from the start toward the passage:
      dir_y: 0.5                     #   27 deg off the mouth's axis, toward the mouth (beyond the
                                     #   14 deg friction angle: see the report)
      dir_theta: 0.0                 # no a-priori rotation
      angle_scale: 0.1               # [m/rad] grasp-to-tip distance
      speed: 0.005                   # V_d [m/s]
      angular_speed: 0.2             # omega_m [rad/s]
      force: 5.0                     # F_d [N]
      torque: 0.0                    # M_d [N*m]
      gain: 0.001                    # k_p^X [m/s/N]
      gain_angular: 0.1              # k_p^Omega [rad/s/(N*m)]: below V_d / (mu F_d L^2) = 0.4 (see README)
      contact_force: 1.0             # [N]
      move_z: 0
      move_theta: 1
      sensor_x: 0.60
      sensor_y: 0.05
      sensor_z: -0.02
      stop_force: 3.0                # [N] against the direction, progress stalled: the front
      min_travel: 0.07               # [m] 70 % of the grasp-to-tip length before a stop counts
      settle_time: 0.5               # [s]
      stall_time: 8.0                # [s] no progress of progress_step: failed
      progress_step: 0.0005          # [m]
      max_force: 60.0                # [N] pushing against an obstacle: failed
    hybrid-tool:                     # position along the filter's axis, force across it and in theta
      dir_x: 1.0                     # (progress is measured along the same rough direction)
      dir_y: 0.5
      axis_angle: 0.0
      force_lateral: 0.0
      speed: 0.005
      angular_speed: 0.2
      torque: 0.0
      gain: 0.001
      gain_angular: 0.1
      sensor_x: 0.60
      sensor_y: 0.05
      sensor_z: -0.02
      stop_force: 3.0
      min_travel: 0.07
      settle_time: 0.5
      stall_time: 8.0
      progress_step: 0.0005
      max_force: 60.0
    hybrid-fixed:                    # Raibert-Craig: a fixed frame along the rough direction,
      dir_x: 1.0                     # position along it, force across it and in theta
      dir_y: 0.5
      dir_theta: 0.0
      angle_scale: 0.1
      frame_theta: 0.4636476         # atan2(0.5, 1): the only a-priori direction
      select_x: 0
      select_y: 1
      select_theta: 1
      force_x: 0.0
      force_y: 0.0
      speed: 0.005
      angular_speed: 0.2
      torque: 0.0
      gain: 0.001
      gain_angular: 0.1
      sensor_x: 0.60
      sensor_y: 0.05
      sensor_z: -0.02
      stop_force: 3.0
      min_travel: 0.07
      settle_time: 0.5
      stall_time: 8.0
      progress_step: 0.0005
      max_force: 60.0

task: ~                              # the initial joints are the start: no move before a task

learn:
  force_max: 2.0                     # [N] the quietest moments of a run in contact almost throughout (F_d 5 N)
  torque_max: 0.3                    # [N*m] about the sensor origin, ~0.15 m from the grasp
  min_dt: 0.25                       # [s] minimum time between two control points
