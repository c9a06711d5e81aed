# The simulated cell for Phase 4 (paper 2.6): screwing the plug into the manifold, grasped
# off its axis, with the "screw" primitive: deploy/scenes/phase4.xml.
# Same robot, sensor and servo as cell-sim.yaml; only the scene, the start and the
# strategies' defaults differ. Every service reads its own section of this file.
# SI units (m, rad, N, N*m, s); angles named *_deg are in degrees. Every field is
# validated at start-up; an unknown or misspelt key is an error.

sim:
  scene: ../scenes/phase4.xml        # relative to this file
  tick_period: 0.001                 # [s] one exchange with the drivers: 1 kHz, as the services
  timestep: 0.00025                  # [s] physics step (4 per tick), see the scene's comment
  sensor_yaw_deg: 3.0                # hidden mounting rotation of the F/T sensor (cell-sensor is told it below)
  force_noise: 0.05                  # [N] std per channel (ATI Gamma class resolution ~1/40 N)
  torque_noise: 0.002                # [N*m]
  offset: [0.8, -0.5, 1.2, 0.01, -0.02, 0.005]   # electrical offset a real sensor has
  seed: 7
  # the start: TCP (the gripper's axis, the palm's face) at (0.55, 0, 0.10), theta = 0
  # (phase 1's joints); tasks move it to their start, e.g. (0.548, 0, 0.067): the socket
  # on the plug's axis, the drive pins 2 mm above the plug's drive
  initial_joints: [-0.6876696519, 1.6422857767, 0.22, -0.9546161248]

sensor:
  driver: sim                        # sim: reads cell-sim's raw topic
  rate_hz: 1000                      # the driver's rate
  sensor_yaw_deg: 3.0                # rotation of the sensor frame about z w.r.t. the robot base frame
  tare_samples: 200                  # readings averaged into the bias at start-up (and on request)
  cutoff_hz: 100                     # first-order low-pass
  force_range: 660                   # [N] rated range per force channel: beyond is saturation
  torque_range: 60                   # [N*m]
  stale_timeout: 0.03                # [s] no reading for this long: samples flagged stale
                                     # (30 periods: a virtual machine's wake-ups can be late by ms)

robot:                               # 800 mm-reach SCARA (datasheet-class values, see README)
  l1: 0.45
  l2: 0.35
  tool_length: 0.12                  # flange to the TCP (the plug's bottom face)
  q_min: [-2.30, -2.60, 0.0, -6.28]  # [rad, rad, m, rad]
  q_max: [2.30, 2.60, 0.42, 6.28]
  qd_max: [7.3, 11.5, 1.1, 41.9]     # [rad/s, rad/s, m/s, rad/s]
  elbow: right

motion:
  driver: sim
  rate_hz: 1000
  command_timeout: 0.05              # [s] no command for this long: the robot stops (see cell-sim.yaml)
  state_timeout: 0.1                 # [s] no joint state for this long: fault (the simulator, a
                                     # process on a shared VM, can be late by tens of ms; a real arm: less)
  max_linear_speed: 0.25             # [m/s]
  max_angular_speed: 3.0             # [rad/s]
  pose_linear_speed: 0.05
  pose_angular_speed: 0.5
  workspace:
    r_min: 0.15
    r_max: 0.79
    x: [0.2, 0.79]
    y: [-0.5, 0.5]
    z: [0.03, 0.25]                  # [m] TCP height: never below 10 mm under the seat (z = 0.04)

force:
  wrench_timeout: 0.1                # [s] no fresh wrench for this long: the task fails, robot stopped
                                     # (meanwhile, from 3 ms on, the robot is held still)
  state_timeout: 0.1                 # [s] no robot state for this long: the task fails
  limits:
    force: 200                       # [N] any |F| above aborts the task
    torque: 20                       # [N*m]
    task_timeout: 60                 # [s]
  strategies:                        # defaults; a task request may override each
    # Phase 4: the screwing primitive (cell/control/screw.hpp)
    screw:
      force_z: 6.0                   # [N] desired axial force (paper 2.6: 6 N)
      gain_z: 0.0003                 # [m/s/N] one-axis proportional regulator: 1.8 mm/s approach
      max_speed_z: 0.005             # [m/s]
      lateral_force_max: 3.0         # [N] |Fxy| above this: z held, no rotation
      axial_band: 1.5                # [N] |Fz - 6| within this: the gripper turns...
      band_time: 0.2                 # [s] ... once so for this long (not on the approach's overshoot)
      angular_speed: 0.1             # [rad/s] 150 deg in ~26 s
      direction: -1                  # clockwise seen from above: the right-hand thread of phase4.xml
      speed: 0.005                   # [m/s] x, y: C-surface V_d
      gain: 0.002                    # [m/s/N] x, y: C-surface k_p (as active compliance's gain_xy)
      contact_force: 0.3             # [N] x, y: the law acts above this (6 sensor noise sigma)
      rotation_limit: 2.6179939      # [rad] 150 deg: the range the paper used
      regrasp: 0                     # no gripper command in this cell: stop at the limit
      stall_time: 5.0
      contact_timeout: 20.0
      max_force: 40.0

task:                                # the nominal task of this cell (cell-eval, demo)
  start: [0.548, 0.0, 0.067, 0.0]    # the drive pins 2 mm above the plug's drive, grasp 2 mm off its axis
