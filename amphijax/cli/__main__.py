"""``python -m amphijax.cli``: the ``amphijax`` command."""

import sys

from . import main

sys.exit(main())
