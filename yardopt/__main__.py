"""``python -m yardopt``: the console script's command line (``cli.main``)."""

import sys

from cli import main

sys.exit(main())
