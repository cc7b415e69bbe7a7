"""`screwlfd learn DEMO -o skill.yaml`: learn a forward+reverse skill from one demonstration."""

from pathlib import Path
from screwlfd_drake.demonstrations.demonstration import load_demonstration
from screwlfd_drake.learning.skill import learn, save_skill
from screwlfd_drake.commands.inspect import primitive_table

import numpy as np


def add_arguments(p):
    p.add_argument("demo", metavar="DEMO", help="demonstration file (.npz or .csv)")
    p.add_argument("-o", "--output", required=True, metavar="SKILL",
                   help="where to write the skill (YAML)")


def run(args):

    demo = load_demonstration(args.demo)
    skill = learn(demo, source=Path(args.demo).name)
    save_skill(skill, args.output)
    prov = skill.provenance
    # contact_samples index the demonstration as learned (resampled to the
    # control rate): printed in seconds and in the file's own samples.
    onset, end = prov["contact_samples"]
    t_on, t_end = onset / skill.sample_rate_hz, end / skill.sample_rate_hz
    i_on, i_end = (int(np.searchsorted(demo.t, demo.t[0] + x - 1e-9)) for x in (t_on, t_end))
    print(f"learned {len(skill.primitives)} primitive(s) from {args.demo} "
          f"({demo.num_samples} samples, contact {t_on:.3f}..{t_end:.3f} s "
          f"= samples {i_on}..{min(i_end, demo.num_samples)})")
    print(primitive_table(skill))
    total = sum(prov["learning_time_s"].values())
    print(f"alignment needed: {'yes' if skill.needs_alignment else 'no'} "
          f"(cosine {skill.alignment_cosine:.2f}); learning took {total:.2f} s")
    print(f"wrote {args.output}")
    return 0
