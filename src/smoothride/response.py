"""The result of a simulation: time, named signals, and the summary metrics.

Every simulation returns a :class:`TimeResponse`: :class:`Response` for a quarter car,
:class:`VehicleResponse` for a half or full car.  Both have ``time``, ``signals`` (by name),
``label``, ``info``, :meth:`~TimeResponse.summary`, :meth:`~TimeResponse.to_pandas`,
:meth:`~TimeResponse.to_csv` and :meth:`~TimeResponse.plot`.  All signals are SI.  Jerk is the
analytic time derivative of the body's acceleration (eq. 2.9 generalised);
:meth:`Response.with_finite_difference_jerk` gives the thesis's backward-difference jerk instead.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass, field, fields, replace
from typing import ClassVar

import numpy as np

from smoothride.kernel import layout as L
from smoothride.signals import SIGNAL_UNITS, vehicle_signal_unit
from smoothride.weighting import WK


@dataclass(frozen=True)
class Summary:
    """Scalar results of one run, SI (see ``UNITS``).  NaN where a field does not apply.

    Attributes
    ----------
    overshoot_percent : float
        (extreme x - z_final) / z_final x 100 for inputs that end at a height (step, ramp),
        the extreme being max x above a positive z_final and min x below a negative one [%].
    max_acceleration, min_acceleration : float
        Extreme body acceleration [m/s^2].
    t_max_acceleration, t_min_acceleration : float
        When they occur [s].
    max_jerk, min_jerk : float
        Extreme body jerk [m/s^3].
    t_max_jerk, t_min_jerk : float
        When they occur [s].
    peak_acceleration, peak_jerk : float
        Largest magnitude of the body's acceleration [m/s^2] and jerk [m/s^3]: every command uses
        ``peak_*`` for these unsigned peaks and ``max_*`` / ``min_*`` for the signed extremes.
    rms_acceleration, rms_jerk : float
        Root mean square over the measured samples [m/s^2], [m/s^3].
    peak_suspension_travel : float
        max |y - x| [m].
    peak_dynamic_tire_force : float
        max |tire force - static load| [N].
    damper_energy : float
        Energy absorbed by the damper over the run [J].
    max_valve_opening : float
        Largest opening of the (upward) valve [m]; NaN without a valve.
    max_valve_opening_fraction : float
        The same over r_max [-].
    weighted_rms : float
        ISO 2631-1's a_w: r.m.s. of the Wk-weighted body acceleration over the measured samples
        (eq. 1) [m/s^2].
    vibration_dose_value : float
        VDV = (sum a_w^4 dt)^(1/4) over the measured samples (clause 6.3.2) [m/s^1.75].
    maximum_transient_vibration_value : float
        MTVV: the largest running r.m.s. of a_w over 1 s windows inside the measured samples
        (clause 6.3.1, linear integration); NaN where they span less than a window [m/s^2].
    crest_factor : float
        max |a_w| / a_w over the measured samples (clause 6.2) [-].
    rms_dynamic_tire_load : float
        R.m.s. of the tire force less the static load over the measured samples [N].
    peak_dynamic_tire_load : float
        Its largest magnitude over the measured samples [N].
    liftoff_fraction : float
        The share of the measured samples with the total tire force at or below zero [-].
    rms_travel, peak_travel : float
        R.m.s. and largest magnitude of the suspension travel y - x over the measured samples [m].
    jerk_jump : float
        The largest change of body jerk from one sample to the next into a measured sample: where
        the damper's force rate jumps (a semi-active switch, a valve on its stop) this is the jump;
        on a smooth response it is of the order of the step times the jerk's rate [m/s^3].
    liftoff : bool
        Whether the total tire force reached zero: the wheel left the road (with
        ``tire_can_lift``) or would have (a tire that can pull went into tension).

    Notes
    -----
    The measured samples are all of a run's unless the run was measured from a later time
    (``measure_from``, a settling time skipped); the extremes and their times, the overshoot,
    the peak travel and tire force, the energy and the valve's opening are of the whole run.
    """

    overshoot_percent: float
    max_acceleration: float
    t_max_acceleration: float
    min_acceleration: float
    t_min_acceleration: float
    max_jerk: float
    t_max_jerk: float
    min_jerk: float
    t_min_jerk: float
    peak_acceleration: float
    peak_jerk: float
    rms_acceleration: float
    rms_jerk: float
    peak_suspension_travel: float
    peak_dynamic_tire_force: float
    damper_energy: float
    max_valve_opening: float
    max_valve_opening_fraction: float
    weighted_rms: float
    vibration_dose_value: float
    maximum_transient_vibration_value: float
    crest_factor: float
    rms_dynamic_tire_load: float
    peak_dynamic_tire_load: float
    liftoff_fraction: float
    rms_travel: float
    peak_travel: float
    jerk_jump: float
    liftoff: bool

    UNITS: ClassVar[dict[str, str]] = {
        "overshoot_percent": "%",
        "max_acceleration": "m/s^2",
        "t_max_acceleration": "s",
        "min_acceleration": "m/s^2",
        "t_min_acceleration": "s",
        "max_jerk": "m/s^3",
        "t_max_jerk": "s",
        "min_jerk": "m/s^3",
        "t_min_jerk": "s",
        "peak_acceleration": "m/s^2",
        "peak_jerk": "m/s^3",
        "rms_acceleration": "m/s^2",
        "rms_jerk": "m/s^3",
        "peak_suspension_travel": "m",
        "peak_dynamic_tire_force": "N",
        "damper_energy": "J",
        "max_valve_opening": "m",
        "max_valve_opening_fraction": "",
        "weighted_rms": "m/s^2",
        "vibration_dose_value": "m/s^1.75",
        "maximum_transient_vibration_value": "m/s^2",
        "crest_factor": "",
        "rms_dynamic_tire_load": "N",
        "peak_dynamic_tire_load": "N",
        "liftoff_fraction": "",
        "rms_travel": "m",
        "peak_travel": "m",
        "jerk_jump": "m/s^3",
        "liftoff": "",
    }

    @classmethod
    def from_metrics(cls, met, final_road_height: float, valve_travel: float | None) -> Summary:
        """Build from the kernel's metric vector (``kernel.quarter_car.M_*``; array or list).

        Parameters
        ----------
        met : array_like
            One row of the kernel's metrics, shape (N_METRICS,), each in its SI unit [as
            :mod:`smoothride.kernel.layout` lists them].
        final_road_height : float
            The road's final height, the overshoot's reference [m]; NaN or 0 for none.
        valve_travel : float or None
            r_max of the valve [m]; ``None`` without a valve.

        Returns
        -------
        Summary
            The run's scalar results.
        """
        travel = math.nan if valve_travel is None else valve_travel
        return cls.many_from_metrics(np.asarray(met, dtype=float)[None, :], final_road_height, np.array([travel]))[0]

    @classmethod
    def many_from_metrics(cls, met: np.ndarray, final_road_height: float, valve_travel: np.ndarray) -> list[Summary]:
        """One summary per row of the kernel's metrics ``met`` (shape ``(n, N_METRICS)``).

        ``final_road_height`` [m] is the road's final height (the overshoot's reference);
        ``valve_travel`` [m] holds each case's r_max, NaN (or 0) for a case without a valve.

        Parameters
        ----------
        met : ndarray
            The kernel's metrics, shape (n, N_METRICS), each column in its SI unit [as
            :mod:`smoothride.kernel.layout` lists them].
        final_road_height : float
            The road's final height [m].
        valve_travel : ndarray
            Each case's r_max [m], NaN or 0 without a valve.

        Returns
        -------
        list of Summary
            One per row.
        """
        col = cls.columns_from_metrics(met, final_road_height, valve_travel)
        names = [f.name for f in fields(cls)]
        columns = [col[name].tolist() for name in names[:-1]]  # Python floats; liftoff last
        liftoff = col["liftoff"].tolist()
        # filled in directly: a frozen dataclass's __init__ sets each of its 17 fields through
        # object.__setattr__, which made building the summaries a tenth of a batch's time
        summaries = []
        for row in zip(*columns, liftoff, strict=True):
            summary = object.__new__(cls)
            summary.__dict__.update(zip(names, row))
            summaries.append(summary)
        return summaries

    @classmethod
    def columns_from_metrics(cls, met: np.ndarray, final_road_height: float,
                             valve_travel: np.ndarray) -> dict[str, np.ndarray]:
        """Every summary field of each row of the kernel's metrics ``met``, as columns.

        The columns of :meth:`many_from_metrics`' summaries (the one place they are derived),
        without making a summary per row.

        Parameters
        ----------
        met : ndarray
            The kernel's metrics, shape (n, N_METRICS), each column in its SI unit [as
            :mod:`smoothride.kernel.layout` lists them].
        final_road_height : float
            The road's final height [m].
        valve_travel : ndarray
            Each case's r_max [m], NaN or 0 without a valve.

        Returns
        -------
        dict of str to ndarray
            Field name -> shape (n,) column, in the field order and the units of ``UNITS``
            (``liftoff`` bool).
        """
        n = met[:, L.M_N_SAMPLES]
        col = {name: met[:, i] for name, i in _METRIC_COLUMNS.items()}
        if math.isfinite(final_road_height) and final_road_height != 0.0:
            extreme = met[:, L.M_MAX_X] if final_road_height > 0.0 else met[:, L.M_MIN_X]
            col["overshoot_percent"] = (extreme - final_road_height) / final_road_height * 100.0
        else:
            col["overshoot_percent"] = np.full(len(met), math.nan)
        col["peak_acceleration"] = np.maximum(np.abs(col["max_acceleration"]), np.abs(col["min_acceleration"]))
        col["peak_jerk"] = np.maximum(np.abs(col["max_jerk"]), np.abs(col["min_jerk"]))
        with np.errstate(divide="ignore", invalid="ignore"):  # no measured sample: NaN
            col["rms_acceleration"] = np.sqrt(met[:, L.M_SUM_ACC2] / n)
            col["rms_jerk"] = np.sqrt(met[:, L.M_SUM_JERK2] / n)
            col.update(_ride_columns(met, n))
        travel = np.asarray(valve_travel, dtype=float)
        has_valve = np.isfinite(travel) & (travel != 0.0)
        col["max_valve_opening"] = np.where(has_valve, met[:, L.M_MAX_R1], math.nan)
        col["max_valve_opening_fraction"] = np.where(
            has_valve, met[:, L.M_MAX_R1] / np.where(has_valve, travel, 1.0), math.nan)
        col["liftoff"] = met[:, L.M_LIFTOFF] > 0.0
        return {f.name: col[f.name] for f in fields(cls)}

    def as_dict(self) -> dict[str, float | bool]:
        """Field name to value, SI.

        Returns
        -------
        dict of str to float or bool
            Every field, in the units of ``UNITS``.
        """
        return {f.name: getattr(self, f.name) for f in fields(self)}


def _ride_columns(met: np.ndarray, n: np.ndarray) -> dict[str, np.ndarray]:
    """The ride measures of metric rows ``met`` over their ``n`` measured samples (ISO 2631-1's
    a_w, VDV, MTVV and crest factor; tire load; travel), in ``Summary.UNITS``' units."""
    aw = np.sqrt(met[:, L.M_SUM_AW2] / n)
    window = met[:, L.M_RUN_WINDOW]
    run_max = met[:, L.M_RUN_MAX]
    return {
        "weighted_rms": aw,
        "vibration_dose_value": (met[:, L.M_SUM_AW4] * met[:, L.M_DT]) ** 0.25,
        "maximum_transient_vibration_value": np.where(np.isfinite(run_max), np.sqrt(run_max / window), math.nan),
        "crest_factor": met[:, L.M_MAX_AW] / aw,
        "rms_dynamic_tire_load": np.sqrt(met[:, L.M_SUM_DYN_TIRE2] / n),
        "peak_dynamic_tire_load": np.where(n > 0, met[:, L.M_PEAK_DYN_TIRE], math.nan),
        "liftoff_fraction": met[:, L.M_N_LIFTOFF] / n,
        "rms_travel": np.sqrt(met[:, L.M_SUM_TRAVEL2] / n),
        "peak_travel": np.where(n > 0, met[:, L.M_PEAK_TRAVEL], math.nan),
        "jerk_jump": np.where(n > 0, met[:, L.M_JERK_JUMP], math.nan),
    }


#: the Summary fields that are metric columns as they stand (``kernel.layout.M_*``)
_METRIC_COLUMNS = {
    "max_acceleration": L.M_MAX_ACC,
    "t_max_acceleration": L.M_T_MAX_ACC,
    "min_acceleration": L.M_MIN_ACC,
    "t_min_acceleration": L.M_T_MIN_ACC,
    "max_jerk": L.M_MAX_JERK,
    "t_max_jerk": L.M_T_MAX_JERK,
    "min_jerk": L.M_MIN_JERK,
    "t_min_jerk": L.M_T_MIN_JERK,
    "peak_suspension_travel": L.M_MAX_TRAVEL,
    "peak_dynamic_tire_force": L.M_MAX_DYN_TIRE,
    "damper_energy": L.M_ENERGY,
}


class TimeResponse(ABC):
    """What every simulation returns: sample times, named SI signals, a label, solver info, a summary.

    Subclasses are dataclasses with the fields ``time``, ``signals``, ``label`` and ``info``.
    """

    time: np.ndarray
    signals: dict[str, np.ndarray]
    label: str
    info: dict

    @abstractmethod
    def summary(self):
        """The scalar results of the run."""

    @abstractmethod
    def unit(self, name: str) -> str:
        """The SI unit of the signal ``name``.

        Parameters
        ----------
        name : str
            A key of ``signals``.

        Returns
        -------
        str
            Its SI unit, ``""`` for a dimensionless one.
        """

    def __getitem__(self, name: str) -> np.ndarray:
        return self.signals[name]

    def to_pandas(self):
        """A ``pandas.DataFrame`` indexed by time [s], one column per signal.

        Returns
        -------
        pandas.DataFrame
            The signals, SI, indexed by ``time`` [s].
        """
        import pandas as pd

        return pd.DataFrame(self.signals, index=pd.Index(self.time, name="time"))

    def to_csv(self, path) -> None:
        """Write the signals to CSV with units in the header (``body_jerk [m/s^3]``).

        Parameters
        ----------
        path : str or path-like
            The file to write.
        """
        names = list(self.signals)
        header = ["time [s]"] + [f"{n} [{self.unit(n)}]" for n in names]
        data = np.column_stack([self.time] + [self.signals[n] for n in names])
        np.savetxt(path, data, delimiter=",", header=",".join(header), comments="", fmt="%.10g")

    def plot(self, ax=None, signals=None):
        """Plot signals against time (see :func:`smoothride.figures.plot_responses`); by default
        the body's (or the heave's) displacement, acceleration and jerk.

        Parameters
        ----------
        ax : sequence of matplotlib.axes.Axes, optional
            One axes per signal to draw into; new ones by default.
        signals : sequence of str, optional
            The signals to draw; default :meth:`default_plot_signals`.

        Returns
        -------
        sequence of matplotlib.axes.Axes
            The axes, one per signal.
        """
        from smoothride.figures import plot_responses

        return plot_responses([self], signals=signals or self.default_plot_signals(), axes=ax)

    def default_plot_signals(self) -> tuple[str, ...]:
        """The signals :meth:`plot` draws when none are named.

        Returns
        -------
        tuple of str
            The displacement, acceleration and jerk of the body (of the heave, for a vehicle).
        """
        prefix = "heave" if "heave_jerk" in self.signals else "body"
        return tuple(f"{prefix}_{q}" for q in ("displacement", "acceleration", "jerk"))


@dataclass(frozen=True)
class Response(TimeResponse):
    """Time histories of one simulation.

    Attributes
    ----------
    time : ndarray
        Sample times [s].
    signals : dict of str to ndarray
        Named signals, SI; units in :data:`SIGNAL_UNITS`.
    summary_data : Summary
        Scalar results; also returned by :meth:`summary`.
    label : str
        Name of the case (e.g. the damper's).
    info : dict
        Solver name, time step and settings.
    """

    time: np.ndarray
    signals: dict[str, np.ndarray]
    summary_data: Summary
    label: str = ""
    info: dict = field(default_factory=dict)

    @property
    def liftoff(self) -> bool:
        """Whether the wheel left the road at any sample."""
        return self.summary_data.liftoff

    def summary(self) -> Summary:
        """The scalar results (overshoot, extreme acceleration and jerk, energy, ...).

        Returns
        -------
        Summary
            The run's scalar results, SI.
        """
        return self.summary_data

    def finite_difference_jerk(self) -> np.ndarray:
        """The thesis's jerk: backward difference of the body acceleration [m/s^3].

        Returns
        -------
        ndarray
            (a_k - a_(k-1)) / (t_k - t_(k-1)) at each sample, the first repeating the second [m/s^3].
        """
        acc = self.signals["body_acceleration"]
        jerk = np.empty_like(acc)
        jerk[1:] = np.diff(acc) / np.diff(self.time)
        jerk[0] = jerk[1] if jerk.size > 1 else 0.0
        return jerk

    def with_finite_difference_jerk(self) -> Response:
        """A copy whose ``body_jerk`` and jerk summary fields use :meth:`finite_difference_jerk`.

        Returns
        -------
        Response
            The copy; ``info["jerk"]`` says "finite difference".
        """
        jerk = self.finite_difference_jerk()
        i_max, i_min = int(np.argmax(jerk)), int(np.argmin(jerk))
        summary = replace(
            self.summary_data,
            max_jerk=float(jerk[i_max]),
            t_max_jerk=float(self.time[i_max]),
            min_jerk=float(jerk[i_min]),
            t_min_jerk=float(self.time[i_min]),
            peak_jerk=float(max(abs(jerk[i_max]), abs(jerk[i_min]))),
            rms_jerk=float(np.sqrt(np.mean(jerk**2))),
        )
        signals = dict(self.signals, body_jerk=jerk)
        return replace(self, signals=signals, summary_data=summary, info=dict(self.info, jerk="finite difference"))

    def unit(self, name: str) -> str:
        """The SI unit of the signal ``name`` (:data:`smoothride.signals.SIGNAL_UNITS`).

        Parameters
        ----------
        name : str
            A key of ``signals``.

        Returns
        -------
        str
            Its SI unit, ``""`` for a dimensionless one.
        """
        return SIGNAL_UNITS.get(name, "")


def _concept_signals(states, p) -> dict:
    """The damper concepts' own signals: a semi-active damper's actual coefficient c [N s/m]
    (``damping_coefficient``); an inerter's stored energy b v^2 / 2 [J]
    (``stored_inerter_energy``), v = V beside the damper, v = q, the inerter's relative velocity
    (``inerter_relative_velocity`` [m/s], compression positive), in series with it.  With
    ``damper_energy`` they close the energy balance: kinetic + potential + dissipated + stored
    = the road's work."""
    kind = p[L.P_KIND]
    if kind == L.DAMPER_SEMI_ACTIVE:
        return {"damping_coefficient": states[:, L.S_COEFF]}
    if kind == L.DAMPER_INERTER_PARALLEL:
        v_rel = states[:, L.S_VY] - states[:, L.S_VX]
        return {"stored_inerter_energy": 0.5 * p[L.P_B] * v_rel**2}
    if kind == L.DAMPER_INERTER_SERIES:
        q = states[:, L.S_INERTER_VELOCITY]
        return {"inerter_relative_velocity": q, "stored_inerter_energy": 0.5 * p[L.P_B] * q**2}
    return {}


def build_response(times, states, modes, p, rt, rz, label: str, info: dict, final_road_height: float,
                   measure_from: float = 0.0, sample_interval: float | None = None) -> Response:
    """Turn recorded kernel states into a :class:`Response` (outputs from the same kernel).

    Parameters
    ----------
    times : ndarray
        Sample times [s].
    states : ndarray
        Kernel state at each sample, shape (n, N_STATES) [m, m/s, J].
    modes : ndarray of int
        The valves' modes at each sample.
    p, rt, rz : ndarray
        The packed car [SI, entry by entry as :mod:`smoothride.kernel.layout` lists them] and the
        road's sample times [s] and heights [m].
    label : str
        Name of the run.
    info : dict
        What ran it (solver, step), kept in the response.
    final_road_height : float
        The road's final height, the overshoot's reference [m].
    measure_from : float, optional
        The ride measures' start [s] (a settling time skipped); default 0.
    sample_interval : float or None, optional
        The samples' interval [s], at which the ride measures weight the body acceleration (the
        step, for RK4's uniform samples, so that a run's measures equal the batch kernel's to the
        bit); None: their median interval (an adaptive solver's samples give an approximation).

    Returns
    -------
    Response
        The signals, with the valve openings when the car has valves (the concepts' own, see
        :func:`_concept_signals`), and the summary.
    """
    from smoothride.kernel.metrics import metrics_of
    from smoothride.kernel.model import concepts_of, outputs

    out = outputs(times, states, modes, p, rt, rz, concepts_of(p))
    signals = {
        "body_displacement": states[:, L.S_X],
        "body_velocity": states[:, L.S_VX],
        "body_acceleration": out[:, L.O_ACC_BODY],
        "body_jerk": out[:, L.O_JERK],
        "wheel_displacement": states[:, L.S_Y],
        "wheel_velocity": states[:, L.S_VY],
        "wheel_acceleration": out[:, L.O_ACC_WHEEL],
        "road_height": out[:, L.O_ROAD],
        "relative_velocity": states[:, L.S_VY] - states[:, L.S_VX],
        "suspension_travel": states[:, L.S_Y] - states[:, L.S_X],
        "damper_force": out[:, L.O_FORCE],
        "tire_force": out[:, L.O_TIRE],
        "orifice_ratio": out[:, L.O_RATIO],
        "damper_energy": states[:, L.S_E],
    }
    travel = None
    if p[L.P_VALVE1 + L.V_ON] > 0.0:
        signals["valve_opening"] = states[:, L.S_R1]
        travel = float(p[L.P_VALVE1 + L.V_RMAX])
    if p[L.P_VALVE2 + L.V_ON] > 0.0:
        signals["down_valve_opening"] = states[:, L.S_R2]
    signals.update(_concept_signals(states, p))
    if sample_interval is not None:
        dt = float(sample_interval)
    else:
        dt = float(np.median(np.diff(times))) if times.size > 1 else 1.0
    met = metrics_of(times, states, modes, p, rt, rz, WK.step_filter(dt), dt, measure_from, concepts_of(p))
    summary = Summary.from_metrics(met, final_road_height, travel)
    return Response(time=times, signals=signals, summary_data=summary, label=label, info=info)


@dataclass(frozen=True)
class VehicleSummary:
    """Scalar results of a rigid-body vehicle run, SI (see ``UNITS``).

    Heave at the centre of gravity, the third derivative of pitch and roll, the worst corner's
    suspension travel, and the energy all dampers dissipated.

    Attributes
    ----------
    max_heave_acceleration, min_heave_acceleration : float
        Extreme heave acceleration at the centre of gravity [m/s^2].
    max_heave_jerk, min_heave_jerk : float
        Extreme heave jerk [m/s^3].
    rms_heave_acceleration, rms_heave_jerk : float
        Root mean square over the samples [m/s^2], [m/s^3].
    peak_pitch_jerk, peak_roll_jerk : float
        Largest |third derivative| of pitch and of roll [rad/s^3].
    peak_suspension_travel : float
        Largest |travel| of any corner [m].
    damper_energy : float
        Energy all dampers absorbed over the run [J].
    """

    max_heave_acceleration: float
    min_heave_acceleration: float
    max_heave_jerk: float
    min_heave_jerk: float
    rms_heave_acceleration: float
    rms_heave_jerk: float
    peak_pitch_jerk: float
    peak_roll_jerk: float
    peak_suspension_travel: float
    damper_energy: float

    UNITS: ClassVar[dict[str, str]] = {
        "max_heave_acceleration": "m/s^2", "min_heave_acceleration": "m/s^2", "max_heave_jerk": "m/s^3",
        "min_heave_jerk": "m/s^3", "rms_heave_acceleration": "m/s^2", "rms_heave_jerk": "m/s^3",
        "peak_pitch_jerk": "rad/s^3", "peak_roll_jerk": "rad/s^3", "peak_suspension_travel": "m",
        "damper_energy": "J"}

    def as_dict(self) -> dict[str, float]:
        """Field name to value, SI.

        Returns
        -------
        dict of str to float
            Every field, in the units of ``UNITS``.
        """
        return {f.name: getattr(self, f.name) for f in fields(self)}


@dataclass(frozen=True)
class VehicleResponse(TimeResponse):
    """Time histories of a rigid-body vehicle run (SI; rotations in rad).

    ``signals`` holds ``heave_displacement``, ``heave_velocity``, ``heave_acceleration``,
    ``heave_jerk``, ``pitch``, ``pitch_rate``, ``pitch_acceleration``, ``pitch_jerk`` (the third
    derivative of pitch), the same for ``roll``, and per corner ``NAME.wheel_displacement``,
    ``NAME.wheel_velocity``, ``NAME.wheel_acceleration``, ``NAME.damper_force``, ``NAME.tire_force``,
    ``NAME.road_height``, ``NAME.suspension_travel``, ``NAME.valve_opening`` (with a valve) and
    ``NAME.damper_energy``.

    Attributes
    ----------
    time : ndarray
        Sample times [s].
    signals : dict of str to ndarray
        The histories above, SI [m, rad and their rates; N; J]; :meth:`unit` gives each one's unit.
    info : dict
        What ran it (solver, step).
    label : str
        Name of the run.
    """

    time: np.ndarray
    signals: dict[str, np.ndarray]
    info: dict
    label: str = ""

    def unit(self, name: str) -> str:
        """The SI unit of the signal ``name``.

        Parameters
        ----------
        name : str
            A key of ``signals``: a body signal or ``CORNER.signal``.

        Returns
        -------
        str
            Its SI unit, ``""`` for a dimensionless one.
        """
        return vehicle_signal_unit(name)

    def summary(self) -> VehicleSummary:
        """Heave extremes and rms, pitch and roll jerk, worst corner travel, damper energy.

        Returns
        -------
        VehicleSummary
            The run's scalar results, SI.
        """
        acc, jerk = self.signals["heave_acceleration"], self.signals["heave_jerk"]
        corners = sorted({n.split(".", 1)[0] for n in self.signals if "." in n})
        travel = max(float(np.max(np.abs(self.signals[f"{c}.suspension_travel"]))) for c in corners)
        energy = sum(float(self.signals[f"{c}.damper_energy"][-1]) for c in corners)
        return VehicleSummary(
            max_heave_acceleration=float(np.max(acc)), min_heave_acceleration=float(np.min(acc)),
            max_heave_jerk=float(np.max(jerk)), min_heave_jerk=float(np.min(jerk)),
            rms_heave_acceleration=float(np.sqrt(np.mean(acc**2))), rms_heave_jerk=float(np.sqrt(np.mean(jerk**2))),
            peak_pitch_jerk=float(np.max(np.abs(self.signals["pitch_jerk"]))),
            peak_roll_jerk=float(np.max(np.abs(self.signals["roll_jerk"]))),
            peak_suspension_travel=travel, damper_energy=energy)

