"""Controllers of the Hexa robot: PID position loops, impedance and ILC, the hybrid supervisor."""
