"""``python -m spatial_designators``: the ``spatial-designators`` command line.

The same parser, commands and exit codes as the console script (:func:`.cli.main`); importing
this module does nothing, only running it as ``__main__`` runs the command.
"""

from __future__ import annotations

import sys

if __name__ == "__main__":
    from .cli import main

    sys.exit(main())
