"""The simulated teachers: scripted kinesthetic demonstrations of every task.

`demonstrate.record_demonstration(task, seed)` plays the task's script
through a compliant teacher's hand on the simulated station and records a
Demonstration with ground truth (contact onset, segment boundaries).
"""
