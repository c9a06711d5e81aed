# The simulated cell for Phase 3 (paper 2.5) with dust in the slide (the paper's failure):
# deploy/scenes/phase3_dust/scene.xml. Everything else is cell-sim-phase3.yaml's.
base: cell-sim-phase3.yaml

sim:
  scene: ../scenes/phase3_dust/scene.xml   # relative to this file
