"""From an experiment's demonstration to the Skill its method executes.

    demonstration (file, or the task's teacher demo of that seed) ─► truncate to
    `unfinished` ─► learn() with the experiment's LearningConfig ─► Skill,
    then the method's changes:

    ours                  the learned Skill
    dmp_twist_admittance  each fitted primitive replaced by its segment's
                          start-to-end twist
    dmp, dmp_admittance   DMPs of the WHOLE demonstration (forward, and time
                          reversed) in place of the free-space ones; the
                          primitives stay only for the record

A task whose trials start in contact (the screw, pre-inserted and grasped)
gets no free-space motion and no alignment check: execution begins directly
in the contact phase, as the paper runs it.

A novel-object variant (tasks/novel.py) learns from its original task's
demonstration, and the skill is moved onto the variant's nominal target
pose: X_W_target_new * X_W_target_demo^-1 applied to its world-frame parts
(learning/retarget.py).
"""

import dataclasses

from screwlfd_drake.baselines.dmp_controller import (learn_whole_dmp,
                                                     whole_demonstration_hand_schedules)
from screwlfd_drake.baselines.twist_primitives import twist_skill
from screwlfd_drake.demonstrations.demonstration import load_demonstration
from screwlfd_drake.demonstrations.editing import truncate
from screwlfd_drake.learning.skill import learn
from screwlfd_drake.learning.retarget import retarget
from screwlfd_drake.tasks import demonstrated_task, make_task
from screwlfd_drake.teacher.cache import teacher_demonstration_path
from screwlfd_drake.trial.scenario import DMP_METHODS, Experiment, resolve


def demonstration_path(e: Experiment):
    """The file, or teacher seed's bundled demonstration, or its cached recording
    (recorded by the simulated teacher on first use: teacher/cache.py)."""
    src = e.demonstration
    return resolve(e, src.file) if src.file else teacher_demonstration_path(
        demonstrated_task(e.task), src.teacher_seed)


def load_experiment_demonstration(e: Experiment):
    """The experiment's demonstration, truncated to its `unfinished` fraction."""
    demo = load_demonstration(demonstration_path(e))
    fraction = e.demonstration.unfinished
    return truncate(demo, fraction) if fraction < 1.0 else demo


def learn_experiment_skill(e: Experiment, demo=None, return_trace=False):
    """The Skill the experiment's method executes (see the module docstring)."""
    demo = demo if demo is not None else load_experiment_demonstration(e)
    skill, trace = learn(demo, config=e.learning, return_trace=True,
                         source=str(demonstration_path(e)))
    if make_task(e.task).starts_in_contact:
        skill = dataclasses.replace(skill, forward_dmp=None, reverse_dmp=None,
                                    needs_alignment=False)
    if e.method == "dmp_twist_admittance":
        skill = twist_skill(skill, trace)
    elif e.method in DMP_METHODS:
        skill = dataclasses.replace(skill, forward_dmp=learn_whole_dmp(trace, "forward"),
                                    reverse_dmp=learn_whole_dmp(trace, "reverse"),
                                    hand_schedules=whole_demonstration_hand_schedules(trace))
    if demonstrated_task(e.task) != e.task:
        skill = retarget(skill, make_task(demonstrated_task(e.task)).default_object_pose(),
                         make_task(e.task).default_object_pose(),
                         note=f"{demonstrated_task(e.task)} target to {e.task} target")
    skill.provenance["method"] = e.method
    return (skill, trace) if return_trace else skill
