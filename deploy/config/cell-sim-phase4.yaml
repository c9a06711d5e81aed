# The simulated cell for Phase 4 (paper 2.6): screwing the plug into the manifold, grasped
# off its axis, with the "screw" primitive: deploy/scenes/phase4/scene.xml.
# Starts from cell-sim.yaml (same robot, sensor and servo) and sets only what differs: the
# scene, the start and the strategies' defaults.
base: cell-sim.yaml

sim:
  scene: ../scenes/phase4/scene.xml        # relative to this file
  # the start: TCP (the gripper's axis, the palm's face) at (0.55, 0, 0.10), theta = 0
  # (phase 1's joints); tasks move it to their start, e.g. (0.548, 0, 0.067): the socket
  # on the plug's axis, the drive pins 2 mm above the plug's drive

force:
  strategies:
    guarded:
      seat_z: ~                      # the seated plug of cell-sim.yaml is not this cell's
    active-compliance:
      seat_z: ~
    # Phase 4: the screwing primitive (cell/control/screw.hpp)
    screw:
      force_z: 6.0                   # [N] desired axial force (paper 2.6: 6 N)
      gain_z: 0.0003                 # [m/s/N] one-axis proportional regulator: 1.8 mm/s approach
      max_speed_z: 0.005             # [m/s]
      lateral_force_max: 3.0         # [N] |Fxy| above this: z held, no rotation
      axial_band: 1.5                # [N] |Fz - 6| within this: the gripper turns...
      band_time: 0.2                 # [s] ... once so for this long (not on the approach's overshoot)
      angular_speed: 0.1             # [rad/s] 150 deg in ~26 s
      direction: -1                  # clockwise seen from above: the right-hand thread of phase4/scene.xml
      speed: 0.005                   # [m/s] x, y: C-surface V_d
      gain: 0.002                    # [m/s/N] x, y: C-surface k_p (as active compliance's)
      contact_force: 0.3             # [N] x, y: the law acts above this (6 sensor noise sigma)
      rotation_limit: 2.6179939      # [rad] 150 deg: the range the paper used
      regrasp: 0                     # no gripper command in this cell: stop at the limit
      stall_time: 5.0
      contact_timeout: 20.0
      max_force: 40.0

task:
  start: [0.548, 0.0, 0.067, 0.0]    # the drive pins 2 mm above the plug's drive, grasp 2 mm off its axis
