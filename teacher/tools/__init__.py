"""Tools over trained checkpoints and run folders: ``select`` (re-score the best few on the long
validation suite), ``ship`` (into the package with provenance), ``diagnose`` (collision / stall
forensics with the expert riding along), ``curves`` (a run's evaluations and PPO log as text)."""
