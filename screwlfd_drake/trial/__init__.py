"""One trial, from an experiment YAML to its TrialResult.

    scenario.py      the typed Experiment (task, direction, method, demonstration,
                     learning/controller/station sections), loaded from YAML
    skill_source.py  demonstration + method -> Skill
    diagram.py       station (simulated or real) + controller -> Diagram
    run.py           the one advance loop: run_trial, run_hardware_trial
    result.py        log, judgement, TrialResult
"""
