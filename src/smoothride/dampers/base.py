"""What a quarter car asks of its damper, answered by the damper's own class.

Every damper derives from :class:`BaseDamper` and answers for itself: its entries in the kernel's
parameter row (:mod:`smoothride.kernel.layout`), its TOML table, its admittance where its force is
linear, its quadratic law where it has one, the ranges its values plausibly lie in, and its parts:
its orifice damper (``orifice_damper``) and its inertial valves (``valves()``), which a damper
concept (:class:`ConceptDamper`) has none of.  Nothing outside the damper's class asks which
class it is, so a new damper is its class, its force law in the kernel and its tests.

A damper's entries of a row are its orifice's (:data:`ORIFICE_ENTRIES`), its two valves'
(:data:`VALVE_ENTRIES`) and its concept's (:data:`CONCEPT_ENTRIES`), in that order
(:data:`DAMPER_ENTRIES`); a part the damper does not have holds the values that switch it off
(:data:`NO_ORIFICE`, :data:`NO_VALVE`, :data:`NO_CONCEPT`).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, ClassVar

from smoothride.kernel import layout as L

if TYPE_CHECKING:
    import numpy as np

#: the orifice's entries of a row, in the order of its kernel values
ORIFICE_ENTRIES = (L.P_A, L.P_AC, L.P_CV, L.P_CB, L.P_COMP, L.P_REB, L.P_FC, L.P_VC, L.P_FBO, L.P_BOR)
#: a valve's entries, offsets from the first of its block
VALVE_OFFSETS = (L.V_ON, L.V_P, L.V_RMAX, L.V_W2, L.V_CM, L.V_ATH, L.V_FVC, L.V_FVR)
#: both valves' entries: the upward valve's block, then the downward valve's
VALVE_ENTRIES = tuple(base + k for base in (L.P_VALVE1, L.P_VALVE2) for k in VALVE_OFFSETS)
#: the concept's entries (force law, coefficients, inertance, control law, actuator)
CONCEPT_ENTRIES = tuple(L.P_CONCEPT + k for k in range(L.N_CONCEPT_PARAMS))
#: the entries :meth:`BaseDamper.kernel_values` gives, in its order
DAMPER_ENTRIES = ORIFICE_ENTRIES + VALVE_ENTRIES + CONCEPT_ENTRIES
#: the orifice entries of a damper without an orifice: no orifice, no blow-off, no friction
NO_ORIFICE = [0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 1e-3, math.inf, 1.0]
#: the entries of an absent valve
NO_VALVE = [0.0] * len(VALVE_OFFSETS)
#: the concept entries of an orifice or inertial-valve damper
NO_CONCEPT = [float(L.DAMPER_ORIFICE), 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, math.inf]

#: a TOML table as :meth:`BaseDamper.toml_table` gives it: key -> a quantity's text with its unit, a
#: name, a dimensionless number, or a sub-table of those
TomlTable = dict[str, Any]


def quantity_text(value: float, unit: str) -> str:
    """A quantity as the TOML files write it: ``"0.000645 m^2"``, the value to full precision.

    Parameters
    ----------
    value : float
        The value [``unit``].
    unit : str
        Its unit, as :func:`smoothride.units.quantity` reads it.

    Returns
    -------
    str
        ``repr(value)``, a space and ``unit``.
    """
    return f"{value!r} {unit}"


def concept_values(entries: dict[int, float]) -> list[float]:
    """The kernel values of a damper concept: no orifice, no valves, and its concept entries.

    Parameters
    ----------
    entries : dict of int to float
        Layout index (one of :data:`CONCEPT_ENTRIES`) -> its value [SI, as
        smoothride.kernel.layout lists it]; the others keep :data:`NO_CONCEPT`'s.

    Returns
    -------
    list of float
        The values of :data:`DAMPER_ENTRIES` [SI, entry by entry as smoothride.kernel.layout lists them].
    """
    concept = list(NO_CONCEPT)
    for index, value in entries.items():
        concept[index - L.P_CONCEPT] = value
    return NO_ORIFICE + NO_VALVE + NO_VALVE + concept


class BaseDamper:
    """What every damper answers for itself (the damper records are frozen dataclasses deriving
    from it).

    A damper gives its kernel values, its TOML table and its plausible ranges; where it has a
    linear admittance or a quadratic law, or values implausible together, it says so by overriding
    the defaults here (none of them).  Each damper also names its parts, ``orifice_damper`` (the
    :class:`~smoothride.dampers.OrificeDamper` it is with its valves shut, or ``None``) and
    ``valves()`` (its upward and downward :class:`~smoothride.dampers.Valve`, or ``None`` each),
    typed by the class that has them (:class:`ConceptDamper` for those without).
    """

    #: whether :meth:`kernel_values` depends on the car's masses (a row cannot then take new
    #: masses without the damper's entries being packed again)
    kernel_uses_masses: ClassVar[bool] = False
    #: whether the damper has an inertial valve (opened by upward wheel acceleration)
    has_valve: ClassVar[bool] = False

    def kernel_values(self, gravity: float, m1: float = 1.0, m2: float = 1.0) -> list[float]:
        """The damper's entries of a packed parameter row, those of :data:`DAMPER_ENTRIES` in order.

        Parameters
        ----------
        gravity : float
            Gravitational acceleration g [m/s^2] (a valve's opening threshold).
        m1, m2 : float
            The car's sprung and unsprung masses [kg] (read where :attr:`kernel_uses_masses`).

        Returns
        -------
        list of float
            The values [SI, entry by entry as smoothride.kernel.layout lists them].
        """
        raise NotImplementedError(f"{type(self).__name__}.kernel_values")

    def toml_table(self) -> TomlTable:
        """The damper's ``[dampers.NAME]`` table, which :func:`smoothride.config.damper_from_table` reads back.

        Returns
        -------
        dict of str to object
            Key -> a quantity's text with its SI unit (:func:`quantity_text`), ``type``'s name, a
            dimensionless number, or a sub-table (a dict of those) such as ``valve``.
        """
        raise NotImplementedError(f"{type(self).__name__}.toml_table")

    def plausible_ranges(self) -> dict[str, tuple[float, float, float, str]]:
        """The damper's values that have a plausible range, each with its range.

        Returns
        -------
        dict of str to tuple
            ``table.key`` -> (value, lower, upper, SI unit) [the unit's]: values outside are
            warned about (:func:`smoothride.plausibility.plausibility_warnings`), not refused.
        """
        raise NotImplementedError(f"{type(self).__name__}.plausible_ranges")

    def plausibility_messages(self, unsprung_mass: float) -> list[str]:
        """Messages about values implausible together (a valve not lighter than the wheel, an area
        larger than the piston); none for a damper without such parts.

        Parameters
        ----------
        unsprung_mass : float
            The car's unsprung mass m2 [kg].

        Returns
        -------
        list of str
            One message per implausible pair.
        """
        return []

    def admittance(self, omega: np.ndarray) -> np.ndarray | None:
        """Y(j omega) of the damper branch, F = Y V, where its force is linear.

        Parameters
        ----------
        omega : ndarray
            Angular frequencies [rad/s].

        Returns
        -------
        ndarray or None
            Complex Y, the shape of ``omega`` [N s/m]; ``None`` for a nonlinear damper.
        """
        return None

    def quadratic_coefficients(self) -> tuple[float, float] | None:
        """(c1, c2) of a force F = r(V) (c1 V + c2 V |V|), r's compression and rebound values averaged.

        Returns
        -------
        tuple of float or None
            c1 [N s/m] and c2 [N s^2/m^2]; ``None`` where the force has no such law.
        """
        return None


class ConceptDamper(BaseDamper):
    """A damper concept: a force law of the kernel's own (linear, semi-active, inerter), without an
    orifice or valves."""

    @property
    def orifice_damper(self) -> None:
        """``None``: the concept has no orifice."""
        return None

    def valves(self) -> tuple[None, None]:
        """No valves.

        Returns
        -------
        valves : tuple of None
            ``(None, None)``.
        """
        return None, None
