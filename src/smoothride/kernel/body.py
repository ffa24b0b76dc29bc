"""The body and the wheel: their accelerations (eqs. 2.1 and 2.2) and the tire's force, held
where the tire cannot pull.

Every function reads its arrays at an offset and a stride, as :mod:`smoothride.kernel.model` says:
entry ``k`` of the parameter vector of a case is ``p[pi + k * n]``.
"""

from __future__ import annotations

from smoothride.kernel.compiler import HOT, njit
from smoothride.kernel.layout import (
    P_G,
    P_KT,
    P_LIFT,
    P_M1,
    P_M2,
)


@njit(**HOT)
def body_acceleration(force, spring, inv_m1):
    """x'' = (F + k (y - x)) / m1 [m/s^2] (eq. 2.1); ``spring`` is k (y - x).

    Parameters
    ----------
    force : float
        Damper force on the body F [N].
    spring : float
        Spring force on the body k (y - x) [N].
    inv_m1 : float
        1 / sprung mass [1/kg].

    Returns
    -------
    ax : float
        x'' [m/s^2].
    """
    return (force + spring) * inv_m1


@njit(**HOT)
def wheel_acceleration(tire, spring, force, inv_m2):
    """y'' = (Kt (z - y) - k (y - x) - F) / m2 [m/s^2] (eq. 2.2); ``tire`` is the tire force.

    Parameters
    ----------
    tire : float
        Tire force beyond the static load [N].
    spring : float
        Spring force on the body k (y - x) [N].
    force : float
        Damper force on the body F [N].
    inv_m2 : float
        1 / unsprung mass [1/kg].

    Returns
    -------
    ay : float
        y'' [m/s^2].
    """
    return ((tire - spring) - force) * inv_m2


@njit(**HOT)
def tire_force(z, y, p, pi, n, extras):
    """The tire's force beyond the static load, Kt (z - y) [N], held at -(m1 + m2) g where the
    tire cannot pull (with ``extras``); the static load [N]; and whether it is held there.

    Parameters
    ----------
    z : float
        Road height under the wheel z [m].
    y : float
        Wheel displacement y from static equilibrium [m].
    p : ndarray
        Packed parameters [SI, entry by entry as smoothride.kernel.layout lists them]; entry ``k`` of the case
        at ``p[pi + k * n]``.
    pi : int
        Offset of the case's entry 0 in ``p``.
    n : int
        Stride between the entries of one case in every array passed (1 for a single case, ``LANES`` in the
        batch kernel).
    extras : bool
        Whether wheel lift-off may be modelled (``P_LIFT``).

    Returns
    -------
    tire : float
        Tire force beyond the static load [N].
    static_load : float
        The static load (m1 + m2) g [N].
    held : bool
        Whether the tire is off the road (force held at -static_load).
    """
    tire = p[pi + P_KT * n] * (z - y)
    static_load = (p[pi + P_M1 * n] + p[pi + P_M2 * n]) * p[pi + P_G * n]
    held = False
    if extras:
        lift = p[pi + P_LIFT * n]
        if lift > 0.0 and tire < -static_load:
            tire = -static_load
            held = True
    return tire, static_load, held

