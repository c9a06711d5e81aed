# The simulated cell for Phase 3 (paper 2.5): the pump motor into the manifold, slide then
# cylindrical seat, with Phase 1's active compliance: deploy/scenes/phase3.xml.
# cell-sim-phase3-dust.yaml is the same cell with dust in the slide (the paper's failure).
# Same robot, sensor and servo as cell-sim.yaml; only the scene, the start and the
# strategies' defaults differ. Every service reads its own section of this file.
# SI units (m, rad, N, N*m, s); angles named *_deg are in degrees. Every field is
# validated at start-up; an unknown or misspelt key is an error.

sim:
  scene: ../scenes/phase3.xml        # relative to this file
  tick_period: 0.001                 # [s] one exchange with the drivers: 1 kHz, as the services
  timestep: 0.00025                  # [s] physics step (4 per tick), see the scene's comment
  sensor_yaw_deg: 3.0                # hidden mounting rotation of the F/T sensor (cell-sensor is told it below)
  force_noise: 0.05                  # [N] std per channel (ATI Gamma class resolution ~1/40 N)
  torque_noise: 0.002                # [N*m]
  offset: [0.8, -0.5, 1.2, 0.01, -0.02, 0.005]   # electrical offset a real sensor has
  seed: 7
  # the start: TCP (the spigot's end) on the seat's axis at z = 0.10 m, theta = 0 (phase 1's
  # joints); tasks move it to their start (e.g. z = 0.08: the key 8 mm above the slide)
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
    # Phase 3: Phase 1's force-feedback algorithm (active compliance, fixed frame, x y z force
    # controlled) with a desired Fz well above the O-ring's ~16 N (the paper: "more than 10 N").
    active-compliance:
      force_z: 40                    # [N] well above the O-ring's ~16 N push-through force
      gain_xy: 0.002                 # [m/s/N] as phase 1
      gain_z: 0.0001                 # [m/s/N] as phase 1: 2.5 mm/s in free space
      max_speed: 0.01
      seat_z: 0.04                   # [m] TCP on the seat's floor
      seat_tolerance: 0.0015
      force_tolerance: 8.0           # [N] regulated = Fz in 32 .. 48 N
      settle_time: 0.2
      stall_time: 2.0                # [s] regulated above the seat this long: jammed
    guarded:
      speed: 0.005
      force: 40

task:                                # the nominal task of this cell (cell-eval, demo)
  start: [0.55, 0.0, 0.08, 0.0]      # the key 8 mm above the slide's chamfer, on the seat's axis
