"""Designing inertial-valve dampers: the thesis's equations, its closed form, the valve-frequency
laws (eq. 2.14 and its refit), and design by simulation."""
