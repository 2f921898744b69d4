"""``python -m tt_cli`` = ``thinktwice``."""

import sys

from tt_cli.main import main

sys.exit(main())
