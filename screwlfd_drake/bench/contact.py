"""Point contact against hydroelastic contact on the peg (the `contact` section).

The same skill (bundled peg demonstration 0, learned as `screwlfd run` learns
it) runs forward and reverse on the peg fixture built two ways, at the
task's 1 mm clearance and at the lock's 0.4 mm:

- point: today's model (decisions S2), the peg colliding through rows of
  1.5 mm spheres along its lower edges, the hole's boxes point-contact;
- hydroelastic: the peg one compliant-hydroelastic box (its whole section,
  sharp edges), the hole's walls and floor rigid-hydroelastic, the plant on
  `hydroelastic_with_fallback` (the fingers keep point contact).

Reported per trial: outcome and end reason, the real-time factor on this
thread's CPU time, the peak force, the peg's largest tilt from the hole's
axis once its tip is 5 mm in (wedging), and its final depth. The geometry
is built here rather than in tasks/peg.py: a task's sources are part of its
recordings' version (decisions V9), and a measurement must not re-key the
peg's rows. Its dimensions are the peg task's own constants.
"""

import math
import time

import numpy as np

TITLE = "Contact models: point vs hydroelastic on the peg (speed and insertion)"
CLEARANCES_M = (0.001, 0.0004)
# Compliant peg: E A / (half the section) near the point contact's 3e4 N/m
# for a face pressed flat (A = 4e-4 m^2, 10 mm to the pressure field's peak).
HYDROELASTIC_MODULUS_PA = 1.0e6
RESOLUTION_HINT_M = 0.005
# The tilt counts once the tip is this far into the hole.
WEDGE_DEPTH_M = 0.005
SAMPLE_EVERY_STEPS = 20


def make_variant(contact, clearance_m, modulus_pa=HYDROELASTIC_MODULUS_PA):
    """A PegTask whose fixture and peg collide per `contact` ("point" or
    "hydroelastic") with `clearance_m` between peg and hole walls."""
    from pydrake.geometry import (AddCompliantHydroelasticProperties,
                                  AddRigidHydroelasticProperties, Box, ProximityProperties,
                                  Sphere)
    from pydrake.math import RigidTransform
    from pydrake.multibody.tree import SpatialInertia, UnitInertia

    from screwlfd_drake.tasks import peg
    from screwlfd_drake.tasks.shapes import add_box

    if contact not in ("point", "hydroelastic"):
        raise ValueError(f"contact model {contact!r}: point or hydroelastic")

    def with_hydro(props, compliant):
        out = ProximityProperties(props)
        if compliant:
            AddCompliantHydroelasticProperties(RESOLUTION_HINT_M, modulus_pa, out)
        else:
            AddRigidHydroelasticProperties(RESOLUTION_HINT_M, out)
        return out

    class PegVariant(peg.PegTask):
        def add_to_plant(self, plant, X_WO, props):
            hydro = contact == "hydroelastic"
            fixture_props = with_hydro(props, compliant=False) if hydro else props
            hole = plant.AddRigidBody("hole", plant.AddModelInstance("hole"), SpatialInertia(
                1.0, np.zeros(3), UnitInertia.SolidBox(.05, .05, .035)))
            plant.WeldFrames(plant.world_frame(), hole.body_frame(), X_WO)
            (ax, ay), depth, length = self.peg_section, self.hole_depth, self.peg_length
            ix, iy = ax + clearance_m, ay + clearance_m
            W, grey = peg.WALL, np.array([0.55, 0.55, 0.6, 1.0])
            for s in (1, -1):
                add_box(plant, hole, f"wall_x{s:+d}", (W, iy + 2 * W, depth),
                        (s * (ix + W) / 2, 0, -depth / 2), fixture_props, grey)
                add_box(plant, hole, f"wall_y{s:+d}", (ix, W, depth),
                        (0, s * (iy + W) / 2, -depth / 2), fixture_props, grey)
            add_box(plant, hole, "floor", (ix + 2 * W, iy + 2 * W, peg.FLOOR),
                    (0, 0, -depth - peg.FLOOR / 2), fixture_props, grey)
            body = plant.AddRigidBody("peg", plant.AddModelInstance("peg"), SpatialInertia(
                peg.PEG_MASS, np.zeros(3), UnitInertia.SolidBox(ax, ay, length)))
            add_box(plant, body, "peg", (ax, ay, length), (0, 0, 0), props,
                    np.array([0.85, 0.45, 0.1, 1.0]), collide=False)
            if hydro:
                plant.RegisterCollisionGeometry(body, RigidTransform(), Box(ax, ay, length),
                                                "peg", with_hydro(props, compliant=True))
            else:   # tasks/peg.py's sphere rows
                r, tip = peg.EDGE_RADIUS, self.tip_in_p
                for k, z in enumerate(np.linspace(tip - r, tip - depth - 0.003, 4)):
                    for sx, sy in ((1, 1), (1, -1), (-1, 1), (-1, -1)):
                        plant.RegisterCollisionGeometry(
                            body, RigidTransform([sx * (ax / 2 - r), sy * (ay / 2 - r), z]),
                            Sphere(r), f"edge_{sx:+d}{sy:+d}_{k}", props)
            self._peg, self._hole = body, hole

    return PegVariant()


def _tilt_deg(plant, plant_context):
    X_OP = plant.CalcRelativeTransform(plant_context, plant.GetBodyByName("hole").body_frame(),
                                       plant.GetBodyByName("peg").body_frame())
    # The peg's z (towards its tip) points down the hole, -z of O.
    return math.degrees(math.acos(min(1.0, -X_OP.rotation().matrix()[2, 2])))


def run_variant(contact, clearance_m, direction, seed, duration_s=None):
    """dict of one trial's figures on the variant fixture."""
    from screwlfd_drake.bench.trials import _experiment
    from screwlfd_drake.trial.diagram import build_diagram
    from screwlfd_drake.trial.result import judge_simulated
    from screwlfd_drake.trial.run import advance_until_skill_ends, start_simulated_trial
    from screwlfd_drake.trial.skill_source import learn_experiment_skill

    e = _experiment("peg", direction, quick=False)
    e.randomization_seed = seed
    if duration_s:
        e.simulation.duration_s = duration_s
    if contact == "hydroelastic":
        e.station.contact_model = "hydroelastic_with_fallback"
    task = make_variant(contact, clearance_m)
    skill = learn_experiment_skill(e)
    td = build_diagram(e, skill, task=task)
    simulator, judge, on_step = start_simulated_trial(td)
    sim = td.station.sim
    plant, steps, worst = sim.plant, [0], [0.0]

    def sampled(root_context):
        on_step(root_context)
        steps[0] += 1
        if steps[0] % SAMPLE_EVERY_STEPS == 0:
            pc = sim.plant_context(root_context)
            if task.depth(plant, pc) > WEDGE_DEPTH_M:
                worst[0] = max(worst[0], _tilt_deg(plant, pc))

    cpu0 = time.thread_time()
    wall = advance_until_skill_ends(simulator, td.controller, e.simulation.duration_s, sampled)
    cpu = time.thread_time() - cpu0
    context = simulator.get_context()
    result = judge_simulated(td, skill, context, wall, judge.released_clear)
    return {"success": result.success, "reason": result.reason, "sim_s": context.get_time(),
            "cpu_rtf": context.get_time() / cpu, "wall_rtf": context.get_time() / wall,
            "peak_force_N": result.peak_force_N, "max_tilt_deg": worst[0],
            "final_depth_mm": 1e3 * task.depth(plant, sim.plant_context(context))}


def _row(label, r):
    return (label, f"{'success' if r['success'] else 'failure'} ({r['reason']}), "
                   f"{r['sim_s']:.1f} s at {r['cpu_rtf']:.2f}x real time on CPU "
                   f"({r['wall_rtf']:.2f}x wall); peak {r['peak_force_N']:.1f} N; tilt once in "
                   f"<= {r['max_tilt_deg']:.2f} deg; final depth {r['final_depth_mm']:.1f} mm")


def run(quick=False):
    """Quick: forward only, fixture seed 1; else forward and reverse, seeds 1-3."""
    seeds = (1,) if quick else (1, 2, 3)
    directions = ("forward",) if quick else ("forward", "reverse")
    rows = []
    for clearance in CLEARANCES_M:
        for direction in directions:
            for seed in seeds:
                runs = {c: run_variant(c, clearance, direction, seed)
                        for c in ("point", "hydroelastic")}
                label = f"peg {direction}, clearance {clearance * 1e3:.1f} mm, seed {seed}"
                rows += [_row(f"{label}: {c}", r) for c, r in runs.items()]
                rows.append((f"{label}: hydroelastic vs point",
                             f"{runs['hydroelastic']['cpu_rtf'] / runs['point']['cpu_rtf']:.2f}"
                             " of the real-time factor on CPU"))
    return rows
