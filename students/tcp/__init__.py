"""TCP (Wu et al. 2022), the baseline student of SPEC §8: model, losses, closed-loop agent."""
