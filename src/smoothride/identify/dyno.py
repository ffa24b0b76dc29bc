"""A dyno record as an identification problem: the orifice damper's force law (eq. 2.5 with its
asymmetry, Coulomb friction and blow-off, :func:`smoothride.solvers.packing.damper_force`, the
kernel's own equation) against the measured force, velocity by velocity."""

from __future__ import annotations

import numpy as np

from smoothride.errors import ParameterError
from smoothride.identify._model import CANDIDATE_ERRORS, candidate_cars
from smoothride.identify.fitting import Channel, Problem
from smoothride.identify.parameters import base_value, make_parameters
from smoothride.identify.records import DynoRecord

#: what a dyno record can fix: the orifice damper's force law
DYNO_PARAMETERS = ("damper.viscous_coefficient", "damper.bernoulli_coefficient", "damper.compression_factor",
                   "damper.rebound_factor", "damper.coulomb_friction", "blowoff.pressure", "blowoff.slope_ratio",
                   "damper.orifice_area", "damper.piston_area")


def dyno_force(damper, velocity):
    """The damper's steady force at ``velocity`` (valve shut): eq. 2.5 as the kernel computes it.

    Parameters
    ----------
    damper : OrificeDamper or InertialValveDamper
        The damper.
    velocity : array_like
        V, positive in compression [m/s].

    Returns
    -------
    ndarray
        Force, positive in compression [N].
    """
    from smoothride.solvers.packing import damper_force

    return damper_force(damper.orifice_damper, velocity)


def dyno_problem(record: DynoRecord, car, names, bounds=None) -> Problem:
    """The problem of fitting the damper coefficients ``names`` of ``car``'s damper to a dyno record.

    The residuals are measured minus modelled force over the record's rms force.  A blow-off
    pressure the damper has none of is searched by default between 0.05 and 1.5 times the largest
    measured force over the piston area.

    Parameters
    ----------
    record : DynoRecord
        The measurement.
    car : QuarterCar
        A car whose damper has the starting coefficients (its piston and orifice areas set m = A/Ac).
    names : sequence of str
        Coefficients to fit, of :data:`DYNO_PARAMETERS`.
    bounds : dict or None
        Name -> (low, high) [SI].

    Returns
    -------
    Problem
        Ready for :func:`~smoothride.identify.fitting.fit`.
    """
    names = tuple(names)
    bad = [n for n in names if n not in DYNO_PARAMETERS]
    if bad:
        raise ParameterError(f"fit_names {bad[0]}: a dyno record fixes the damper's force law only "
                             f"({', '.join(DYNO_PARAMETERS)})", parameter="fit_names")
    peak = float(np.max(np.abs(record.force)))
    parameters = make_parameters(car, names, bounds, scale=peak)
    v, f = record.velocity, record.force

    def predict(X):
        out = np.full((len(X), f.size), np.nan)
        for i, c in enumerate(candidate_cars(car, names, X)):
            if c is None:
                continue
            try:
                out[i] = dyno_force(c.damper, v)
            except CANDIDATE_ERRORS:
                continue
        return out

    start = np.array([np.nan if base_value(car, n) is None else base_value(car, n) for n in names], dtype=float)
    rms = max(float(np.sqrt(np.mean(f**2))), 1e-12)
    return Problem(parameters, predict, f.copy(), np.full(f.size, rms),
                   (Channel("force", "N", v, "velocity [m/s]"),), (f.size,), start)
