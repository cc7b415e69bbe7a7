"""`python -m screwlfd_drake ...` is `screwlfd ...`."""

import sys

from screwlfd_drake.cli import main

sys.exit(main())
