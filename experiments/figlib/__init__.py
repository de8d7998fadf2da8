"""The parts of experiments/figures.py: reading run directories and grouping them (runs),
statistics (stats), learning-curve figures (curves), D's samples (rewards), D along episodes
(episodes), success against the number of demos (demos), the goal probe (probe), refits of D
(refits) and the paper's claims (claims)."""
