"""`screwlfd learn DEMO -o skill.yaml`: learn a forward+reverse skill from one demonstration."""

from pathlib import Path
from screwlfd_drake.demonstrations.demonstration import load_demonstration
from screwlfd_drake.learning.skill import learn, save_skill
from screwlfd_drake.commands.inspect import primitive_table


def add_arguments(p):
    p.add_argument("demo", metavar="DEMO", help="demonstration file (.npz or .csv)")
    p.add_argument("-o", "--output", required=True, metavar="SKILL",
                   help="where to write the skill (YAML)")


def run(args):

    demo = load_demonstration(args.demo)
    skill = learn(demo, source=Path(args.demo).name)
    save_skill(skill, args.output)
    prov = skill.provenance
    onset, end = prov["contact_samples"]
    print(f"learned {len(skill.primitives)} primitive(s) from {args.demo} "
          f"({demo.num_samples} samples, contact {onset}..{end})")
    print(primitive_table(skill))
    total = sum(prov["learning_time_s"].values())
    print(f"alignment needed: {'yes' if skill.needs_alignment else 'no'} "
          f"(cosine {skill.alignment_cosine:.2f}); learning took {total:.2f} s")
    print(f"wrote {args.output}")
    return 0
