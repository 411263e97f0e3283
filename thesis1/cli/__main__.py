"""``python -m thesis1.cli``: the ``thesis1`` command."""

import sys

from . import main

sys.exit(main())
