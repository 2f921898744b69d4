"""``python -m tt_cli`` = ``thinktwice``."""

from tt_cli.main import app

app()
