"""What the benchmark measures on a run: comfort, road holding, travel, energy, and switching jerk.

Two sources, one meaning: the batch kernel's summary columns (:func:`proxies_of`: metrics only, no
histories; the tuning sweep's screen) and a run's time histories (:func:`run_measures`: ISO 2631-1
a_w and VDV need the Wk-filtered acceleration, the r.m.s. tyre load and travel need the samples).
The batch kernel equals the single run to the bit, so the measures both give agree exactly.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import ClassVar

import numpy as np

from smoothride.comfort.ride import ride_metrics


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


def run_measures(response, car) -> Measures:
    """:class:`Measures` of one quarter-car run with its time histories.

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
    ride = ride_metrics(response, car.static_tire_load)
    jerk = response["body_jerk"]
    return Measures(
        comfort_weighted_rms=ride.weighted_rms, vibration_dose_value=ride.vibration_dose_value,
        rms_jerk=ride.rms_jerk, peak_jerk=ride.peak_jerk,
        tire_load_ratio=ride.rms_dynamic_tire_load / car.static_tire_load, liftoff_fraction=ride.liftoff_fraction,
        rms_travel=ride.rms_travel, peak_travel=ride.peak_travel,
        energy_dissipated=float(response["damper_energy"][-1]),
        jerk_jump=float(np.max(np.abs(np.diff(jerk)))) if jerk.size > 1 else 0.0,
    )


def mean_and_spread(runs: list[Measures]) -> tuple[Measures, Measures]:
    """The mean of ``runs`` (one per seed) and their spread, the sample standard deviation (0 for one run).

    Parameters
    ----------
    runs : list of Measures
        The same case on each seed.

    Returns
    -------
    mean, spread : Measures
        Field by field, in the fields' units.
    """
    table = np.array([[getattr(r, f) for f in MEASURES] for r in runs], dtype=float)
    mean = table.mean(axis=0)
    spread = table.std(axis=0, ddof=1) if len(runs) > 1 else np.zeros(len(MEASURES))
    return Measures(*map(float, mean)), Measures(*map(float, spread))


#: the batch kernel's screening proxies, per case: comfort, road holding, travel
PROXIES = ("rms_acceleration", "peak_tire_load_ratio", "peak_travel")


#: the batch kernel's summary fields the proxies come from (:func:`proxies_of`)
PROXY_FIELDS = ("rms_acceleration", "peak_dynamic_tire_force", "peak_suspension_travel")


def proxies_of(columns: dict, car) -> np.ndarray:
    """The batch kernel's screening measures of each case: r.m.s. body acceleration [m/s^2] (a_w's
    unweighted cousin), peak dynamic tyre load over the static load [-] (the batch kernel keeps no
    r.m.s. tyre load) and peak travel [m].

    Parameters
    ----------
    columns : dict of str to ndarray
        Summary columns of the cases, at least :data:`PROXY_FIELDS` [m/s^2, N, m]
        (:func:`smoothride.batch.run_rows`).
    car : QuarterCar
        Any of the cars (they share the static tyre load).

    Returns
    -------
    ndarray
        Shape (n, 3), columns :data:`PROXIES` [m/s^2, -, m].
    """
    load = car.static_tire_load
    return np.column_stack([np.asarray(columns["rms_acceleration"], dtype=float),
                            np.asarray(columns["peak_dynamic_tire_force"], dtype=float) / load,
                            np.asarray(columns["peak_suspension_travel"], dtype=float)])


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
