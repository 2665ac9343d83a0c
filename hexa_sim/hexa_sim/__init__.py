"""Simulated Hexa plant: the PyBullet multibody robot, its motors, F/T sensor and surfaces, and the motor model."""
