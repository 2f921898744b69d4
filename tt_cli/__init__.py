"""The ``thinktwice`` command line: the one module at the top of the import graph.

Every other package (simulation core → envs → agent API → leaderboard → agents / teacher / students)
is importable without it; :mod:`tt_cli.main` knows every subcommand and wires them together.
"""
