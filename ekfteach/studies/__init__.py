"""Studies beyond the handout: simulated runs, consistency (NEES, NIS), linearisation, the
three filters compared, Monte Carlo standard errors."""
