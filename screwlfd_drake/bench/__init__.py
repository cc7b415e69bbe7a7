"""Benchmarks behind `screwlfd bench`.

Each module here is one section and defines `TITLE` and `run(quick: bool) ->
list[tuple[str, str]]`, rows of (figure, value with its unit). Speed lives
here, never in timed tests. Every section's rows start with the CPU
calibration (calibration.py); timing.py times our LeafSystems per class.
"""

SECTIONS = ["learning", "simulation", "tasks", "controller", "trials", "native", "contact"]
