"""trials.jsonl: a sweep's finished trials, one JSON object a line, in finishing order.

Rules:
- a row is appended (flushed and fsync'ed) as soon as its trial finishes, so
  a sweep killed at any point keeps every finished trial;
- a row carries its cell (CELL_FIELDS), its results, the trial's whole
  Experiment (`experiment`), the demonstration's identity and `key`, a hash
  of those two: a rerun skips a trial whose key is already there, and runs
  it again when its configuration or demonstration changed;
- a crashed trial is a row too, success false, reason starting "error:";
- a line cut short by a kill is skipped when read, and the next append
  starts on a new line;
- several rows of one cell: the last one counts (`latest_by_cell`).
"""

import hashlib
import json
import os
import sys
from pathlib import Path

FILE_NAME = "trials.jsonl"
# A row of a sweep without conditions has no `condition` (its cell's is None).
CELL_FIELDS = ("method", "task", "direction", "demonstration", "teacher_seed", "seed",
               "condition")


def trial_key(experiment: dict, demonstration_id: str, condition=None):
    """The row's resume key; `condition` None adds nothing (the key of before
    conditions existed)."""
    tree = {"experiment": experiment, "demonstration": demonstration_id}
    if condition is not None:
        tree["condition"] = condition
    text = json.dumps(tree, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def cell_of(row):
    return tuple(row.get(k) for k in CELL_FIELDS)


def is_error(row):
    return str(row.get("reason", "")).startswith("error:")


def read_rows(path):
    """The rows of a trials.jsonl (none if it does not exist)."""
    path = Path(path)
    if not path.is_file():
        return []
    rows, bad = [], 0
    for line in path.read_text().splitlines():
        if not line.strip():
            continue
        try:
            row = json.loads(line)
        except json.JSONDecodeError:
            bad += 1
            continue
        if isinstance(row, dict) and "key" in row:
            rows.append(row)
        else:
            bad += 1
    if bad:
        print(f"{path}: skipped {bad} unreadable line(s) (a trial cut off by a kill)",
              file=sys.stderr)
    return rows


def latest_by_cell(rows):
    """{cell: its last row}."""
    return {cell_of(r): r for r in rows}


class RowWriter:
    """Appends rows to trials.jsonl, each one on disk before append() returns."""

    def __init__(self, path):
        self.path = Path(path)
        self._file = open(self.path, "a+b")
        self._file.seek(0, os.SEEK_END)
        if self._file.tell() > 0:
            self._file.seek(-1, os.SEEK_END)
            if self._file.read(1) != b"\n":
                self._file.write(b"\n")  # the partial line of a killed run stays alone

    def append(self, row):
        self._file.write((json.dumps(row) + "\n").encode())
        self._file.flush()
        os.fsync(self._file.fileno())

    def close(self):
        self._file.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
