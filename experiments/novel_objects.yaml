# Generalization to novel objects (the paper's Section "Generalization to
# Novel Objects", beyond it with a second screw pitch): each task's skill is
# learned once from the ORIGINAL task's complete teacher demonstration
# (seed 0) and given only the novel fixture's nominal pose (tasks/novel.py);
# 5 fixture seeds per task and direction. Each cell runs the task's own
# experiments/novel_TASK_DIRECTION.yaml with the sweep's seed.
# Run with: screwlfd evaluate experiments/novel_objects.yaml
kind: trials
methods: [ours]
tasks: [novel_peg, novel_battery, novel_lock, novel_screw, novel_screw_pitch]
directions: [forward, reverse]
demonstrations: [complete]
trials_per_cell: 5
first_seed: 1
teacher_seeds: [0]
