"""``python -m swarmmap.cli``."""

import sys

from swarmmap.cli import main

sys.exit(main())
