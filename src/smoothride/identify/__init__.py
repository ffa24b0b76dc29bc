"""Identification: fit the model's parameters to measurements (``smoothride identify``).

- :mod:`~smoothride.identify.records`: the three kinds of measurement file (a response record, a
  dyno record, a table of runs), told by their headers;
- :mod:`~smoothride.identify.parameters`: the parameters ``--fit`` may name, their bounds, and
  how they are set on a car;
- :mod:`~smoothride.identify.history`, :mod:`~smoothride.identify.dyno`,
  :mod:`~smoothride.identify.runs`: each kind as a batched least-squares problem;
- :mod:`~smoothride.identify.fitting`: global start, least squares, intervals, bootstrap,
  identifiability;
- :mod:`~smoothride.identify.api`: :func:`identify`, the one entry point.

The thesis's lab valve, identified from Tables 1-2, is :mod:`smoothride.thesis.lab_rig`.
"""

from smoothride.identify.api import identify, record_car
from smoothride.identify.fitting import Identification, Problem, fit
from smoothride.identify.records import DynoRecord, ResponseRecord, Run, RunsTable, read_record

__all__ = [
           "DynoRecord",
           "Identification",
           "Problem",
           "ResponseRecord",
           "Run",
           "RunsTable",
           "fit",
           "identify",
           "read_record",
           "record_car",
]
