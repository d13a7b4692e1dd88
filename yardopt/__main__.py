"""``python -m yardopt``: the command line (:mod:`yardopt.commands`)."""

import sys

from yardopt.commands import main

sys.exit(main())
