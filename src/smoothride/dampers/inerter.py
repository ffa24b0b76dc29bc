"""Suspensions with an inerter (Smith 2002): beside the damper, or in series with it.

An inerter is a two-terminal element whose force is proportional to the relative acceleration
of its terminals, F = b (y'' - x''), b being its inertance [kg].  It stores the kinetic energy
b (y' - x')^2 / 2 and dissipates nothing.  In both layouts the suspension spring k stays in
parallel with the branch.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from smoothride.dampers.base import ConceptDamper, TomlTable, concept_values, quantity_text
from smoothride.kernel import layout as L
from smoothride.validation import non_negative, positive


class _Inerter(ConceptDamper):
    """What both inerter layouts share: an inertance b and a damping c, and their table."""

    inertance: float
    damping: float
    #: the ``type`` of the damper's TOML table
    TOML_TYPE: ClassVar[str]

    def toml_table(self) -> TomlTable:
        """The ``[dampers.NAME]`` table: ``type``, ``inertance`` and ``damping``.

        Returns
        -------
        dict of str to object
            ``type`` and the quantities' texts with their units.
        """
        return {"type": self.TOML_TYPE, "inertance": quantity_text(self.inertance, "kg"),
                "damping": quantity_text(self.damping, "N*s/m")}

    def plausible_ranges(self) -> dict[str, tuple[float, float, float, str]]:
        """c and b with their plausible ranges.

        Returns
        -------
        dict of str to tuple
            ``damper.damping`` and ``damper.inertance`` -> (value, lower, upper, SI unit) [N s/m, kg].
        """
        return {"damper.damping": (self.damping, 1.0, 1.0e6, "N*s/m"),
                "damper.inertance": (self.inertance, 0.0, 1.0e4, "kg")}


@dataclass(frozen=True)
class ParallelInerterDamper(_Inerter):
    """An inerter b in parallel with a linear damper c (and the spring): the layout of Smith (2002).

        F = c V + b V',    V = y' - x'

    The inerter couples the two masses: the mass matrix becomes [[m1 + b, -b], [-b, m2 + b]],
    which the kernel solves exactly.  With b = 0 this is :class:`~smoothride.dampers.LinearDamper`.

    Parameters
    ----------
    inertance : float
        b [kg].
    damping : float
        c [N s/m].

    References
    ----------
    M. C. Smith, "Synthesis of mechanical networks: the inerter", IEEE Trans. Automatic Control
    47(10), 2002, 1648-1662.
    """

    inertance: float
    damping: float
    TOML_TYPE: ClassVar[str] = "inerter_parallel"
    #: the inerter's gain 1 / (1 + b (1/m1 + 1/m2)) follows the masses
    kernel_uses_masses: ClassVar[bool] = True

    def __post_init__(self) -> None:
        non_negative("damper.inertance", self.inertance, "kg")
        non_negative("damper.damping", self.damping, "N*s/m")

    def kernel_values(self, gravity: float, m1: float = 1.0, m2: float = 1.0) -> list[float]:
        """The damper's entries of a packed row: c, b and the gain 1 / (1 + b (1/m1 + 1/m2)) of the
        coupled mass matrix.

        Parameters
        ----------
        gravity : float
            Gravitational acceleration [m/s^2] (not read).
        m1, m2 : float
            The car's sprung and unsprung masses [kg].

        Returns
        -------
        list of float
            The values of :data:`~smoothride.dampers.base.DAMPER_ENTRIES` [SI, entry by entry as
            smoothride.kernel.layout lists them].
        """
        b = self.inertance
        return concept_values({L.P_KIND: L.DAMPER_INERTER_PARALLEL, L.P_C: self.damping, L.P_B: b,
                               L.P_INERTER_GAIN: 1.0 / (1.0 + b * (1.0 / m1 + 1.0 / m2))})

    def admittance(self, omega: np.ndarray) -> np.ndarray:
        """Y = c + j omega b.

        Parameters
        ----------
        omega : ndarray
            Angular frequencies [rad/s].

        Returns
        -------
        ndarray
            Complex Y, the shape of ``omega`` [N s/m].
        """
        s = 1j * omega
        return self.damping + s * self.inertance


@dataclass(frozen=True)
class SeriesInerterDamper(_Inerter):
    """An inerter b in series with a linear damper c, the pair in parallel with the spring
    (one of the series layouts of Smith & Wang 2004).

    The node between the two is massless, so the same force passes both; with q the inerter's
    relative velocity (compression positive), a state of the model:

        F = c (V - q) = b q'

    As b grows this tends to :class:`~smoothride.dampers.LinearDamper` c; with b -> 0 the branch
    carries no force.  The inerter stores b q^2 / 2.

    Parameters
    ----------
    inertance : float
        b [kg], > 0.
    damping : float
        c [N s/m].

    References
    ----------
    M. C. Smith and F.-C. Wang, "Performance benefits in passive vehicle suspensions employing
    inerters", Vehicle System Dynamics 42(4), 2004, 235-257.
    """

    inertance: float
    damping: float
    TOML_TYPE: ClassVar[str] = "inerter_series"

    def __post_init__(self) -> None:
        positive("damper.inertance", self.inertance, "kg")
        non_negative("damper.damping", self.damping, "N*s/m")

    def kernel_values(self, gravity: float, m1: float = 1.0, m2: float = 1.0) -> list[float]:
        """The damper's entries of a packed row: c, b and 1 / b.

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
        b = self.inertance
        return concept_values({L.P_KIND: L.DAMPER_INERTER_SERIES, L.P_C: self.damping, L.P_B: b,
                               L.P_INV_B: 1.0 / b})

    def admittance(self, omega: np.ndarray) -> np.ndarray:
        """1/Y = 1/c + 1/(j omega b): Y = c j omega b / (c + j omega b).

        Parameters
        ----------
        omega : ndarray
            Angular frequencies [rad/s].

        Returns
        -------
        ndarray
            Complex Y, the shape of ``omega`` [N s/m].
        """
        s = 1j * omega
        c, b = self.damping, self.inertance
        return c * s * b / (c + s * b)
