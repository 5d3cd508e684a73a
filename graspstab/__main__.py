"""``python -m graspstab``: see :mod:`graspstab.cli`."""

import sys

from .cli import main

sys.exit(main())
