"""What the benchmark measures on a run: comfort, road holding, travel, energy, and switching jerk.

One source: the kernels' ride measures (ISO 2631-1 a_w and VDV of the Wk-weighted acceleration,
the r.m.s. tyre load, travel and jerk, computed as the run goes; :class:`smoothride.response.Summary`),
read from the batch kernel's summary columns for a whole sweep (:func:`measures_of`) or from a
single run's summary (:func:`run_measures`).  The batch kernel equals the single run to the bit, so
both agree exactly.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import ClassVar

import numpy as np


@dataclass(frozen=True)
class Measures:
    """The benchmark's measures of one run (or their mean over seeds), SI.

    Attributes
    ----------
    comfort_weighted_rms : float
        ISO 2631-1 a_w, Wk-weighted r.m.s. body acceleration [m/s^2].
    vibration_dose_value : float
        ISO 2631-1 VDV of the body acceleration (Wk) [m/s^1.75].
    rms_jerk, peak_jerk : float
        Of the body [m/s^3].
    tire_load_ratio : float
        R.m.s. dynamic tyre load over the static load (m1 + m2) g [-].
    liftoff_fraction : float
        Share of the time the tyre is off the road [-].
    rms_travel, peak_travel : float
        Suspension travel y - x [m].
    energy_dissipated : float
        Energy the damper absorbed over the run [J].
    jerk_jump : float
        The largest change of body jerk from one integration step to the next [m/s^3]: where the
        damper's force rate jumps (a semi-active switch, a valve on its stop) this is the jump; on a
        smooth response it is of the order of the step times the jerk's rate.
    """

    comfort_weighted_rms: float
    vibration_dose_value: float
    rms_jerk: float
    peak_jerk: float
    tire_load_ratio: float
    liftoff_fraction: float
    rms_travel: float
    peak_travel: float
    energy_dissipated: float
    jerk_jump: float

    UNITS: ClassVar[dict[str, str]] = {
             "comfort_weighted_rms": "m/s^2", "vibration_dose_value": "m/s^1.75", "rms_jerk": "m/s^3",
             "peak_jerk": "m/s^3", "tire_load_ratio": "-", "liftoff_fraction": "-", "rms_travel": "m",
             "peak_travel": "m", "energy_dissipated": "J", "jerk_jump": "m/s^3"}

    def as_dict(self) -> dict[str, float]:
        """The measures as a plain dict.

        Returns
        -------
        dict of str to float
            Field -> value, in :attr:`UNITS`.
        """
        return asdict(self)


#: the measure names, in :class:`Measures` order
MEASURES = tuple(Measures.UNITS)


#: the :class:`~smoothride.response.Summary` field each measure is read from (the tyre load ratio
#: divides the r.m.s. dynamic tyre load by the static load)
SUMMARY_SOURCES = {
    "comfort_weighted_rms": "weighted_rms", "vibration_dose_value": "vibration_dose_value",
    "rms_jerk": "rms_jerk", "peak_jerk": "peak_jerk", "tire_load_ratio": "rms_dynamic_tire_load",
    "liftoff_fraction": "liftoff_fraction", "rms_travel": "rms_travel", "peak_travel": "peak_travel",
    "energy_dissipated": "damper_energy", "jerk_jump": "jerk_jump",
}


def measures_of(columns: dict, car) -> np.ndarray:
    """The measures of each case from the batch kernel's summary columns.

    Parameters
    ----------
    columns : dict of str to ndarray
        Summary columns of the cases, at least the values of :data:`SUMMARY_SOURCES`
        (:func:`smoothride.batch.run_rows`) [each in ``Summary.UNITS``].
    car : QuarterCar
        Any of the cars (they share the static tyre load).

    Returns
    -------
    ndarray
        Shape (n, len(MEASURES)), columns in :data:`MEASURES` order [their :attr:`Measures.UNITS`].
    """
    out = np.column_stack([np.asarray(columns[SUMMARY_SOURCES[m]], dtype=float) for m in MEASURES])
    out[:, MEASURES.index("tire_load_ratio")] /= car.static_tire_load
    return out


def run_measures(response, car) -> Measures:
    """:class:`Measures` of one quarter-car run, from its summary (the kernel's ride measures).

    Parameters
    ----------
    response : Response
        The run (:func:`smoothride.simulation.simulate`), every step recorded.
    car : QuarterCar
        The car that ran (its static tyre load).

    Returns
    -------
    Measures
        Its comfort, road holding, travel and energy.
    """
    columns = {field: np.array([value]) for field, value in response.summary().as_dict().items()}
    return Measures(*map(float, measures_of(columns, car)[0]))


def finite_or_inf(values: np.ndarray) -> np.ndarray:
    """``values`` with NaN replaced by +inf, so that a diverged case is never on a front.

    Parameters
    ----------
    values : ndarray
        Objectives [any unit].

    Returns
    -------
    ndarray
        A copy, NaN -> inf [the unit of ``values``].
    """
    out = np.array(values, dtype=float)
    out[~np.isfinite(out)] = math.inf
    return out
