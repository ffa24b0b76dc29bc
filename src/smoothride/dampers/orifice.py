"""The conventional orifice damper (eqs. 2.3-2.5) and its optional blow-off valve."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

from smoothride.dampers.base import NO_CONCEPT, NO_VALVE, BaseDamper, TomlTable, quantity_text
from smoothride.errors import ParameterError
from smoothride.validation import in_range, non_negative, positive


def viscous_coefficient(piston_area, viscosity, hole_length, hole_diameter):
    """Hagen-Poiseuille viscous coefficient Cv = 32 A mu L / D^2 [N s/m] (eq. 2.3).

    Parameters
    ----------
    piston_area : numeric
        Effective piston area A (piston minus rod) [m^2].
    viscosity : numeric
        Dynamic viscosity of the oil mu [Pa s].
    hole_length, hole_diameter : numeric
        Length L and diameter D of each orifice hole [m].

    Returns
    -------
    cv : numeric
        Cv [N s/m].

    Notes
    -----
    The viscous force is F_v = Cv m V with m = A / Ac (eq. 2.3).
    """
    return 32.0 * piston_area * viscosity * hole_length / hole_diameter**2


def bernoulli_coefficient(piston_area, density, loss_coefficient=1.0):
    """Bernoulli coefficient Cb = C A rho / 2 [N s^2/m^2] (eq. 2.4).

    Parameters
    ----------
    piston_area : numeric
        Effective piston area A [m^2].
    density : numeric
        Oil density rho [kg/m^3].
    loss_coefficient : numeric
        Fraction C of the jet's kinetic energy that is lost [-]; 1 in the thesis.

    Returns
    -------
    cb : numeric
        Cb [N s^2/m^2].

    Notes
    -----
    The Bernoulli force is F_b = Cb m^2 V^2 sign(V) (eq. 2.4).
    """
    return loss_coefficient * piston_area * density / 2.0


def orifice_entries(piston_area, orifice_area, viscous_coefficient, bernoulli_coefficient, compression_factor,
                    rebound_factor, coulomb_friction, friction_velocity, blowoff) -> list:
    """The orifice's entries of a packed row (:data:`~smoothride.dampers.base.ORIFICE_ENTRIES`) from
    the fields of an :class:`OrificeDamper`, numbers or whole columns alike: eq. 2.5's
    coefficients, the asymmetry, the friction and the blow-off (an infinite force without one).

    Parameters
    ----------
    piston_area, orifice_area : numeric
        A and Ac [m^2].
    viscous_coefficient : numeric
        Cv [N s/m].
    bernoulli_coefficient : numeric
        Cb [N s^2/m^2].
    compression_factor, rebound_factor : numeric
        The force factors [-].
    coulomb_friction : numeric
        Dry friction force [N].
    friction_velocity : numeric
        Its regularisation velocity [m/s].
    blowoff : BlowOff or None
        The blow-off valve (or a record of columns with its ``pressure`` and ``slope_ratio``).

    Returns
    -------
    list
        The entries [SI, entry by entry as smoothride.kernel.layout lists them].
    """
    if blowoff is None:
        f_blow, slope = math.inf, 1.0
    else:
        f_blow, slope = blowoff.pressure * piston_area, blowoff.slope_ratio
    return [piston_area, orifice_area, viscous_coefficient, bernoulli_coefficient, compression_factor,
            rebound_factor, coulomb_friction, friction_velocity, f_blow, slope]


@dataclass(frozen=True)
class BlowOff:
    """A pressure-relief (blow-off) valve in parallel with the orifice.

    Above the set pressure the orifice force is relieved: the force keeps growing only with
    ``slope_ratio`` times the orifice law's growth (0 = ideal relief, force capped).

    Parameters
    ----------
    pressure : float
        Set pressure [Pa]; the blow-off force is pressure x piston area.
    slope_ratio : float
        Force growth above blow-off relative to below [-], in [0, 1].
    """

    pressure: float
    slope_ratio: float = 0.1

    def __post_init__(self) -> None:
        positive("blowoff.pressure", self.pressure, "Pa")
        in_range("blowoff.slope_ratio", self.slope_ratio, "-", 0.0, 1.0)

    def toml_table(self) -> TomlTable:
        """The ``[dampers.NAME.blowoff]`` table.

        Returns
        -------
        dict of str to object
            ``pressure`` with its unit, ``slope_ratio`` [-].
        """
        return {"pressure": quantity_text(self.pressure, "Pa"), "slope_ratio": self.slope_ratio}


@dataclass(frozen=True)
class OrificeDamper(BaseDamper):
    """Conventional hydraulic damper: F = c(V) [Cv m V + Cb m^2 V^2 sign(V)], m = A / Ac (eq. 2.5).

    Sign convention: V = y' - x' (wheel minus body velocity) is positive in compression, and F
    is the force on the body, upward positive, so F V >= 0 (the damper only absorbs energy).

    Parameters
    ----------
    piston_area : float
        Effective piston area A [m^2].
    orifice_area : float
        Total fixed orifice area Ac [m^2].
    viscous_coefficient : float
        Cv of eq. 2.3 [N s/m].
    bernoulli_coefficient : float
        Cb of eq. 2.4 [N s^2/m^2].
    compression_factor : float
        Multiplier of the orifice force in compression (V > 0) [-]; the thesis's shock #3
        has 0.5, i.e. R = 0.5 of eq. 2.13.
    rebound_factor : float
        Multiplier of the orifice force in rebound (V < 0) [-].
    coulomb_friction : float
        Dry friction force of the seals [N] (the lab rig's 1 lb), regularised as
        F_c tanh(V / friction_velocity).
    friction_velocity : float
        Regularisation velocity of the Coulomb friction [m/s].
    blowoff : BlowOff or None
        Optional blow-off valve.
    """

    piston_area: float
    orifice_area: float
    viscous_coefficient: float
    bernoulli_coefficient: float
    compression_factor: float = 1.0
    rebound_factor: float = 1.0
    coulomb_friction: float = 0.0
    friction_velocity: float = 1e-3
    blowoff: BlowOff | None = None

    def __post_init__(self) -> None:
        positive("damper.piston_area", self.piston_area, "m^2")
        positive("damper.orifice_area", self.orifice_area, "m^2")
        non_negative("damper.viscous_coefficient", self.viscous_coefficient, "N*s/m")
        non_negative("damper.bernoulli_coefficient", self.bernoulli_coefficient, "N*s^2/m^2")
        non_negative("damper.compression_factor", self.compression_factor, "-")
        non_negative("damper.rebound_factor", self.rebound_factor, "-")
        non_negative("damper.coulomb_friction", self.coulomb_friction, "N")
        positive("damper.friction_velocity", self.friction_velocity, "m/s")
        if self.blowoff is not None and not isinstance(self.blowoff, BlowOff):
            raise TypeError("damper.blowoff must be a BlowOff or None")

    @classmethod
    def from_geometry(
        cls,
        *,
        piston_area: float,
        holes: int,
        hole_diameter: float,
        hole_length: float,
        viscosity: float,
        density: float,
        loss_coefficient: float = 1.0,
        viscous_correction: float = 1.0,
        bernoulli_correction: float = 1.0,
        **options,
    ) -> OrificeDamper:
        """Damper whose Cv, Cb and Ac follow from its holes and oil (eqs. 2.3, 2.4, 3.1).

        Parameters
        ----------
        piston_area : float
            Effective piston area A [m^2].
        holes : int
            Number of orifice holes [-].
        hole_diameter, hole_length : float
            Diameter D and length L of each hole [m].
        viscosity : float
            Dynamic viscosity of the oil [Pa s].
        density : float
            Oil density [kg/m^3].
        loss_coefficient : float
            C of eq. 2.4 [-].
        viscous_correction, bernoulli_correction : float
            Experimental factors of eq. 3.1 (0.92 and 0.79 for the thesis's lab damper) [-].
        **options
            Any other :class:`OrificeDamper` field (asymmetry, friction, blow-off).

        Returns
        -------
        damper : OrificeDamper
            The damper.
        """
        if isinstance(holes, bool) or not isinstance(holes, int) or holes < 1:
            raise ParameterError(f"damper.holes = {holes!r} must be a whole number >= 1")
        positive("damper.hole_diameter", hole_diameter, "m")
        positive("damper.hole_length", hole_length, "m")
        positive("damper.viscosity", viscosity, "Pa*s")
        positive("damper.density", density, "kg/m^3")
        positive("damper.loss_coefficient", loss_coefficient, "-")
        positive("damper.viscous_correction", viscous_correction, "-")
        positive("damper.bernoulli_correction", bernoulli_correction, "-")
        return cls(
            piston_area=piston_area,
            orifice_area=holes * math.pi * hole_diameter**2 / 4.0,
            viscous_coefficient=viscous_correction
            * viscous_coefficient(piston_area, viscosity, hole_length, hole_diameter),
            bernoulli_coefficient=bernoulli_correction
            * bernoulli_coefficient(piston_area, density, loss_coefficient),
            **options,
        )

    @property
    def orifice_ratio(self) -> float:
        """m = A / Ac [-] (eq. 2.3)."""
        return self.piston_area / self.orifice_area

    @cached_property
    def orifice_values(self) -> tuple[float, ...]:
        """The orifice's entries of a packed row (:func:`orifice_entries` of its fields), made once:
        many cars of a batch share one orifice [SI, entry by entry as smoothride.kernel.layout lists them]."""
        return tuple(orifice_entries(self.piston_area, self.orifice_area, self.viscous_coefficient,
                                     self.bernoulli_coefficient, self.compression_factor, self.rebound_factor,
                                     self.coulomb_friction, self.friction_velocity, self.blowoff))

    def kernel_values(self, gravity: float, m1: float = 1.0, m2: float = 1.0) -> list[float]:
        """The damper's entries of a packed row: its orifice's, no valves, the orifice force law.

        Parameters
        ----------
        gravity : float
            Gravitational acceleration [m/s^2] (not read: no valve).
        m1, m2 : float
            The car's masses [kg] (not read).

        Returns
        -------
        list of float
            The values of :data:`~smoothride.dampers.base.DAMPER_ENTRIES` [SI, entry by entry as
            smoothride.kernel.layout lists them].
        """
        return [*self.orifice_values, *NO_VALVE, *NO_VALVE, *NO_CONCEPT]

    def toml_table(self) -> TomlTable:
        """The ``[dampers.NAME]`` table of ``type = "orifice"``: the coefficients, the friction
        where there is some, the ``blowoff`` sub-table where there is one.

        Returns
        -------
        dict of str to object
            Key -> a quantity's text with its SI unit, or a factor [-].
        """
        table: TomlTable = {
            "type": "orifice",
            "piston_area": quantity_text(self.piston_area, "m^2"),
            "orifice_area": quantity_text(self.orifice_area, "m^2"),
            "viscous_coefficient": quantity_text(self.viscous_coefficient, "N*s/m"),
            "bernoulli_coefficient": quantity_text(self.bernoulli_coefficient, "N*s^2/m^2"),
            "compression_factor": self.compression_factor,
            "rebound_factor": self.rebound_factor,
        }
        if self.coulomb_friction > 0.0:
            table["coulomb_friction"] = quantity_text(self.coulomb_friction, "N")
            table["friction_velocity"] = quantity_text(self.friction_velocity, "m/s")
        if self.blowoff is not None:
            table["blowoff"] = self.blowoff.toml_table()
        return table

    def plausible_ranges(self) -> dict[str, tuple[float, float, float, str]]:
        """The piston area and the coefficients, with their plausible ranges.

        Returns
        -------
        dict of str to tuple
            ``damper.KEY`` -> (value, lower, upper, SI unit) [m^2, N s/m, N s^2/m^2].
        """
        return {"damper.piston_area": (self.piston_area, 1.0e-5, 1.0e-2, "m^2"),
                "damper.viscous_coefficient": (self.viscous_coefficient, 1.0e-3, 1.0e5, "N*s/m"),
                "damper.bernoulli_coefficient": (self.bernoulli_coefficient, 0.0, 1.0e4, "N*s^2/m^2")}

    def plausibility_messages(self, unsprung_mass: float) -> list[str]:
        """A message when the fixed orifice is larger than the piston.

        Parameters
        ----------
        unsprung_mass : float
            The car's unsprung mass [kg] (not read).

        Returns
        -------
        list of str
            The message, or none.
        """
        if self.orifice_area > self.piston_area:
            return [f"damper.orifice_area = {self.orifice_area:.4g} m^2 is larger than the piston "
                    f"({self.piston_area:.4g} m^2)"]
        return []

    @property
    def orifice_damper(self) -> OrificeDamper:
        """The damper itself."""
        return self

    def valves(self) -> tuple[None, None]:
        """No valves.

        Returns
        -------
        valves : tuple of None
            ``(None, None)``.
        """
        return None, None

    def quadratic_coefficients(self) -> tuple[float, float] | None:
        """c1 = Cv m and c2 = Cb m^2 (eq. 2.5, m = A / Ac), times the mean of the compression and
        rebound factors; ``None`` with Coulomb friction or a blow-off.

        Returns
        -------
        tuple of float or None
            c1 [N s/m] and c2 [N s^2/m^2].
        """
        if self.coulomb_friction != 0.0 or self.blowoff is not None:
            return None
        m, r = self.orifice_ratio, 0.5 * (self.compression_factor + self.rebound_factor)
        return r * self.viscous_coefficient * m, r * self.bernoulli_coefficient * m**2

