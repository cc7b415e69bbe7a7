#!/usr/bin/env python
"""Run one experiment with online screw adaptation and print what the estimate did.

    python scripts/adaptation_trace.py experiments/novel_screw_pitch_reverse.yaml [--off]
        [--duration S] [--every S]

The experiment runs as `screwlfd run` would, with controller.adaptation
enabled (unless --off, or the YAML sets it); every --every simulated seconds
one line: time, mode, primitive, the generator's pitch in use (mm/rev), the
last estimate (pitch mm/rev, axis tilt from the nominal in deg), the
confidence and the measured force. Then the TrialResult.
"""

import argparse
import math

import numpy as np
from pydrake.systems.framework import EventStatus

from screwlfd_drake.systems.modes import EndReason, SkillMode
from screwlfd_drake.trial.diagram import build_diagram
from screwlfd_drake.trial.result import judge_simulated
from screwlfd_drake.trial.run import start_simulated_trial
from screwlfd_drake.trial.scenario import load_experiment
from screwlfd_drake.trial.skill_source import learn_experiment_skill

MM_PER_REV = 2 * math.pi * 1e3  # (m/rad) -> mm/rev


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("experiment")
    parser.add_argument("--off", action="store_true", help="adaptation as the YAML says")
    parser.add_argument("--duration", type=float, default=0.0, help="override duration_s")
    parser.add_argument("--every", type=float, default=2.0)
    args = parser.parse_args()
    e = load_experiment(args.experiment)
    if not args.off:
        e.controller.adaptation.enabled = True
    if args.duration > 0:
        e.simulation.duration_s = e.controller.supervisor.timeout_s = args.duration
    skill = learn_experiment_skill(e)
    print("learned pitches (mm/rev):", [round(p.h * MM_PER_REV, 4) for p in skill.primitives
                                        if p.kind == "screw"])
    td = build_diagram(e, skill)
    simulator, judge, on_step = start_simulated_trial(td)
    root = simulator.get_mutable_context()
    controller = td.controller
    cc = controller.GetMyContextFromRoot(root)
    adapt = controller.HasSubsystemNamed("screw_adaptation") and \
        controller.GetSubsystemByName("screw_adaptation")

    def out(name):
        return controller.GetOutputPort(name).Eval(cc)

    def monitor(c):
        on_step(c)
        if out("end_reason")[0] != EndReason.NONE:
            return EventStatus.ReachedTermination(controller, "skill ended")
        return EventStatus.Succeeded()

    simulator.set_monitor(monitor)

    print(f"{'t':>6} {'mode':>14} {'k':>2} {'h used':>8} {'h est':>8} {'tilt':>6} {'conf':>5} "
          f"{'|F|':>5}")
    wrench = controller.GetInputPort("wrench_E_measured")
    t = 0.0
    while root.get_time() < e.simulation.duration_s + 1.0:
        t = min(t + args.every, e.simulation.duration_s + 1.0)
        status = simulator.AdvanceTo(t)
        if adapt:
            ac = adapt.GetMyContextFromRoot(root)
            screw = adapt.GetOutputPort("screw_W").Eval(ac)
            est = adapt.GetOutputPort("estimate_W").Eval(ac)
            conf = adapt.GetOutputPort("confidence").Eval(ac)[0]
            k = int(out("primitive_index")[0])
            h_nom = skill.primitives[k].h if skill.primitives[k].kind == "screw" else 0.0
            used = screw[6] if screw[7] == k else h_nom
            tilt = math.degrees(math.acos(min(1.0, abs(est[0:3] @ screw[0:3])))) \
                if screw[7] == k else float("nan")
            print(f"{root.get_time():6.1f} {SkillMode(int(out('mode')[0])).name:>14} {k:2d} "
                  f"{used * MM_PER_REV:8.4f} {est[6] * MM_PER_REV:8.4f} {tilt:6.2f} {conf:5.2f} "
                  f"{np.linalg.norm(wrench.Eval(cc)[3:]):5.1f}")
        if status.reason() == status.ReturnReason.kReachedTerminationCondition:
            break
    result = judge_simulated(td, skill, simulator.get_context(), 0.0, judge.released_clear)
    print({k: getattr(result, k) for k in ("success", "reason", "duration_s", "peak_force_N",
                                           "theta_reached")})
    return 0 if result.success else 1


if __name__ == "__main__":
    raise SystemExit(main())
