"""`screwlfd diagram EXPERIMENT.yaml -o NAME.svg`: the trial's Diagram as Graphviz.

The .dot source is always written beside the image; the SVG (or PNG, by
the suffix) is rendered by Graphviz's `dot` program when it is installed.
Without `dot` the command says how to render the .dot and exits 1 (the
image asked for was not written).
"""

import shutil
import sys
import subprocess
import tempfile
from pathlib import Path

from screwlfd_drake.errors import UserError
from screwlfd_drake.trial.diagram import build_diagram
from screwlfd_drake.trial.scenario import load_experiment
from screwlfd_drake.trial.skill_source import learn_experiment_skill


def add_arguments(p):
    p.add_argument("experiment", help="experiment YAML")
    p.add_argument("-o", "--output", required=True, help="image to write (.svg or .png)")
    p.add_argument("--depth", type=int, default=2,
                   help="how many levels of sub-diagrams to expand (default 2)")


def render(dot_text, output: Path):
    """Writes output.dot and, if Graphviz is installed, the rendered image."""
    if output.suffix not in (".svg", ".png"):
        raise UserError(f"{output}: the image must end in .svg or .png")
    if not output.parent.exists():
        raise UserError(f"cannot write {output}: folder {output.parent} does not exist")
    dot_path = output.with_suffix(".dot")
    dot_path.write_text(dot_text)
    dot = shutil.which("dot")
    if dot is None:
        return dot_path, None
    with tempfile.NamedTemporaryFile(dir=output.parent, suffix=output.suffix, delete=False) as f:
        tmp = Path(f.name)
    try:
        subprocess.run([dot, f"-T{output.suffix[1:]}", str(dot_path), "-o", str(tmp)],
                       check=True, capture_output=True, text=True)
        tmp.chmod(0o644)  # a temporary file is private; the image is not
        tmp.replace(output)
    except subprocess.CalledProcessError as e:
        raise UserError(f"Graphviz failed on {dot_path}: {e.stderr.strip()}") from None
    finally:
        tmp.unlink(missing_ok=True)
    return dot_path, output


def render_hint(dot_path, output):
    """One line: how to get the image from the .dot without our help."""
    return (f"Graphviz's `dot` is not installed, so {output} was not drawn; render "
            f"{dot_path} with `dot -T{output.suffix[1:]} {dot_path} -o {output}` "
            "(`apt-get install graphviz`), or paste it into any Graphviz viewer")


def run(args):
    e = load_experiment(args.experiment)
    td = build_diagram(e, learn_experiment_skill(e))
    dot_path, image = render(td.diagram.GetGraphvizString(max_depth=args.depth), Path(args.output))
    print(f"wrote {dot_path}")
    if image is None:
        print(render_hint(dot_path, Path(args.output)), file=sys.stderr)
        return 1
    print(f"wrote {image}")
    return 0
