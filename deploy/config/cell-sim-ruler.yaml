# The simulated cell for the sensor-frame calibration (paper 2.2): the probe against the
# ruler of deploy/scenes/ruler.xml. Same robot, sensor and servo as cell-sim.yaml; the
# scene, the start, the hidden sensor yaw, the workspace's floor and the calibration
# section differ. cell-sensor starts uncalibrated (sensor.sensor_yaw_deg = 0);
# `cell-calibrate --simulate` measures the yaw and can write it into a copy of this file.
# SI units (m, rad, N, N*m, s); angles named *_deg are in degrees. Every field is
# validated at start-up; an unknown or misspelt key is an error.

sim:
  scene: ../scenes/ruler.xml         # relative to this file
  tick_period: 0.001                 # [s] one exchange with the drivers: 1 kHz, as the services
  timestep: 0.00025                  # [s] physics step (4 per tick), see the scene's comment
  sensor_yaw_deg: 7.3                # hidden mounting rotation of the F/T sensor: what calibration must find
  force_noise: 0.05                  # [N] std per channel (ATI Gamma class resolution ~1/40 N)
  torque_noise: 0.002                # [N*m]
  offset: [0.8, -0.5, 1.2, 0.01, -0.02, 0.005]   # electrical offset a real sensor has
  seed: 7
  initial_joints: [-0.7988504798, 1.9702215667, 0.14, -1.1713710869]  # TCP (0.45, 0, 0.02), theta 0: on the robot's side of the ruler, at probing height

sensor:
  driver: sim                        # sim: reads cell-sim's raw topic
  rate_hz: 1000                      # the driver's rate
  sensor_yaw_deg: 0.0                # rotation of the sensor frame about z w.r.t. the robot base frame (uncalibrated)
  tare_samples: 200                  # readings averaged into the bias at start-up (and on request)
  cutoff_hz: 100                     # first-order low-pass
  force_range: 660                   # [N] rated range per force channel: beyond is saturation
  torque_range: 60                   # [N*m]
  stale_timeout: 0.03                # [s] no reading for this long: samples flagged stale
                                     # (30 periods: a virtual machine's wake-ups can be late by ms)

robot:                               # 800 mm-reach SCARA (datasheet-class values, see README)
  l1: 0.45
  l2: 0.35
  tool_length: 0.12                  # flange to the TCP (the probe's tip)
  q_min: [-2.30, -2.60, 0.0, -6.28]  # [rad, rad, m, rad]
  q_max: [2.30, 2.60, 0.42, 6.28]
  qd_max: [7.3, 11.5, 1.1, 41.9]     # [rad/s, rad/s, m/s, rad/s]
  elbow: right

motion:
  driver: sim
  rate_hz: 1000
  command_timeout: 0.05              # [s] no command for this long: the robot stops (50 ms: a
                                     # process on a shared 2-core VM can be descheduled for 20+ ms;
                                     # on a real-time kernel use 10 to 20 ms)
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
    z: [0.01, 0.25]                  # [m] TCP height: the probe's tip 10 mm above the table top (z = 0)

force:
  wrench_timeout: 0.1                # [s] no fresh wrench for this long: the task fails, robot stopped
                                     # (meanwhile, from 3 ms on, the robot is held still)
  state_timeout: 0.1                 # [s] no robot state for this long: the task fails
  limits:
    force: 200                       # [N] any |F| above aborts the task
    torque: 20                       # [N*m]
    task_timeout: 60                 # [s]
  strategies:                        # defaults; a task request may override each
    guarded:
      speed: 0.01
      force: 100
    active-compliance:
      force_z: 100
      gain_xy: 0.002
      gain_z: 0.0001
      max_speed: 0.01

learn:
  directory: runs                    # relative: under $STATE_DIRECTORY (systemd) or the working directory
  force_max: 1.0                     # [N] samples with |F| <= force_max are control points...
  torque_max: 0.05                   # [N*m] ... and |Mz| <= torque_max
  min_dt: 0.5                        # [s] minimum time between two control points
  compliance: 0.0005                 # [m/N] the wrist's 1/(2000 N/m): points moved to where the part was
  sync_period: 0.05                  # [s] fsync period of the recordings: at most this much is at risk

calibration:                         # read by cell-calibrate --simulate / --cell (paper 2.2)
  # what the operator knows roughly: a point on the ruler's face toward the robot and the
  # ruler's direction (true: face through (0.540219, 0.012079), 78 deg, deploy/scenes/ruler.xml;
  # told 5 mm and 2 deg off, on purpose)
  ruler_point: [0.545, 0.010]        # [m] robot frame
  ruler_direction_deg: 80.0          # [deg] of the ruler's long axis from the base x axis
  tool_side: [0.0, 0.0]              # [m] a point on the robot's side of the ruler (its base)
  span: 0.20                         # [m] contacts spread over this length, centred on ruler_point
  contact_z: 0.02                    # [m] TCP height while probing (the ruler stands 0 .. 0.04)
  theta: 0.0                         # [rad] tool rotation while probing (the probe is round)
  standoff: 0.02                     # [m] approach pose: this far from the told face line, robot side
  approach_speed: 0.05               # [m/s] free moves between the contacts
  guarded_speed: 0.005               # [m/s] toward the ruler (the wrist's 2000 N/m: 10 N/s)
  contact_force: 4.0                 # [N] force opposing the guarded move that means contact
  max_travel: 0.04                   # [m] no contact within this travel: the ruler is not where told
  hold_time: 0.3                     # [s] the force and position are averaged over this, robot stopped
  backoff: 0.01                      # [m] back along the approach axis after each contact
  slide: 0.005                       # [m] at each contact slide along the ruler and back: friction cancels (0: off)
  passes: 2                          # 1: approach along the told normal; 2: again along the fitted one
