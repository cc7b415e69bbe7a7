"""Offline learning: one demonstration in, one Skill out (`skill.learn`).

config        published defaults (data/paper_parameters.yaml) and ours
smoothing     SE(3) smoothing by filtering incremental twists
contact       contact onset (2.5 N) and the alignment check
segmentation  twist-direction segmentation (the paper's Method B), every step
screw_fit     screw primitives per segment as a Drake MathematicalProgram (Method C)
dmp           Cartesian DMP (position + quaternion) with a pure step API
skill         the Skill, its YAML file, and learn()
synthetic     demonstrations from known screw sequences (tests, bundled data, bench)
plots         the segmentation figure
"""
