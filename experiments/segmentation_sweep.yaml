# The paper's segmentation table: every method on the 20 bundled
# demonstrations (5 seeds x 4 tasks), scored against their ground truth.
#   screwlfd evaluate experiments/segmentation_sweep.yaml -o report/
kind: segmentation
methods: [ours, hgs, kts, awe]
tasks: [peg, lock, battery, screw]
seeds: [0, 1, 2, 3, 4]
