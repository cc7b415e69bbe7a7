# Per-task digests (teacher/versions.py) of the files as they were while one
# version over every teacher/ and tasks/ source named all recordings
# (docs/decisions.md V9). A task whose digest is still the one here keeps that
# version's name for its recordings, and its rows' keys hold no models.
version: "69ad7681f779"
teacher:          # task_digest: the teacher's and the task's sources and models
  peg: "05bcdd950202"
  battery: "d809868def67"
  lock: "05bcdd950202"
  screw: "372cd2ecb9d4"
models:           # models_digest: the task's model files
  peg: "e9906cc8e6dc"
  battery: "636ad71c05c0"
  lock: "e9906cc8e6dc"
  screw: "6a4d97babcc4"
  novel_peg: "e9906cc8e6dc"
  novel_battery: "d2b2ad87cfe9"
  novel_lock: "e9906cc8e6dc"
  novel_screw: "04f149f83a42"
  novel_screw_pitch: "7bf238f85186"
