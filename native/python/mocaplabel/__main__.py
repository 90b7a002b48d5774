"""python3 -m mocaplabel: the command-line labeler (see cli.py)."""

import sys

from .cli import main

sys.exit(main())
