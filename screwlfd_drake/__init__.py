"""screwlfd_drake: forward and reverse contact-rich skills from one demonstration.

Free-space motion is a Cartesian DMP; contact motion is a sequence of screw
primitives found by twist-direction segmentation and fitted on se(3); both are
executed as a Drake systems diagram on a (simulated or real) Franka Panda with
a wrist force/torque sensor.

The main entry points, imported on first use (`import screwlfd_drake` does
not load Drake):

    load_demonstration(path) -> Demonstration    .npz or .csv
    truncate(demo, fraction) -> Demonstration    keep part of the contact phase
    learn(demo) -> Skill                         forward and reverse skill
    save_skill(skill, path), load_skill(path)    the skill YAML
    primitive_table(skill) -> str                what `screwlfd inspect` prints
    load_experiment(path) -> Experiment          an experiment YAML
    make_experiment(task=..., ...) -> Experiment the same from keywords
    learn_experiment_skill(e) -> Skill           the experiment's demonstration and method
    build_diagram(e, skill) -> TrialDiagram      station + controller (.diagram)
    run_trial(e, skill=None, html=None, progress=False) -> TrialResult
    plot_trial(result, path)                     the trial figure
    evaluate(sweep_path, out_dir)                what `screwlfd evaluate` does -> paths
"""

__version__ = "0.1.0"

# name -> module that defines it
_EXPORTS = {
    "load_demonstration": "screwlfd_drake.demonstrations.demonstration",
    "save_demonstration": "screwlfd_drake.demonstrations.demonstration",
    "truncate": "screwlfd_drake.demonstrations.editing",
    "learn": "screwlfd_drake.learning.skill",
    "save_skill": "screwlfd_drake.learning.skill",
    "load_skill": "screwlfd_drake.learning.skill",
    "primitive_table": "screwlfd_drake.commands.inspect",
    "load_experiment": "screwlfd_drake.trial.scenario",
    "make_experiment": "screwlfd_drake.trial.scenario",
    "learn_experiment_skill": "screwlfd_drake.trial.skill_source",
    "build_diagram": "screwlfd_drake.trial.diagram",
    "run_trial": "screwlfd_drake.trial.run",
    "plot_trial": "screwlfd_drake.trial.plot",
    "evaluate": "screwlfd_drake.evaluation.evaluate",
    "UserError": "screwlfd_drake.errors",
}

__all__ = sorted(_EXPORTS) + ["__version__"]


def __getattr__(name):
    if name not in _EXPORTS:
        raise AttributeError(f"module 'screwlfd_drake' has no attribute {name!r}")
    import importlib
    value = getattr(importlib.import_module(_EXPORTS[name]), name)
    globals()[name] = value
    return value


def __dir__():
    return __all__
