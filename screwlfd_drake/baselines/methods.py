"""The segmentation methods by name: ours and the paper's baselines.

Each is `segment_demonstration(demo) -> Segmentation` of its module; the
command line, the evaluation and the tests look them up here.
"""

import importlib

from screwlfd_drake.errors import UserError

SEGMENTATION_METHODS = {
    "ours": "screwlfd_drake.learning.segmentation:segment_demonstration",
    "hgs": "screwlfd_drake.baselines.segmentation_hgs:segment_demonstration",
    "kts": "screwlfd_drake.baselines.segmentation_kts:segment_demonstration",
    "awe": "screwlfd_drake.baselines.segmentation_awe:segment_demonstration",
}
METHODS = tuple(SEGMENTATION_METHODS)


def segmentation_method(name):
    """The segment_demonstration function registered under `name`."""
    if name not in SEGMENTATION_METHODS:
        raise UserError(f"unknown segmentation method {name!r} (known: {', '.join(METHODS)})")
    module, function = SEGMENTATION_METHODS[name].split(":")
    return getattr(importlib.import_module(module), function)
