"""`screwlfd inspect SKILL`: print a skill's primitives as a table."""

import numpy as np
from screwlfd_drake.learning.skill import load_skill
from screwlfd_drake.display.units import progress_text


def add_arguments(p):
    p.add_argument("skill", metavar="SKILL", help="skill file (YAML) written by `screwlfd learn`")


def _vec(v, scale=1.0, digits=3):
    return "[" + ", ".join(f"{x * scale:+.{digits}f}" for x in v) + "]"


def primitive_table(skill):
    """The primitives as a fixed-width text table, numbered from 1 (axis unit
    vector, point mm, pitch mm/rad, demonstrated end mm or deg)."""
    head = ["#", "kind", "axis s", "point q (mm)", "pitch h (mm/rad)", "demonstrated theta_end",
            "duration (s)"]
    rows = []
    for i, p in enumerate(skill.primitives, start=1):
        if p.kind == "screw":
            rows.append([str(i), "screw", _vec(p.s), _vec(p.q, 1e3, 1), f"{p.h * 1e3:+.2f}",
                         f"{progress_text('screw', p.theta_end)} ({p.theta_end:.3f} rad)",
                         f"{p.duration_s:.2f}"])
        else:
            rows.append([str(i), "translation", _vec(p.s), "-", "inf",
                         progress_text("translation", p.theta_end), f"{p.duration_s:.2f}"])
    widths = [max(len(r[k]) for r in [head] + rows) for k in range(len(head))]
    fmt = "  ".join(f"{{:<{w}}}" for w in widths)
    lines = [fmt.format(*head), fmt.format(*["-" * w for w in widths])]
    lines += [fmt.format(*r) for r in rows]
    return "\n".join(lines)


def run(args):

    skill = load_skill(args.skill)
    prov = skill.provenance or {}
    src = prov.get("demonstration") or "?"
    print(f"skill from {src}: {len(skill.primitives)} primitive(s), "
          f"alignment needed: {'yes' if skill.needs_alignment else 'no'}")
    print(primitive_table(skill))
    for name, dmp in (("forward", skill.forward_dmp), ("reverse", skill.reverse_dmp)):
        if dmp is not None:
            print(f"{name} DMP: {dmp.n_basis} bases, {dmp.duration:.2f} s, "
                  f"{np.linalg.norm(dmp.goal_p - dmp.p0) * 1e3:.1f} mm start to goal")
    return 0
