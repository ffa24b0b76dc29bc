"""Road inputs: small records the kernel sees as a kind code, a few numbers and, for a sampled
profile, two arrays.  Heights in [m], times in [s], speeds in [m/s]."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from smoothride.errors import ConfigError, ParameterError
from smoothride.kernel import layout as L
from smoothride.validation import finite, non_negative, positive


@dataclass(frozen=True)
class Step:
    """Step of ``height`` [m] at time ``start`` [s] (the thesis's unit step: 1 in at t = 0).

    Parameters
    ----------
    height : float
        Step height [m].
    start : float
        When the step is met [s].
    """

    height: float
    start: float = 0.0

    def __post_init__(self) -> None:
        finite("step.height", self.height, "m")
        non_negative("step.start", self.start, "s")

    def kernel_params(self) -> tuple[int, float, float, float, float]:
        """The road as the kernel's record of numbers.

        Returns
        -------
        tuple
            ``(kind, height [m], start [s], rate, phase [rad])`` as the kernel reads a road
            (:mod:`smoothride.kernel.layout`): rate is the ramp's velocity [m/s], the sine's angular
            frequency [rad/s] or the bump's duration [s], 0 where unused.
        """
        return L.ROAD_STEP, self.height, self.start, 0.0, 0.0

    def breakpoints(self) -> tuple[float, ...]:
        """Where the input's height or slope jumps.

        Returns
        -------
        tuple of float
            Those times [s]; the adaptive solver steps onto them.
        """
        return (self.start,)

    @property
    def final_height(self) -> float:
        """The height the road settles at [m]: ``height``."""
        return self.height


@dataclass(frozen=True)
class Ramp:
    """Rise to ``height`` [m] at constant ``velocity`` [m/s] from ``start`` [s] (the lab's input,
    about 15.4 in/s).

    Parameters
    ----------
    height : float
        Final height [m].
    velocity : float
        Rate of rise dz/dt, > 0 [m/s].
    start : float
        When the rise begins [s].
    """

    height: float
    velocity: float
    start: float = 0.0

    def __post_init__(self) -> None:
        finite("ramp.height", self.height, "m")
        positive("ramp.velocity", self.velocity, "m/s")
        non_negative("ramp.start", self.start, "s")

    def kernel_params(self):
        """The road as the kernel's record of numbers.

        Returns
        -------
        tuple
            ``(kind, height [m], start [s], rate, phase [rad])`` as the kernel reads a road
            (:mod:`smoothride.kernel.layout`): rate is the ramp's velocity [m/s], the sine's angular
            frequency [rad/s] or the bump's duration [s], 0 where unused.
        """
        return L.ROAD_RAMP, self.height, self.start, self.velocity, 0.0

    def breakpoints(self):
        """Where the input's height or slope jumps.

        Returns
        -------
        tuple of float
            Those times [s]; the adaptive solver steps onto them.
        """
        return (self.start, self.start + abs(self.height) / self.velocity)

    @property
    def final_height(self) -> float:
        """The height the road settles at [m]: ``height``."""
        return self.height


@dataclass(frozen=True)
class Sine:
    """z = amplitude sin(2 pi frequency t + phase) (the thesis's z = sin(omega t)).

    ``frequency`` is in [Hz]; use ``Sine.from_angular(amplitude, omega)`` for [rad/s].

    Parameters
    ----------
    amplitude : float
        [m].
    frequency : float
        [Hz], > 0.
    phase : float
        [rad].
    """

    amplitude: float
    frequency: float
    phase: float = 0.0

    def __post_init__(self) -> None:
        finite("sine.amplitude", self.amplitude, "m")
        positive("sine.frequency", self.frequency, "Hz")
        finite("sine.phase", self.phase, "rad")

    @classmethod
    def from_angular(cls, amplitude: float, angular_frequency: float, phase: float = 0.0) -> Sine:
        """The sine of angular frequency omega.

        Parameters
        ----------
        amplitude : float
            [m].
        angular_frequency : float
            omega [rad/s], > 0.
        phase : float
            [rad].

        Returns
        -------
        Sine
            With ``frequency`` = omega / (2 pi) [Hz].
        """
        positive("sine.angular_frequency", angular_frequency, "rad/s")
        return cls(amplitude, angular_frequency / (2.0 * math.pi), phase)

    @property
    def angular_frequency(self) -> float:
        """omega = 2 pi frequency [rad/s]."""
        return 2.0 * math.pi * self.frequency

    def kernel_params(self):
        """The road as the kernel's record of numbers.

        Returns
        -------
        tuple
            ``(kind, height [m], start [s], rate, phase [rad])`` as the kernel reads a road
            (:mod:`smoothride.kernel.layout`): rate is the ramp's velocity [m/s], the sine's angular
            frequency [rad/s] or the bump's duration [s], 0 where unused.
        """
        return L.ROAD_SINE, self.amplitude, 0.0, self.angular_frequency, self.phase

    def breakpoints(self):
        """Where the input's height or slope jumps.

        Returns
        -------
        tuple of float
            Those times [s]; the adaptive solver steps onto them.
        """
        return ()

    @property
    def final_height(self) -> float:
        """NaN: a sine never settles, so it has no overshoot."""
        return math.nan


@dataclass(frozen=True)
class SquareBump:
    """A square bump of ``height`` [m] and ``length`` [m] crossed at ``speed`` [m/s] from
    ``start`` [s]: the wheel sees z = height for length/speed seconds (point contact).

    Parameters
    ----------
    height : float
        [m], < 0 for a pothole.
    length : float
        Length along the road [m].
    speed : float
        Forward speed [m/s].
    start : float
        When the bump is met [s].
    """

    height: float
    length: float
    speed: float
    start: float = 0.0

    def __post_init__(self) -> None:
        finite("bump.height", self.height, "m")
        positive("bump.length", self.length, "m")
        positive("bump.speed", self.speed, "m/s")
        non_negative("bump.start", self.start, "s")

    @property
    def duration(self) -> float:
        """How long the wheel is on the bump, length / speed [s]."""
        return self.length / self.speed

    def kernel_params(self):
        """The road as the kernel's record of numbers.

        Returns
        -------
        tuple
            ``(kind, height [m], start [s], rate, phase [rad])`` as the kernel reads a road
            (:mod:`smoothride.kernel.layout`): rate is the ramp's velocity [m/s], the sine's angular
            frequency [rad/s] or the bump's duration [s], 0 where unused.
        """
        return L.ROAD_BUMP, self.height, self.start, self.duration, 0.0

    def breakpoints(self):
        """Where the input's height or slope jumps.

        Returns
        -------
        tuple of float
            Those times [s]; the adaptive solver steps onto them.
        """
        return (self.start, self.start + self.duration)

    @property
    def final_height(self) -> float:
        """The height the road settles at [m]: 0, past the bump."""
        return 0.0


@dataclass(frozen=True)
class SampledProfile:
    """Road height sampled in time, linearly interpolated (held at the ends).

    Build from a distance profile with :meth:`from_distance` (at a constant speed) or read a
    CSV with :func:`read_profile_csv`.

    Parameters
    ----------
    times : array_like
        Strictly increasing sample times [s].
    heights : array_like
        Road height at ``times`` [m].
    """

    times: np.ndarray = field(repr=False)
    heights: np.ndarray = field(repr=False)

    def __post_init__(self) -> None:
        t = np.asarray(self.times, dtype=float)
        z = np.asarray(self.heights, dtype=float)
        if t.ndim != 1 or t.shape != z.shape or t.size < 2:
            raise ParameterError("profile needs two equal-length 1-D arrays of at least 2 samples")
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(z))):
            bad = int(np.flatnonzero(~(np.isfinite(t) & np.isfinite(z)))[0])
            raise ParameterError(f"profile sample {bad} is not finite (t={t[bad]}, z={z[bad]})")
        if np.any(np.diff(t) <= 0.0):
            bad = int(np.flatnonzero(np.diff(t) <= 0.0)[0]) + 1
            raise ParameterError(f"profile times must increase strictly; sample {bad} does not")
        object.__setattr__(self, "times", t)
        object.__setattr__(self, "heights", z)

    @classmethod
    def from_distance(cls, distance, heights, speed: float) -> SampledProfile:
        """Profile given against distance [m], traversed at ``speed`` [m/s].

        Parameters
        ----------
        distance : array_like
            Strictly increasing distances along the road [m].
        heights : array_like
            Road height at ``distance`` [m].
        speed : float
            Constant forward speed [m/s].

        Returns
        -------
        SampledProfile
            The profile in time, t = distance / speed.
        """
        v = positive("profile.speed", speed, "m/s")
        return cls(np.asarray(distance, dtype=float) / v, heights)

    def kernel_params(self):
        """The road as the kernel's record of numbers.

        Returns
        -------
        tuple
            ``(kind, height [m], start [s], rate, phase [rad])`` as the kernel reads a road
            (:mod:`smoothride.kernel.layout`): rate is the ramp's velocity [m/s], the sine's angular
            frequency [rad/s] or the bump's duration [s], 0 where unused.
        """
        return L.ROAD_SAMPLED, 0.0, 0.0, 0.0, 0.0

    def breakpoints(self):
        """Where the input's height or slope jumps.

        Returns
        -------
        tuple of float
            Those times [s]; the adaptive solver steps onto them.
        """
        return tuple(self.times) if self.times.size <= 2000 else ()

    @property
    def final_height(self) -> float:
        """NaN: a measured profile has no settled height to measure overshoot against."""
        return float("nan")

    @property
    def end_time(self) -> float:
        """When the profile's last sample is met [s]."""
        return float(self.times[-1])


Road = Step | Ramp | Sine | SquareBump | SampledProfile


def read_profile_csv(path: str | Path, speed: float | None = None) -> SampledProfile:
    """Read a road profile CSV: a header, then two columns (time or distance, height).

    The header names the units, e.g. ``time [s],height [m]``, ``distance [ft],height [in]``
    or ``t_s,z_mm``.  A distance column needs ``speed`` [m/s].  The text is read by
    :func:`profile_from_text`.

    Parameters
    ----------
    path : str or Path
        The CSV file.
    speed : float or None
        Forward speed for a distance profile [m/s].

    Returns
    -------
    SampledProfile
        The profile in time, SI.

    Raises
    ------
    ConfigError
        When the file, a unit or a row cannot be read, or a distance profile comes without a speed.
    """
    from smoothride.units import read_text_file

    path = Path(path)
    return profile_from_text(read_text_file(path, "profile"), path, speed)


@dataclass(frozen=True)
class ProfileRoad:
    """A road profile CSV (``profile:FILE.csv``, the format of :func:`read_profile_csv`), met at a speed.

    Parameters
    ----------
    path : str
        The CSV file.
    """

    path: str

    @property
    def spec(self) -> str:
        """The road as text, ``profile:FILE.csv``."""
        return f"profile:{self.path}"

    def profile(self, speed: float, duration: float, seed: int = 0) -> SampledProfile:
        """The file's profile, a distance profile met at ``speed`` (:func:`read_profile_csv`).

        Parameters
        ----------
        speed : float
            Forward speed [m/s].
        duration : float
            How long the road must last [s]; not used (the profile holds its last height).
        seed : int
            Not used: the profile is not random.

        Returns
        -------
        SampledProfile
            The profile in time, SI.
        """
        return read_profile_csv(self.path, speed)


def profile_from_text(text: str, source: str | Path, speed: float | None = None) -> SampledProfile:
    """A road profile from the text of a profile CSV (the format of :func:`read_profile_csv`), in memory.

    Every check and message of ``smoothride simulate --profile``: at least a header and two rows of two
    columns, a unit named in each header, two numbers per row, units of the right dimension, a speed for
    a distance profile.  :func:`read_profile_csv` reads a file with it, ``smoothride explore`` an upload.

    Parameters
    ----------
    text : str
        The CSV's content.
    source : str or Path
        Where it came from (its path, an uploaded file's name), for messages.
    speed : float or None
        Forward speed for a distance profile [m/s].

    Returns
    -------
    SampledProfile
        The profile in time, SI.

    Raises
    ------
    ConfigError
        When the text is too short, a unit or a row cannot be read, or a distance profile comes
        without a speed.
    ParameterError
        When the samples make no profile (times not increasing).
    """
    from smoothride.units import csv_rows, quantity

    rows = csv_rows(text, "profile", source)
    (axis_name, axis_unit), (_, z_unit) = (_header_unit(h, source) for h in rows[0][:2])
    try:
        data = np.array([[float(r[0]), float(r[1])] for r in rows[1:] if r], dtype=float).reshape(-1, 2)
    except (ValueError, IndexError):
        raise ConfigError(f"profile {source}: every row needs two numbers") from None
    if data.shape[0] == 0:  # only blank rows after the header
        raise ConfigError(f"profile {source}: needs a header and at least two rows of two columns")
    z = data[:, 1] * quantity(f"1 {z_unit}", "m", f"profile height unit {z_unit!r}")
    if axis_name.startswith(("t", "time")):
        t = data[:, 0] * quantity(f"1 {axis_unit}", "s", f"profile time unit {axis_unit!r}")
        return SampledProfile(t, z)
    if speed is None:
        raise ConfigError(f"profile {source} is given against distance: a speed is needed")
    x = data[:, 0] * quantity(f"1 {axis_unit}", "m", f"profile distance unit {axis_unit!r}")
    return SampledProfile.from_distance(x, z, speed)


def _header_unit(header: str, path: str | Path) -> tuple[str, str]:
    """(name, unit) of a profile column header; the unit must be named."""
    from smoothride.units import header_unit

    name, unit = header_unit(header)
    if unit is None:
        raise ConfigError(f"profile {path}: header {header!r} does not name its unit (e.g. 'time [s]')")
    return name.lower(), unit
