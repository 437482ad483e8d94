"""``python -m navesc_drake`` is the ``navesc`` command."""

import sys

from .app.cli import main

if __name__ == "__main__":
    sys.exit(main())
