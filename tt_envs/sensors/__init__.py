"""Sensors of the simulated ego vehicle (privileged BEV, ...)."""
