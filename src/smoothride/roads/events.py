"""Events met at speed, as sampled profiles: the square bump and pothole with enveloped edges, and
the thesis's washboard."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from smoothride.roads.inputs import SampledProfile
from smoothride.units import INCH
from smoothride.validation import positive

#: the thesis's square corner: one inch at 20 mph enveloped by the tire in 0.015 s (Chapter III)
ENVELOPING_TIME_AT_20_MPH = 0.015
TWENTY_MPH = 20 * 0.44704
#: the thesis's washboard road: a peak every 15.4 ft (18 rad/s at 30 mph; Chapter IV)
WASHBOARD_WAVELENGTH = 15.4 * 0.3048


def bump_road(height: float, length: float, speed: float, start: float = 0.1) -> SampledProfile:
    """A square bump (or a pothole, ``height`` < 0) of ``length`` [m] at ``speed`` [m/s], its
    edges enveloped by the tire over the thesis's 0.015 s at 20 mph, i.e. ENVELOPING_TIME x 20 mph
    of road (0.134 m), each edge a half-cosine.

    Parameters
    ----------
    height : float
        Bump height, < 0 for a pothole [m].
    length : float
        Length of the bump's top [m].
    speed : float
        Forward speed [m/s].
    start : float
        When the first edge begins [s].

    Returns
    -------
    SampledProfile
        The profile in time.
    """
    v = positive("speed", speed, "m/s")
    positive("length", length, "m")
    env = ENVELOPING_TIME_AT_20_MPH * TWENTY_MPH
    x0 = start * v
    x = np.linspace(0.0, x0 + length + 2 * env + 5.0, 4000)
    up = np.clip((x - x0) / env, 0.0, 1.0)
    down = np.clip((x - x0 - length) / env, 0.0, 1.0)
    z = height * (0.5 - 0.5 * np.cos(np.pi * up)) * (0.5 + 0.5 * np.cos(np.pi * down))
    return SampledProfile.from_distance(x, z, v)


def washboard_road(amplitude: float, speed: float, duration: float,
                   wavelength: float = WASHBOARD_WAVELENGTH) -> SampledProfile:
    """z = amplitude sin(2 pi x / wavelength) met at ``speed`` (the thesis's 15.4 ft washboard).

    Parameters
    ----------
    amplitude : float
        Half the peak-to-trough height [m].
    speed : float
        Forward speed [m/s].
    duration : float
        How long the profile must last [s].
    wavelength : float
        Distance between peaks [m]; the thesis's 15.4 ft by default.

    Returns
    -------
    SampledProfile
        The profile in time, 200 samples per wavelength.
    """
    v = positive("speed", speed, "m/s")
    x = np.arange(0.0, v * positive("duration", duration, "s") + wavelength, wavelength / 200)
    return SampledProfile.from_distance(x, amplitude * np.sin(2 * np.pi * x / wavelength), v)


@dataclass(frozen=True)
class BumpRoad:
    """A square bump (``bump:HEIGHT_in:LENGTH_m``) or, ``height`` < 0, a pothole (``pothole:DEPTH_in:LENGTH_m``),
    met at a speed (:func:`bump_road`).

    Parameters
    ----------
    height : float
        Bump height, < 0 for a pothole [m].
    length : float
        Length of the bump's top [m].
    """

    height: float
    length: float

    @property
    def spec(self) -> str:
        """The road as text, ``bump:1:0.3`` or ``pothole:1:0.3`` (inches, metres)."""
        return f"{'bump' if self.height >= 0 else 'pothole'}:{abs(self.height) / INCH:g}:{self.length:g}"

    def profile(self, speed: float, duration: float, seed: int = 0) -> SampledProfile:
        """The bump met at ``speed``: :func:`bump_road`'s profile, whose last height (0) holds past its end.

        Parameters
        ----------
        speed : float
            Forward speed [m/s].
        duration : float
            How long the road must last [s]; not used (the profile holds its last height).
        seed : int
            Not used: the bump is not random.

        Returns
        -------
        SampledProfile
            The profile in time.
        """
        return bump_road(self.height, self.length, speed)


@dataclass(frozen=True)
class WashboardRoad:
    """The thesis's washboard (``washboard:AMPLITUDE_in``), met at a speed for a time (:func:`washboard_road`).

    Parameters
    ----------
    amplitude : float
        Half the peak-to-trough height [m].
    """

    amplitude: float

    @property
    def spec(self) -> str:
        """The road as text, ``washboard:1`` (inches)."""
        return f"washboard:{self.amplitude / INCH:g}"

    def profile(self, speed: float, duration: float, seed: int = 0) -> SampledProfile:
        """The washboard met at ``speed`` for ``duration``.

        Parameters
        ----------
        speed : float
            Forward speed [m/s].
        duration : float
            How long the profile must last [s].
        seed : int
            Not used: the washboard is not random.

        Returns
        -------
        SampledProfile
            The profile in time.
        """
        return washboard_road(self.amplitude, speed, duration)
