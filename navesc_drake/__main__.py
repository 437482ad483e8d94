"""``python -m navesc_drake`` is the ``navesc`` command."""

import sys

from .app.cli import main

sys.exit(main())
