# The paper's segmentation table at its size: 100 demonstrations, 25 teacher
# seeds per task (0-4 bundled, 5-24 recorded by the simulated teacher and
# cached on first use, about 10-40 s each).
#   screwlfd evaluate experiments/segmentation_100.yaml -o report/segmentation_100
kind: segmentation
methods: [ours, hgs, kts, awe]
tasks: [peg, lock, battery, screw]
seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24]
