"""The Roach-like privileged teacher trained with stable-baselines3 PPO (arrives with the teacher issue)."""
