"""Offline experiments on the simulated robot: the in-process closed loop of the sim graph and what runs on it."""
