# How the segmentation baselines' hyperparameters were chosen (once, on
# synthetic demonstrations, never on the bundled ones). Run with:
#   screwlfd evaluate experiments/segmentation_hyperparameters.yaml -o report/
kind: segmentation_hyperparameters
baselines: [awe, hgs, kts]
synthetic_seeds: 30
sensitivity: false
