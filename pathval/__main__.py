"""``python -m pathval``: the command line (:func:`pathval.cli.main`)."""

import sys

from .cli import main

sys.exit(main())
