"""The designer: ``smoothride design`` as a workflow on top of the design equations.

The thesis's design equations, sizing, closed form, procedure and laws are :mod:`smoothride.design`,
pure functions low in the package; this floor runs them against simulation:

- :mod:`~smoothride.designer.comparison`: the designed damper against conventional ones on the
  thesis's inputs (the design step, the lab's ramp, sines), and the checks of the design;
- :mod:`~smoothride.designer.optimize`: design by full simulation and optimisation (beyond the
  thesis), every candidate on the batch kernel;
- :mod:`~smoothride.designer.job`: the whole ``smoothride design`` as one library call.
"""
