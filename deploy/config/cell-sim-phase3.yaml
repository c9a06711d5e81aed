# The simulated cell for Phase 3 (paper 2.5): the pump motor into the manifold, slide then
# cylindrical seat, with Phase 1's active compliance: deploy/scenes/phase3/scene.xml.
# cell-sim-phase3-dust.yaml is the same cell with dust in the slide (the paper's failure).
# Starts from cell-sim.yaml (same robot, sensor and servo) and sets only what differs: the
# scene, the start and the strategies' defaults.
base: cell-sim.yaml

sim:
  scene: ../scenes/phase3/scene.xml        # relative to this file
  # the start: TCP (the spigot's end) on the seat's axis at z = 0.10 m, theta = 0 (phase 1's
  # joints); tasks move it to their start (e.g. z = 0.08: the key 8 mm above the slide)

force:
  strategies:
    # Phase 3: Phase 1's force-feedback algorithm (active compliance, fixed frame, x y z force
    # controlled) with a desired Fz well above the O-ring's ~16 N (the paper: "more than 10 N").
    active-compliance:
      force_z: 40                    # [N] well above the O-ring's ~16 N push-through force
      gain: 0.002                    # [m/s/N] as phase 1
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

task:
  start: [0.55, 0.0, 0.08, 0.0]      # the key 8 mm above the slide's chamfer, on the seat's axis
