"""``python -m runner``: see :mod:`runner.cli`."""

import sys

from .cli import main

sys.exit(main())
