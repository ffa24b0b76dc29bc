"""Designing inertial-valve dampers: the thesis's equations, sizing, closed form, design procedure
and valve-frequency laws (eq. 2.14 and its refit), as pure functions on the models (the design
workflow that runs them against simulation is :mod:`smoothride.designer`)."""
