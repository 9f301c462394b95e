"""Allow ``python -m aajet``."""

import sys

from aajet.cli import main

sys.exit(main())
