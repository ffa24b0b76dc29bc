"""Comfort from a measured acceleration record: read the CSV, derive jerk, evaluate it all.

The CSV's header names the units: ``time [s],acceleration [m/s^2]``, ``time_s,acceleration_m_s2``
or ``t [s],a [g]`` (``g`` is standard gravity here, not the gram).  Sampling must be uniform:
an uneven record is refused unless resampling is asked for (then it is linearly interpolated
onto the median step); gaps (a step over 1.5 times the median) and NaNs are errors, and
nothing is dropped silently.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from smoothride.comfort.iso2631 import MIN_SAMPLING_RATE, evaluate_vibration
from smoothride.comfort.jerk import (
    SAVGOL_POLYORDER,
    SAVGOL_WINDOW,
    jerk_from_acceleration,
    peak_jerk,
    rms_jerk,
)
from smoothride.errors import ConfigError, ParameterError
from smoothride.units import header_unit, quantity, read_csv_rows, unit_alias

#: tolerated scatter of the sampling step before a record counts as uneven [-]
UNEVEN_TOLERANCE = 1e-3


def read_acceleration_csv(path: str | Path, time_unit: str | None = None, acceleration_unit: str | None = None,
                          resample: bool = False) -> tuple[np.ndarray, np.ndarray, list[str]]:
    """Read ``path``; return ``(time [s], acceleration [m/s^2], notes)``.

    ``time_unit`` and ``acceleration_unit`` override the header's.  ``notes`` records what was
    done to the record (resampling).

    Parameters
    ----------
    path : str or Path
        CSV with a header naming the units, ``time [s],acceleration [m/s^2]``.
    time_unit, acceleration_unit : str, optional
        Units of the two columns, overriding the header's (pint spelling or a CSV alias).
    resample : bool
        Interpolate an unevenly sampled record linearly onto its median step; otherwise it is
        refused.

    Returns
    -------
    time : ndarray
        Sample times [s].
    acceleration : ndarray
        Acceleration at ``time`` [m/s^2].
    notes : list of str
        What was done to the record.

    Raises
    ------
    ConfigError
        When the file, its header or a value cannot be read, time does not increase, the record
        has a gap, or is unevenly sampled without ``resample``.
    """
    path = Path(path)
    rows = read_csv_rows(path, "acceleration record")
    (_, t_unit), (_, a_unit) = (header_unit(h) for h in rows[0][:2])
    t_unit, a_unit = time_unit or t_unit, acceleration_unit or a_unit
    if t_unit is None or a_unit is None:
        raise ConfigError(f"{path}: the header {rows[0][:2]} does not name the units; write e.g. "
                          f"'time [s],acceleration [m/s^2]' or give time_unit and acceleration_unit",
                          parameter=("time_unit", "acceleration_unit"))
    t_scale = quantity(f"1 {unit_alias(t_unit)}", "s", "time unit")
    a_scale = quantity(f"1 {unit_alias(a_unit)}", "m/s^2", "acceleration unit")
    values = np.empty((len(rows) - 1, 2))
    for i, row in enumerate(rows[1:], start=2):
        try:
            values[i - 2] = float(row[0]), float(row[1])
        except (ValueError, IndexError):
            raise ConfigError(f"{path}, line {i}: needs two numbers, got {row!r}") from None
    bad = ~np.isfinite(values).all(axis=1)
    if bad.any():
        first = int(np.argmax(bad))
        raise ConfigError(f"{path}, line {first + 2}: not a finite number ({rows[first + 1]!r}); "
                          f"fill or cut the record, nothing is dropped silently")
    t, a = values[:, 0] * t_scale, values[:, 1] * a_scale
    dt = np.diff(t)
    if np.any(dt <= 0):
        raise ConfigError(f"{path}, line {int(np.argmax(dt <= 0)) + 3}: time does not increase")
    step = float(np.median(dt))
    if np.any(dt > 1.5 * step):
        i = int(np.argmax(dt > 1.5 * step))
        raise ConfigError(f"{path}: a gap of {dt[i]:.4g} s after t = {t[i]:.6g} s (the median step is {step:.4g} s)")
    notes = []
    if np.max(np.abs(dt - step)) > UNEVEN_TOLERANCE * step:
        if not resample:
            raise ConfigError(f"{path}: uneven sampling (steps from {dt.min():.4g} to {dt.max():.4g} s); "
                              f"use resample to interpolate onto a uniform {step:.4g} s step", parameter="resample")
        uniform = np.arange(t[0], t[-1] + 0.5 * step, step)
        a = np.interp(uniform, t, a)
        t = uniform
        notes.append(f"resampled linearly onto a uniform step of {step:.6g} s")
    return t, a, notes


@dataclass(frozen=True)
class Analysis:
    """Comfort metrics of an acceleration record (SI).

    Attributes
    ----------
    sampling_rate, duration : float
        [Hz], [s].
    peak_acceleration, rms_acceleration : float
        Of the record as given (gravity not removed) [m/s^2].
    peak_jerk, rms_jerk : float
        Of the Savitzky-Golay jerk [m/s^3].
    jerk_window, jerk_polyorder : float, int
        The differentiator's window [s] and polynomial order.
    weighted_rms, crest_factor, vibration_dose_value, maximum_transient_vibration_value : float
        ISO 2631-1 with Wk (vertical, seated) [m/s^2], [-], [m/s^1.75], [m/s^2].
    comfort : list of str
        ISO 2631-1 Annex C reactions to a_w.
    additional_methods : list of str
        Why VDV / MTVV must be reported too (clause 6.3); empty when a_w suffices.
    notes : list of str
    """

    sampling_rate: float
    duration: float
    peak_acceleration: float
    rms_acceleration: float
    peak_jerk: float
    rms_jerk: float
    jerk_window: float
    jerk_polyorder: int
    weighted_rms: float
    crest_factor: float
    vibration_dose_value: float
    maximum_transient_vibration_value: float
    comfort: list
    additional_methods: list
    notes: list

    UNITS: ClassVar[dict[str, str]] = {
        "sampling_rate": "Hz", "duration": "s", "peak_acceleration": "m/s^2", "rms_acceleration": "m/s^2",
        "peak_jerk": "m/s^3", "rms_jerk": "m/s^3", "jerk_window": "s", "weighted_rms": "m/s^2",
        "vibration_dose_value": "m/s^1.75", "maximum_transient_vibration_value": "m/s^2"}

    def as_dict(self) -> dict:
        """The fields as a plain dict (for JSON).

        Returns
        -------
        dict
            Field name -> value, in the units above.
        """
        return asdict(self)


def analyze(time, acceleration, window: float = SAVGOL_WINDOW, polyorder: int = SAVGOL_POLYORDER,
            notes=()) -> tuple[Analysis, np.ndarray]:
    """Every comfort metric of a uniformly sampled record; returns ``(Analysis, jerk)``.

    Parameters
    ----------
    time : array_like
        Uniformly spaced sample times [s].
    acceleration : array_like
        Acceleration at ``time`` [m/s^2].
    window : float
        Savitzky-Golay window of the jerk [s] (:func:`~smoothride.comfort.jerk.jerk_from_acceleration`).
    polyorder : int
        Its polynomial order.
    notes : sequence of str
        What was done to the record before (e.g. from :func:`read_acceleration_csv`), kept in
        the analysis.

    Returns
    -------
    analysis : Analysis
        The metrics.
    jerk : ndarray
        The jerk at ``time`` [m/s^3].
    """
    t = np.asarray(time, dtype=float)
    a = np.asarray(acceleration, dtype=float)
    if t.shape != a.shape or t.ndim != 1 or t.size < 3:
        raise ParameterError("time and acceleration must be 1-D arrays of the same length (>= 3)")
    fs = 1.0 / float(np.median(np.diff(t)))
    jerk = jerk_from_acceleration(a, fs, window, polyorder)
    notes = list(notes)
    weighted: dict[str, Any] = dict(weighted_rms=math.nan, crest_factor=math.nan, vibration_dose_value=math.nan,
                                    maximum_transient_vibration_value=math.nan, comfort=[], additional_methods=[])
    if fs >= MIN_SAMPLING_RATE:
        iso = evaluate_vibration(a - np.mean(a), fs)  # the mean (gravity, sensor offset) carries no vibration
        weighted = dict(weighted_rms=iso.weighted_rms, crest_factor=iso.crest_factor,
                        vibration_dose_value=iso.vibration_dose_value,
                        maximum_transient_vibration_value=iso.maximum_transient_vibration_value,
                        comfort=list(iso.comfort), additional_methods=list(iso.additional_methods))
    else:
        notes.append(f"the ISO 2631-1 weighted metrics (weighted_rms, crest_factor, vibration_dose_value, "
                     f"maximum_transient_vibration_value, comfort) need a sampling rate of at least "
                     f"{MIN_SAMPLING_RATE:g} Hz (Wk reaches the 80 Hz band); this record has {fs:.4g} Hz, so they "
                     f"are left empty: resample the sensor faster to get them")
    result = Analysis(
        sampling_rate=fs, duration=float(t[-1] - t[0]),
        peak_acceleration=float(np.max(np.abs(a))), rms_acceleration=float(math.sqrt(np.mean(a**2))),
        peak_jerk=float(peak_jerk(jerk)), rms_jerk=float(rms_jerk(jerk)), jerk_window=float(window),
        jerk_polyorder=int(polyorder), notes=notes, **weighted,
    )
    return result, jerk
