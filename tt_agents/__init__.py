"""Drop-in driving agents behind one CARLA-leaderboard-style agent API (autopilot, roach, tcp, thinktwice).

The agent API and the agents arrive with the leaderboard, teacher and student issues.
"""
