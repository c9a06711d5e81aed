# The simulated cell for the sensor-frame calibration (paper 2.2): the probe against the
# ruler of deploy/scenes/ruler/scene.xml. Starts from cell-sim.yaml (same robot, sensor and
# servo); the scene, the start, the hidden sensor yaw, the workspace's floor and the
# calibration section differ. cell-sensor starts uncalibrated (sensor.sensor_yaw_deg = 0);
# `cell-calibrate --simulate` measures the yaw and can write it into a copy of this file
# (the copy beside cell-sim.yaml, its base).
base: cell-sim.yaml

sim:
  scene: ../scenes/ruler/scene.xml         # relative to this file
  sensor_yaw_deg: 7.3                # hidden mounting rotation of the F/T sensor: what calibration must find
  initial_joints: [-0.7988504798, 1.9702215667, 0.14, -1.1713710869]  # TCP (0.45, 0, 0.02), theta 0: on the robot's side of the ruler, at probing height

sensor:
  sensor_yaw_deg: 0.0                # rotation of the sensor frame about z w.r.t. the robot base frame (uncalibrated)

motion:
  workspace:
    z: [0.01, 0.25]                  # [m] TCP height: the probe's tip 10 mm above the table top (z = 0)

force:
  strategies:
    guarded:
      seat_z: ~                      # nothing is seated here: a guarded move ends on force
    active-compliance:
      seat_z: ~

task: ~                              # the probing moves are cell-calibrate's

calibration:                         # read by cell-calibrate --simulate / --cell (paper 2.2)
  # what the operator knows roughly: a point on the ruler's face toward the robot and the
  # ruler's direction (true: face through (0.540219, 0.012079), 78 deg, deploy/scenes/ruler/scene.xml;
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
