#!/usr/bin/env python
"""A reverse (or forward) trial stepped in slices, printing what the release
test sees: mode, primitive, measured progress, the probe's load and median,
the wrench's terms about the active axis, the dither offset and every contact
pair with its force; for the battery also the cell's lowest point against the
rim and the spring's compression.

    python scripts/probe_release.py EXPERIMENT.yaml SECONDS [--teacher S] [--unfinished F]
                                    [--seed N] [--dt 0.1] [--set a.b=v ...]

The mechanisms of decisions E19-E21 were read from its output.
"""

import argparse

import numpy as np
from pydrake.systems.framework import EventStatus

from screwlfd_drake.systems.modes import EndReason, SkillMode
from screwlfd_drake.trial.diagram import build_diagram
from screwlfd_drake.trial.run import start_simulated_trial
from screwlfd_drake.trial.skill_source import learn_experiment_skill
from screwlfd_drake.wrench import axis_decomposition

from run_trials import configured_experiment


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("experiment")
    ap.add_argument("seconds", type=float)
    ap.add_argument("--teacher", type=int)
    ap.add_argument("--unfinished", type=float)
    ap.add_argument("--seed", type=int)
    ap.add_argument("--dt", type=float, default=0.1)
    ap.add_argument("--set", action="append", default=[], metavar="a.b=v")
    a = ap.parse_args()
    e = configured_experiment(a.experiment, a.seed, a.teacher, a.unfinished, a.set)
    skill = learn_experiment_skill(e)
    for p in skill.primitives:
        print(p.kind, np.round(p.s, 3), np.round(p.q, 3), round(p.theta_end, 4), round(p.duration_s, 2))
    td = build_diagram(e, skill)
    sim, _, on_step = start_simulated_trial(td)
    root = sim.get_mutable_context()
    ctrl = td.controller
    cc = ctrl.GetMyContextFromRoot(root)
    sub = {n: ctrl.GetSubsystemByName(n) for n in ("release_prober", "progress_admittance",
                                                   "primitive_generator")}
    ctx = {n: s.GetMyContextFromRoot(root) for n, s in sub.items()}
    plant, fixture = td.station.sim.plant, td.station.sim.task.fixture

    def out(system, port):
        return sub[system].GetOutputPort(port).Eval(ctx[system])

    def end_reason():
        return EndReason(int(ctrl.GetOutputPort("end_reason").Eval(cc)[0]))

    def monitor(c):
        on_step(c)
        if end_reason() != EndReason.NONE:
            return EventStatus.ReachedTermination(ctrl, "end")
        return EventStatus.Succeeded()

    sim.set_monitor(monitor)
    t = 0.0
    while root.get_time() < a.seconds and end_reason() == EndReason.NONE:
        t += a.dt
        sim.AdvanceTo(t)
        w = ctrl.GetInputPort("wrench_E_measured").Eval(cc)
        axis = out("primitive_generator", "axis_E")
        f_par, t_par, f_perp, t_perp = axis_decomposition(w, axis[:3], axis[3:])
        pc = td.station.sim.plant_context(root)
        cr = plant.get_contact_results_output_port().Eval(pc)
        pairs = sorted(
            f"{plant.get_body(i.bodyA_index()).name()}-{plant.get_body(i.bodyB_index()).name()}:"
            f"{np.linalg.norm(i.contact_force()):.2f}"
            for i in map(cr.point_pair_contact_info, range(cr.num_point_pair_contacts())))
        battery = ""
        if hasattr(fixture, "lowest_point_height"):
            battery = (f"low {(fixture.lowest_point_height(plant, pc) - fixture.geometry.rim_height) * 1e3:6.1f}"
                       f" spr {fixture.spring_compression(plant, pc) * 1e3:5.1f} ")
        print(f"{root.get_time():6.2f} {SkillMode(int(ctrl.GetOutputPort('mode').Eval(cc)[0])).name:9s} "
              f"k{int(ctrl.GetOutputPort('primitive_index').Eval(cc)[0])} "
              f"th {out('primitive_generator', 'theta_measured')[0]:7.4f} {battery}"
              f"pr {out('progress_admittance', 'probe_load')[0]:6.3f} "
              f"med {out('release_prober', 'median_load')[0]:6.3f} "
              f"rel {out('release_prober', 'released')[0]:.0f} Fpar {f_par:6.2f} Tpar {t_par:6.3f} "
              f"Fperp {f_perp:5.2f} Tperp {t_perp:5.3f} "
              f"off {np.round(out('release_prober', 'offset_E') * 1e3, 2)} | {' '.join(pairs)}", flush=True)
    print("end", end_reason().name)


if __name__ == "__main__":
    main()
