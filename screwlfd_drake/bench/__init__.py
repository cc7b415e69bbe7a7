"""Benchmarks behind `screwlfd bench`.

Each module here is one section and defines `TITLE` and `run(quick: bool) ->
list[tuple[str, str]]`, rows of (figure, value with its unit). Speed lives
here, never in timed tests.
"""

SECTIONS = ["learning", "simulation", "tasks", "controller", "trials"]
