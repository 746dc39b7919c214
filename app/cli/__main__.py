"""``python -m app.cli``: the command line (as the ``shapemorph`` script)."""

import sys

from app.cli.entry import main

if __name__ == "__main__":
    sys.exit(main())
