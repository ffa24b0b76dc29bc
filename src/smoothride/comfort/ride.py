"""Ride comfort of simulated runs on real roads: the comfort, road-holding and packaging metrics of
a response, and the comparison of several dampers on one road (the roads are in :mod:`smoothride.roads`)."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import ClassVar

import numpy as np

from smoothride.comfort.iso2631 import evaluate_vibration
from smoothride.errors import ParameterError
from smoothride.roads.registry import RoadAtSpeed


@dataclass(frozen=True)
class RideMetrics:
    """Comfort, road holding and packaging of one run (SI).

    ``weighted_rms``, ``vibration_dose_value``, ``maximum_transient_vibration_value``,
    ``crest_factor`` are ISO 2631-1 (Wk) of the body acceleration; ``peak_jerk``, ``rms_jerk`` of
    the body; ``rms_dynamic_tire_load`` [N] and ``liftoff_fraction`` (share of time with no tire
    force) for road holding; ``peak_travel``, ``rms_travel`` [m] of the suspension.

    Attributes
    ----------
    weighted_rms : float
        ISO 2631-1 a_w (Wk) of the body acceleration [m/s^2].
    vibration_dose_value : float
        VDV of the body acceleration [m/s^1.75].
    maximum_transient_vibration_value : float
        MTVV of the body acceleration [m/s^2].
    crest_factor : float
        Crest factor [-].
    comfort : tuple of str
        ISO 2631-1 Annex C reactions to a_w.
    peak_jerk, rms_jerk : float
        Of the body [m/s^3].
    rms_dynamic_tire_load : float
        R.m.s. of the tire force about its static value [N].
    liftoff_fraction : float
        Share of the time with no tire force [-].
    peak_travel, rms_travel : float
        Of the suspension [m].
    """

    weighted_rms: float
    vibration_dose_value: float
    maximum_transient_vibration_value: float
    crest_factor: float
    comfort: tuple
    peak_jerk: float
    rms_jerk: float
    rms_dynamic_tire_load: float
    liftoff_fraction: float
    peak_travel: float
    rms_travel: float

    UNITS: ClassVar[dict[str, str]] = {
        "weighted_rms": "m/s^2", "vibration_dose_value": "m/s^1.75", "maximum_transient_vibration_value": "m/s^2",
        "crest_factor": "", "comfort": "", "peak_jerk": "m/s^3", "rms_jerk": "m/s^3",
        "rms_dynamic_tire_load": "N", "liftoff_fraction": "", "peak_travel": "m", "rms_travel": "m"}

    def as_dict(self) -> dict:
        """The fields as a plain dict (for JSON).

        Returns
        -------
        dict
            Field name -> value, in the units above.
        """
        return asdict(self)


def ride_metrics(response, static_tire_load: float) -> RideMetrics:
    """:class:`RideMetrics` of a quarter-car :class:`~smoothride.response.Response`.

    Parameters
    ----------
    response : Response
        A quarter-car run.
    static_tire_load : float
        The tire's static load, (m1 + m2) g [N].

    Returns
    -------
    RideMetrics
        Its comfort, road holding and packaging.
    """
    t = response.time
    fs = 1.0 / float(np.median(np.diff(t)))
    iso = evaluate_vibration(response["body_acceleration"], fs)
    jerk = response["body_jerk"]
    travel = response["suspension_travel"]
    tire = response["tire_force"]
    return RideMetrics(
        weighted_rms=iso.weighted_rms, vibration_dose_value=iso.vibration_dose_value,
        maximum_transient_vibration_value=iso.maximum_transient_vibration_value, crest_factor=iso.crest_factor,
        comfort=iso.comfort, peak_jerk=float(np.max(np.abs(jerk))), rms_jerk=float(math.sqrt(np.mean(jerk**2))),
        rms_dynamic_tire_load=float(math.sqrt(np.mean((tire - static_tire_load) ** 2))),
        liftoff_fraction=float(np.mean(tire <= 0.0)), peak_travel=float(np.max(np.abs(travel))),
        rms_travel=float(math.sqrt(np.mean(travel**2))),
    )


def vehicle_ride_metrics(response, vehicle) -> RideMetrics:
    """:class:`RideMetrics` of a rigid-body vehicle run: comfort from the heave at the centre of
    gravity; road holding and travel as the worst corner (RMS tire load, lift-off, travel).

    Parameters
    ----------
    response : VehicleResponse
        A rigid-body vehicle run.
    vehicle : RigidBodyVehicle
        The vehicle that ran (its corners and static loads).

    Returns
    -------
    RideMetrics
        Its comfort, road holding and packaging (worst corner).
    """
    t = response.time
    fs = 1.0 / float(np.median(np.diff(t)))
    iso = evaluate_vibration(response["heave_acceleration"], fs)
    jerk = response["heave_jerk"]
    loads = vehicle.static_body_loads()
    tire_rms, lift, peak, rms = [], [], [], []
    for c, load in zip(vehicle.corners, loads):
        tire = response[f"{c.name}.tire_force"]
        tire_rms.append(math.sqrt(np.mean((tire - load - c.unsprung_mass * vehicle.gravity) ** 2)))
        lift.append(float(np.mean(tire <= 0.0)))
        u = response["heave_displacement"] + c.longitudinal * response["pitch"] + c.lateral * response["roll"]
        travel = response[f"{c.name}.wheel_displacement"] - u
        peak.append(float(np.max(np.abs(travel))))
        rms.append(math.sqrt(np.mean(travel**2)))
    return RideMetrics(
        weighted_rms=iso.weighted_rms, vibration_dose_value=iso.vibration_dose_value,
        maximum_transient_vibration_value=iso.maximum_transient_vibration_value, crest_factor=iso.crest_factor,
        comfort=iso.comfort, peak_jerk=float(np.max(np.abs(jerk))), rms_jerk=float(math.sqrt(np.mean(jerk**2))),
        rms_dynamic_tire_load=max(tire_rms), liftoff_fraction=max(lift), peak_travel=max(peak), rms_travel=max(rms))


#: the vehicle models ``compare`` drives
RIDE_MODELS = ("quarter", "full")


def compare_dampers(cars: dict, road: RoadAtSpeed, speed: float, duration: float, seed: int = 0,
                    model: str = "quarter", track_correlation: float = 0.0, progress=None,
                    vehicle_name: str = "") -> tuple[dict, dict]:
    """Every car on the same road, the tire free to leave it: the documented comparison and the runs.

    Parameters
    ----------
    cars : dict of str to QuarterCar
        The quarter cars (with ``model="full"``, their dampers go on the thesis's full car).
    road : ISO8608Road, BumpRoad, WashboardRoad or ProfileRoad
        The road (:data:`smoothride.roads.registry.RoadAtSpeed`), met at ``speed`` for ``duration``.
    speed : float
        Vehicle speed [m/s].
    duration : float
        Simulated time [s].
    seed : int
        Seed of the random road.
    model : {"quarter", "full"}
        The quarter car, or the 7-degree-of-freedom full car on independent left and right ISO 8608
        tracks (correlated by ``track_correlation``), comfort taken at the centre of gravity.
    track_correlation : float
        Correlation of the left and right tracks [-].
    progress : callable or None
        Called with each car's name when it is done.
    vehicle_name : str
        Where the vehicle comes from (a file name, or the thesis car), for the report.

    Returns
    -------
    doc : dict
        ``road`` (its spec, ``iso8608:C``), ``model``, ``vehicle`` (``name`` and the quarter car's masses [kg]
        and rates [N/m]), ``speed_m_s``, ``duration_s``, ``seed``, ``units`` and, per damper, its
        :class:`RideMetrics` under ``dampers``.
    responses : dict
        The runs, by name.
    """
    from dataclasses import replace

    from smoothride.roads.iso8608 import ISO8608Road
    from smoothride.simulation import simulate
    from smoothride.thesis import presets

    if model not in RIDE_MODELS:
        raise ParameterError(f"model = {model!r} must be one of {', '.join(RIDE_MODELS)}")
    if model == "full" and isinstance(road, ISO8608Road):
        profile, right = road.tracks(speed, duration, seed, track_correlation)
    else:
        profile, right = road.profile(speed, duration, seed), None
    results, responses = {}, {}
    for name, car in cars.items():
        if model == "full":
            full = presets.thesis_full_car(car.damper)
            full = replace(full, corners=tuple(replace(c, tire_can_lift=True) for c in full.corners))
            responses[name] = simulate(full, profile, duration, label=name, speed=speed, right_road=right)
            results[name] = vehicle_ride_metrics(responses[name], full)
        else:
            lifting = replace(car, tire_can_lift=True)
            responses[name] = simulate(lifting, profile, duration, label=name)
            results[name] = ride_metrics(responses[name], lifting.static_tire_load)
        if progress is not None:
            progress(name)
    first = next(iter(cars.values()))
    vehicle = {"name": vehicle_name or "the thesis's medium car (Chapter II)",
               **{k: getattr(first, k) for k in ("sprung_mass", "unsprung_mass", "suspension_rate", "tire_rate")}}
    doc = {"road": road.spec, "model": model, "vehicle": vehicle, "speed_m_s": speed, "duration_s": duration,
           "seed": seed,
           "units": RideMetrics.UNITS, "dampers": {name: r.as_dict() for name, r in results.items()}}
    return doc, responses
