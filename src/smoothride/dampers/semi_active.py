"""Semi-active dampers: a continuously variable damper driven by a control law.

The damper can only dissipate: F = c V with c_min <= c <= c_max, so F V = c V^2 >= 0 (the
passive quadrant).  The actual coefficient follows the commanded one through a first-order
actuator lag, c' = 2 pi f_a (c_cmd - c), optionally limited to |c'| <= R (:class:`Actuator`).
The laws below are written in this project's sign convention: x, y are the body and wheel
displacements (up positive), V = y' - x' is positive in compression, and F acts upward on the
body.  Each switch of a law is an event of the integrators (the step is split there).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from smoothride.dampers.base import ConceptDamper, TomlTable, concept_values, quantity_text
from smoothride.errors import ParameterError
from smoothride.kernel import layout as L
from smoothride.validation import non_negative, positive


@dataclass(frozen=True)
class Actuator:
    """The variable damper's actuator: a first-order lag on the damping coefficient.

    Parameters
    ----------
    bandwidth : float
        f_a [Hz]: c' = 2 pi f_a (c_cmd - c).  20 Hz by default.
    rate_limit : float or None
        Largest |c'| R [N s/m per s]; ``None`` for none.
    """

    bandwidth: float = 20.0
    rate_limit: float | None = None

    def __post_init__(self) -> None:
        positive("actuator.bandwidth", self.bandwidth, "Hz")
        if self.rate_limit is not None:
            positive("actuator.rate_limit", self.rate_limit, "N*s/m/s")

    @property
    def rate(self) -> float:
        """omega_a = 2 pi f_a [rad/s]."""
        return 2.0 * math.pi * self.bandwidth


def _limits(min_coefficient: float, max_coefficient: float, actuator: object) -> None:
    non_negative("damper.min_coefficient", min_coefficient, "N*s/m")
    non_negative("damper.max_coefficient", max_coefficient, "N*s/m")
    if max_coefficient < min_coefficient:
        raise ParameterError(f"damper.max_coefficient = {max_coefficient:g} N*s/m must be >= "
                             f"damper.min_coefficient = {min_coefficient:g} N*s/m")
    if not isinstance(actuator, Actuator):
        raise ParameterError(f"damper.actuator must be an Actuator, got {type(actuator).__name__}")


class _SemiActive(ConceptDamper):
    """What the semi-active dampers share: c_min, c_max, the actuator, their packing and their table;
    each law adds its code in the kernel, its own parameters and their keys."""

    min_coefficient: float
    max_coefficient: float
    actuator: Actuator
    #: the law's code in the kernel (``smoothride.kernel.layout.LAW_*``)
    LAW: ClassVar[int]
    #: the ``type`` of the damper's TOML table
    TOML_TYPE: ClassVar[str]

    def _law_values(self) -> tuple[float, float]:
        """The law's gain c_sky or c_ground (0 for a two-state law) and crossover alpha (0 but for SH-ADD)."""
        return 0.0, 0.0

    def _law_table(self) -> TomlTable:
        """The law's own keys of the damper's table."""
        return {}

    def kernel_values(self, gravity: float, m1: float = 1.0, m2: float = 1.0) -> list[float]:
        """The damper's entries of a packed row: the law, its limits, gain and crossover, the actuator.

        A law whose limits are equal (c_min = c_max) commands the same coefficient in every branch:
        it is packed as one fixed branch (``LAW_FIXED``), without switches.

        Parameters
        ----------
        gravity : float
            Gravitational acceleration [m/s^2] (not read).
        m1, m2 : float
            The car's masses [kg] (not read).

        Returns
        -------
        list of float
            The values of :data:`~smoothride.dampers.base.DAMPER_ENTRIES` [SI, entry by entry as
            smoothride.kernel.layout lists them].
        """
        c_min, c_max = self.min_coefficient, self.max_coefficient
        gain, alpha = self._law_values()
        actuator = self.actuator
        return concept_values({
            L.P_KIND: L.DAMPER_SEMI_ACTIVE, L.P_LAW: L.LAW_FIXED if c_min == c_max else self.LAW,
            L.P_CMIN: c_min, L.P_CMAX: c_max, L.P_GAIN: gain, L.P_ALPHA: alpha, L.P_LAG: actuator.rate,
            L.P_RATE_LIMIT: math.inf if actuator.rate_limit is None else actuator.rate_limit})

    def toml_table(self) -> TomlTable:
        """The ``[dampers.NAME]`` table: ``type``, the limits, the law's own keys, the actuator.

        Returns
        -------
        dict of str to object
            ``type`` and the quantities' texts with their units.

        Notes
        -----
        The actuator's bandwidth is written in Hz and read as 2 pi f_a [rad/s], which the damper
        divides by 2 pi again: the product and quotient round, so a bandwidth may come back one
        unit in the last place off (20 Hz, the default, comes back as it is).
        """
        table = {"type": self.TOML_TYPE, "min_coefficient": quantity_text(self.min_coefficient, "N*s/m"),
                 "max_coefficient": quantity_text(self.max_coefficient, "N*s/m"), **self._law_table(),
                 "actuator_bandwidth": quantity_text(self.actuator.bandwidth, "Hz")}
        if self.actuator.rate_limit is not None:
            table["rate_limit"] = quantity_text(self.actuator.rate_limit, "N/m")
        return table

    def plausible_ranges(self) -> dict[str, tuple[float, float, float, str]]:
        """c_max with its plausible range.

        Returns
        -------
        dict of str to tuple
            ``damper.max_coefficient`` -> (value, lower, upper, SI unit) [N s/m].
        """
        return {"damper.max_coefficient": (self.max_coefficient, 1.0, 1.0e6, "N*s/m")}

    def admittance(self, omega: np.ndarray) -> np.ndarray | None:
        """Y = c where c_min = c_max (the actuator holds c); ``None`` for a switching law.

        Parameters
        ----------
        omega : ndarray
            Angular frequencies [rad/s].

        Returns
        -------
        ndarray or None
            Complex Y, the shape of ``omega`` [N s/m].
        """
        if self.min_coefficient == self.max_coefficient:
            return np.full(omega.shape, self.min_coefficient, dtype=complex)
        return None


@dataclass(frozen=True)
class SkyhookDamper(_SemiActive):
    """Skyhook control (Karnopp, Crosby & Harwood 1974): the damper imitates a damper c_sky
    between the body and a fixed sky, F_sky = -c_sky x'.

    Two-state (``sky_coefficient = None``): c_max where x' (x' - y') > 0, i.e. -x' V > 0 (the
    skyhook force and the damper's force have the same sign), else c_min.

    Continuous clipped (``sky_coefficient`` given): c = F_sky / V = c_sky x' / (x' - y')
    where that lies in the passive quadrant and within c_min..c_max, clipped to c_max above,
    and c_min wherever F_sky V <= c_min V^2 (the other quadrant included).

    Parameters
    ----------
    min_coefficient, max_coefficient : float
        c_min, c_max [N s/m].
    sky_coefficient : float or None
        c_sky [N s/m] of the continuous law; ``None`` for the two-state law.
    actuator : Actuator
        The coefficient's lag and rate limit.

    References
    ----------
    D. Karnopp, M. J. Crosby, R. A. Harwood, "Vibration control using semi-active force
    generators", ASME J. Engineering for Industry 96(2), 1974, 619-626.
    """

    min_coefficient: float
    max_coefficient: float
    sky_coefficient: float | None = None
    actuator: Actuator = field(default_factory=Actuator)
    LAW: ClassVar[int] = L.LAW_SKYHOOK
    TOML_TYPE: ClassVar[str] = "skyhook"

    def __post_init__(self) -> None:
        _limits(self.min_coefficient, self.max_coefficient, self.actuator)
        if self.sky_coefficient is not None:
            positive("damper.sky_coefficient", self.sky_coefficient, "N*s/m")

    def _law_values(self) -> tuple[float, float]:
        return 0.0 if self.sky_coefficient is None else self.sky_coefficient, 0.0

    def _law_table(self) -> TomlTable:
        if self.sky_coefficient is None:
            return {}
        return {"sky_coefficient": quantity_text(self.sky_coefficient, "N*s/m")}


@dataclass(frozen=True)
class GroundhookDamper(_SemiActive):
    """Groundhook control: the damper imitates a damper c_ground between the wheel and the
    ground, a force -c_ground y' on the wheel (so +c_ground y' on the body).

    Two-state (``ground_coefficient = None``): c_max where y' (y' - x') > 0, i.e. y' V > 0,
    else c_min.  Continuous clipped: c = c_ground y' / V within the passive quadrant and the
    limits, as :class:`SkyhookDamper`.

    Parameters
    ----------
    min_coefficient, max_coefficient : float
        c_min, c_max [N s/m].
    ground_coefficient : float or None
        c_ground [N s/m] of the continuous law; ``None`` for the two-state law.
    actuator : Actuator
        The coefficient's lag and rate limit.
    """

    min_coefficient: float
    max_coefficient: float
    ground_coefficient: float | None = None
    actuator: Actuator = field(default_factory=Actuator)
    LAW: ClassVar[int] = L.LAW_GROUNDHOOK
    TOML_TYPE: ClassVar[str] = "groundhook"

    def __post_init__(self) -> None:
        _limits(self.min_coefficient, self.max_coefficient, self.actuator)
        if self.ground_coefficient is not None:
            positive("damper.ground_coefficient", self.ground_coefficient, "N*s/m")

    def _law_values(self) -> tuple[float, float]:
        return 0.0 if self.ground_coefficient is None else self.ground_coefficient, 0.0

    def _law_table(self) -> TomlTable:
        if self.ground_coefficient is None:
            return {}
        return {"ground_coefficient": quantity_text(self.ground_coefficient, "N*s/m")}


@dataclass(frozen=True)
class AccelerationDrivenDamper(_SemiActive):
    """The acceleration-driven damper, ADD (Savaresi, Silani & Bittanti 2005).

    The paper's law, with z the body's and t the wheel's position (up positive):
    c_in = c_max if z'' (z' - t') > 0, c_in = c_min if z'' (z' - t') <= 0.  In our
    convention, z' - t' = x' - y' = -V:  c_max where -x'' V > 0, i.e. the body accelerates
    upward while the suspension extends, or downward while it compresses; c_min elsewhere.
    x'' is the body's acceleration with the actual (lagging) coefficient.

    Parameters
    ----------
    min_coefficient, max_coefficient : float
        c_min, c_max [N s/m].
    actuator : Actuator
        The coefficient's lag and rate limit.

    References
    ----------
    S. M. Savaresi, E. Silani, S. Bittanti, "Acceleration-driven-damper (ADD): an optimal
    control algorithm for comfort-oriented semiactive suspensions", ASME J. Dynamic Systems,
    Measurement, and Control 127(2), 2005, 218-229.
    """

    min_coefficient: float
    max_coefficient: float
    actuator: Actuator = field(default_factory=Actuator)
    LAW: ClassVar[int] = L.LAW_ADD
    TOML_TYPE: ClassVar[str] = "add"

    def __post_init__(self) -> None:
        _limits(self.min_coefficient, self.max_coefficient, self.actuator)


@dataclass(frozen=True)
class MixedSkyhookADDDamper(_SemiActive):
    """The mixed skyhook-ADD law, SH-ADD (Savaresi & Spelta 2007).

    The paper's law (z body, t wheel): c_in = c_max if [z''^2 - alpha^2 z'^2 <= 0 and
    z' (z' - t') > 0] or [z''^2 - alpha^2 z'^2 > 0 and z'' (z' - t') > 0], else c_min.  The
    test z''^2 <= alpha^2 z'^2 says the body moves slower than alpha (for a harmonic motion of
    frequency w, |z''| = w |z'|): there skyhook rules, above it ADD.  In our convention:
    c_max where x''^2 - alpha^2 x'^2 <= 0 and -x' V > 0, or x''^2 - alpha^2 x'^2 > 0 and
    -x'' V > 0; c_min elsewhere.

    Parameters
    ----------
    min_coefficient, max_coefficient : float
        c_min, c_max [N s/m].
    crossover_frequency : float
        alpha [rad/s].
    actuator : Actuator
        The coefficient's lag and rate limit.

    References
    ----------
    S. M. Savaresi, C. Spelta, "Mixed sky-hook and ADD: approaching the filtering limits of a
    semi-active suspension", ASME J. Dynamic Systems, Measurement, and Control 129(4), 2007,
    382-392.
    """

    min_coefficient: float
    max_coefficient: float
    crossover_frequency: float
    actuator: Actuator = field(default_factory=Actuator)
    LAW: ClassVar[int] = L.LAW_SH_ADD
    TOML_TYPE: ClassVar[str] = "sh_add"

    def __post_init__(self) -> None:
        _limits(self.min_coefficient, self.max_coefficient, self.actuator)
        positive("damper.crossover_frequency", self.crossover_frequency, "rad/s")

    def _law_values(self) -> tuple[float, float]:
        return 0.0, self.crossover_frequency

    def _law_table(self) -> TomlTable:
        return {"crossover_frequency": quantity_text(self.crossover_frequency, "rad/s")}
