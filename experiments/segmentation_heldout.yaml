# The segmentation table on the held-out teacher demonstrations (issue 10):
# the teacher seeds of experiments/heldout.yaml, never used while developing.
# Unbundled seeds are recorded by the simulated teacher and cached.
#   screwlfd evaluate experiments/segmentation_heldout.yaml -o report/segmentation_heldout
kind: segmentation
methods: [ours, hgs, kts, awe]
tasks: [peg, lock, battery, screw]
seeds: [20, 21, 22, 23, 24]
