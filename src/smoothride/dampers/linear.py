"""The linear (viscous) damper, F = c V: the textbook baseline."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from smoothride.dampers.base import ConceptDamper, TomlTable, concept_values, quantity_text
from smoothride.kernel import layout as L
from smoothride.validation import non_negative


@dataclass(frozen=True)
class LinearDamper(ConceptDamper):
    """Linear damper: F = c V.

    Sign convention: V = y' - x' (wheel minus body velocity) is positive in compression, and F
    is the force on the body, upward positive, so F V = c V^2 >= 0.

    Parameters
    ----------
    coefficient : float
        Damping coefficient c [N s/m].
    """

    coefficient: float

    def __post_init__(self) -> None:
        non_negative("damper.coefficient", self.coefficient, "N*s/m")

    def kernel_values(self, gravity: float, m1: float = 1.0, m2: float = 1.0) -> list[float]:
        """The damper's entries of a packed row: the linear force law and c.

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
        return concept_values({L.P_KIND: L.DAMPER_LINEAR, L.P_C: self.coefficient})

    def toml_table(self) -> TomlTable:
        """The ``[dampers.NAME]`` table of ``type = "passive_linear"``.

        Returns
        -------
        dict of str to object
            ``type`` and ``coefficient`` with its unit.
        """
        return {"type": "passive_linear", "coefficient": quantity_text(self.coefficient, "N*s/m")}

    def plausible_ranges(self) -> dict[str, tuple[float, float, float, str]]:
        """c with its plausible range.

        Returns
        -------
        dict of str to tuple
            ``damper.coefficient`` -> (value, lower, upper, SI unit) [N s/m].
        """
        return {"damper.coefficient": (self.coefficient, 1.0, 1.0e6, "N*s/m")}

    def admittance(self, omega: np.ndarray) -> np.ndarray:
        """Y = c at every frequency.

        Parameters
        ----------
        omega : ndarray
            Angular frequencies [rad/s].

        Returns
        -------
        ndarray
            Complex Y, the shape of ``omega`` [N s/m].
        """
        return np.full(omega.shape, self.coefficient, dtype=complex)

    def quadratic_coefficients(self) -> tuple[float, float]:
        """c1 = c and c2 = 0.

        Returns
        -------
        tuple of float
            c1 [N s/m] and c2 [N s^2/m^2].
        """
        return self.coefficient, 0.0
