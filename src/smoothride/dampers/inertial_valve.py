"""The inertial-valve damper (eqs. 2.6-2.8): an orifice damper whose extra area is opened by a
spring-loaded valve mass that the wheel's acceleration moves."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

from smoothride.dampers.base import NO_CONCEPT, NO_VALVE, BaseDamper, TomlTable, quantity_text
from smoothride.dampers.orifice import OrificeDamper
from smoothride.errors import ParameterError
from smoothride.units import STANDARD_GRAVITY
from smoothride.validation import finite, non_negative, positive


def area_gain(max_area, max_opening):
    """P = Av_max / r_max, the valve's area per unit opening (eq. 2.7) [m^2/m]; vectorised.

    Parameters
    ----------
    max_area : numeric
        Av_max [m^2].
    max_opening : numeric
        r_max [m].

    Returns
    -------
    numeric
        P [m^2/m].
    """
    return max_area / max_opening


def threshold_acceleration(mass, preload_force, direction: int, gravity=STANDARD_GRAVITY):
    """Wheel acceleration at which a closed valve starts to open (eq. 2.8 at r = r' = 0) [m/s^2]; vectorised.

    Parameters
    ----------
    mass : numeric
        Valve mass M [kg].
    preload_force : numeric or None
        f_i [N]; ``None`` balances the valve's weight (f_i = direction M g).
    direction : int
        +1 for the valve opened by upward acceleration, -1 for the mirror one.
    gravity : numeric
        g [m/s^2].

    Returns
    -------
    numeric
        (f_i - direction M g) / M [m/s^2]: the valve lifts off when direction * y'' exceeds it.
    """
    weight = mass * gravity
    preload = weight * direction if preload_force is None else preload_force
    return (preload - direction * weight) / mass


def valve_entries(mass, spring_rate, damping, max_area, max_opening, preload_force, flow_coefficient,
                  flow_coefficient_rebound, direction: int, gravity) -> list:
    """A valve's entries of a packed row (:data:`~smoothride.dampers.base.VALVE_OFFSETS`) from the
    fields of a :class:`Valve`, numbers or whole columns alike: eq. 2.8 divided by M.

    Parameters
    ----------
    mass : numeric
        M [kg].
    spring_rate : numeric
        K [N/m].
    damping : numeric
        C [N s/m].
    max_area : numeric
        Av_max [m^2].
    max_opening : numeric
        r_max [m].
    preload_force : numeric or None
        f_i [N]; ``None`` balances the valve's weight.
    flow_coefficient : numeric
        f_v with the flow opening the valve [N s^2/m^2].
    flow_coefficient_rebound : numeric or None
        f_v with the flow pressing it shut [N s^2/m^2]; ``None``: ``flow_coefficient``.
    direction : int
        +1 for the valve opened by upward acceleration, -1 for the mirror one.
    gravity : numeric
        g [m/s^2].

    Returns
    -------
    list
        The entries [SI, entry by entry as smoothride.kernel.layout lists them].
    """
    fv_shut = flow_coefficient if flow_coefficient_rebound is None else flow_coefficient_rebound
    return [1.0, area_gain(max_area, max_opening), max_opening, spring_rate / mass, damping / mass,
            threshold_acceleration(mass, preload_force, direction, gravity), flow_coefficient / mass,
            fv_shut / mass]


@dataclass(frozen=True)
class Valve:
    """An inertially controlled valve, eq. 2.8:

        M r'' + C r' + K r = M y'' - f_i + M g + f_v V^2 sign(V),   0 <= r <= r_max,

    opening the variable area Av = P r (eq. 2.7), P = max_area / max_opening.  At either stop
    the valve's velocity is set to zero and it rests there until the net force lifts it off.

    Parameters
    ----------
    mass : float
        Valve mass M [kg].
    spring_rate : float
        Valve spring rate K [N/m].
    damping : float
        Linear valve damping C [N s/m].
    max_area : float
        Variable area at full opening Av_max [m^2].
    max_opening : float
        Travel to the open stop r_max [m].
    preload_force : float or None
        Initial spring force f_i = K r_i [N]; ``None`` balances the valve's weight, so the valve
        starts to open with any wheel acceleration in its direction: f_i = M g for the upward
        valve (the thesis's choice), f_i = -M g for the mirror-image down valve (its spring then
        holds it up against gravity; with f_i = +M g it would open only past 2 g downward).
    flow_coefficient : float
        f_v [N s^2/m^2] when the flow pushes the valve open (compression, V > 0).
    flow_coefficient_rebound : float or None
        f_v [N s^2/m^2] when the flow presses the valve shut; ``None`` uses ``flow_coefficient``.  The
        thesis's program uses 200 times the compression value (docs/thesis-notes.md, 'Valve flow force').
    """

    mass: float
    spring_rate: float
    damping: float
    max_area: float
    max_opening: float
    preload_force: float | None = None
    flow_coefficient: float = 0.0
    flow_coefficient_rebound: float | None = None

    def __post_init__(self) -> None:
        positive("valve.mass", self.mass, "kg")
        positive("valve.spring_rate", self.spring_rate, "N/m")
        non_negative("valve.damping", self.damping, "N*s/m")
        positive("valve.max_area", self.max_area, "m^2")
        positive("valve.max_opening", self.max_opening, "m")
        if self.preload_force is not None:
            finite("valve.preload_force", self.preload_force, "N")
        non_negative("valve.flow_coefficient", self.flow_coefficient, "N*s^2/m^2")
        if self.flow_coefficient_rebound is not None:
            non_negative("valve.flow_coefficient_rebound", self.flow_coefficient_rebound, "N*s^2/m^2")

    @property
    def natural_frequency(self) -> float:
        """omega_n = sqrt(K / M) [rad/s]."""
        return math.sqrt(self.spring_rate / self.mass)

    @property
    def damping_ratio(self) -> float:
        """zeta = C / (2 sqrt(K M)) [-]."""
        return self.damping / (2.0 * math.sqrt(self.spring_rate * self.mass))

    @property
    def area_gain(self) -> float:
        """P = Av_max / r_max [m^2/m] (eq. 2.7)."""
        return area_gain(self.max_area, self.max_opening)

    def threshold_acceleration(self, direction: int, gravity: float = STANDARD_GRAVITY) -> float:
        """Wheel acceleration [m/s^2] at which the closed valve starts to open.

        ``direction`` is +1 for the valve opened by upward acceleration, -1 for the mirror one.
        From eq. 2.8 at r = r' = 0: the valve lifts off when direction * y'' exceeds this.

        Parameters
        ----------
        direction : int
            +1 for the valve opened by upward acceleration, -1 for the mirror one.
        gravity : float
            Gravitational acceleration [m/s^2].

        Returns
        -------
        threshold : float
            The threshold acceleration [m/s^2].
        """
        return threshold_acceleration(self.mass, self.preload_force, direction, gravity)

    def kernel_values(self, direction: int, gravity: float) -> list[float]:
        """The valve's entries of a packed row (:func:`valve_entries` of its fields).

        Parameters
        ----------
        direction : int
            +1 for the valve opened by upward acceleration, -1 for the mirror one.
        gravity : float
            Gravitational acceleration [m/s^2].

        Returns
        -------
        list of float
            The values of :data:`~smoothride.dampers.base.VALVE_OFFSETS` [SI, entry by entry as
            smoothride.kernel.layout lists them].
        """
        return valve_entries(self.mass, self.spring_rate, self.damping, self.max_area, self.max_opening,
                             self.preload_force, self.flow_coefficient, self.flow_coefficient_rebound, direction,
                             gravity)

    def toml_table(self) -> TomlTable:
        """The ``[dampers.NAME.valve]`` (or ``down_valve``) table; the preload and the rebound flow
        coefficient where they are given.

        Returns
        -------
        dict of str to object
            Key -> the quantity's text with its SI unit.
        """
        table = {
            "mass": quantity_text(self.mass, "kg"),
            "spring_rate": quantity_text(self.spring_rate, "N/m"),
            "damping": quantity_text(self.damping, "N*s/m"),
            "max_area": quantity_text(self.max_area, "m^2"),
            "max_opening": quantity_text(self.max_opening, "m"),
            "flow_coefficient": quantity_text(self.flow_coefficient, "N*s^2/m^2"),
        }
        if self.preload_force is not None:
            table["preload_force"] = quantity_text(self.preload_force, "N")
        if self.flow_coefficient_rebound is not None:
            table["flow_coefficient_rebound"] = quantity_text(self.flow_coefficient_rebound, "N*s^2/m^2")
        return table

    def plausible_ranges(self) -> dict[str, tuple[float, float, float, str]]:
        """The mass, natural frequency and damping ratio, with their plausible ranges.

        Returns
        -------
        dict of str to tuple
            ``valve.KEY`` -> (value, lower, upper, SI unit) [kg, rad/s, -].
        """
        return {"valve.mass": (self.mass, 1.0e-5, 1.0, "kg"),
                "valve.natural_frequency": (self.natural_frequency, 5.0, 1.0e3, "rad/s"),
                "valve.damping_ratio": (self.damping_ratio, 0.0, 2.0, "-")}


@dataclass(frozen=True)
class InertialValveDamper(BaseDamper):
    """Orifice damper with inertial valve(s): m = A / (Ac + Av) (eq. 2.6).

    Parameters
    ----------
    orifice : OrificeDamper
        The fixed part: piston area, fixed orifice Ac, Cv, Cb, asymmetry, friction, blow-off.
    valve : Valve
        The valve opened by upward wheel acceleration (eq. 2.8).
    down_valve : Valve or None
        Optional second valve opened by *downward* wheel acceleration (the double-acting
        variant of Chapter III).  It obeys the mirror image of eq. 2.8: wheel acceleration,
        gravity and the flow force all act with the opposite sign, so it opens in rebound.
    """

    orifice: OrificeDamper
    valve: Valve
    down_valve: Valve | None = None
    has_valve: ClassVar[bool] = True

    def __post_init__(self) -> None:
        if not isinstance(self.orifice, OrificeDamper):
            raise ParameterError("InertialValveDamper.orifice must be an OrificeDamper")
        if not isinstance(self.valve, Valve):
            raise ParameterError("InertialValveDamper.valve must be a Valve")
        if self.down_valve is not None and not isinstance(self.down_valve, Valve):
            raise ParameterError("InertialValveDamper.down_valve must be a Valve or None")

    @property
    def piston_area(self) -> float:
        """Effective piston area A [m^2]."""
        return self.orifice.piston_area

    def valves(self) -> tuple[Valve | None, Valve | None]:
        """The (upward, downward) valves.

        Returns
        -------
        valves : tuple of Valve or None
            ``(valve, down_valve)``.
        """
        return self.valve, self.down_valve

    @property
    def orifice_damper(self) -> OrificeDamper:
        """The fixed part, :attr:`orifice` (the damper with its valves shut)."""
        return self.orifice

    def kernel_values(self, gravity: float, m1: float = 1.0, m2: float = 1.0) -> list[float]:
        """The damper's entries of a packed row: its orifice's, its valves', the orifice force law.

        Parameters
        ----------
        gravity : float
            Gravitational acceleration [m/s^2] (the valves' opening thresholds).
        m1, m2 : float
            The car's masses [kg] (not read).

        Returns
        -------
        list of float
            The values of :data:`~smoothride.dampers.base.DAMPER_ENTRIES` [SI, entry by entry as
            smoothride.kernel.layout lists them].
        """
        down = NO_VALVE if self.down_valve is None else self.down_valve.kernel_values(-1, gravity)
        return [*self.orifice.orifice_values, *self.valve.kernel_values(1, gravity), *down, *NO_CONCEPT]

    def toml_table(self) -> TomlTable:
        """The orifice's table (:meth:`OrificeDamper.toml_table`) with ``type = "inertial_valve"``
        and the ``valve`` (and ``down_valve``) sub-tables.

        Returns
        -------
        dict of str to object
            Key -> a quantity's text with its SI unit, a factor [-], or a sub-table.
        """
        table = {**self.orifice.toml_table(), "type": "inertial_valve", "valve": self.valve.toml_table()}
        if self.down_valve is not None:
            table["down_valve"] = self.down_valve.toml_table()
        return table

    def plausible_ranges(self) -> dict[str, tuple[float, float, float, str]]:
        """The orifice's and the valves' values with their plausible ranges (a key holds one value:
        with a down valve, the down valve's valve values).

        Returns
        -------
        dict of str to tuple
            ``damper.KEY`` and ``valve.KEY`` -> (value, lower, upper, SI unit) [the unit's].
        """
        ranges = self.orifice.plausible_ranges()
        for valve in self.valves():
            if valve is not None:
                ranges.update(valve.plausible_ranges())
        return ranges

    def plausibility_messages(self, unsprung_mass: float) -> list[str]:
        """Messages for a valve not lighter than the wheel, a valve area larger than the piston, and
        a fixed orifice larger than the piston.

        Parameters
        ----------
        unsprung_mass : float
            The car's unsprung mass m2 [kg].

        Returns
        -------
        list of str
            One message per implausible pair.
        """
        messages = []
        piston_area = self.orifice.piston_area
        for valve in self.valves():
            if valve is None:
                continue
            if valve.mass >= unsprung_mass:
                messages.append(f"valve.mass = {valve.mass:.4g} kg is not lighter than the wheel "
                                f"({unsprung_mass:.4g} kg)")
            if valve.max_area > piston_area:
                messages.append(f"valve.max_area = {valve.max_area:.4g} m^2 is larger than the piston "
                                f"({piston_area:.4g} m^2)")
        return messages + self.orifice.plausibility_messages(unsprung_mass)
