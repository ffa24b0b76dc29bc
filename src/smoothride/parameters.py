"""The names of what a study, a sweep or an identification may vary on a car, and the one way to set
them (:func:`apply`, a car per case).

:data:`PARAMETERS` are a study file's; :data:`EXTRA_PARAMETERS` are record fields a columnar table
may set beyond them, which identification fits; :data:`COLUMN_PARAMETERS` is both.  Column by
column, without a car per case, the same values are run by :func:`smoothride.batch.run_columns`.
"""

from __future__ import annotations

from dataclasses import (
    replace,
)
from functools import (
    lru_cache,
)

from smoothride.dampers import (
    BlowOff,
    InertialValveDamper,
    OrificeDamper,
)
from smoothride.design import (
    equations as eq,
)
from smoothride.design.procedure import (
    retune_valve,
)
from smoothride.errors import (
    ConfigError,
    ParameterError,
)
from smoothride.units import (
    quantity,
)
from smoothride.vehicles import (
    QuarterCar,
)

#: parameters a study may vary: path -> SI unit
PARAMETERS = {
    "vehicle.sprung_mass": "kg",
    "vehicle.unsprung_mass": "kg",
    "vehicle.suspension_rate": "N/m",
    "vehicle.tire_rate": "N/m",
    "damper.piston_area": "m^2",
    "damper.orifice_area": "m^2",
    "damper.viscous_coefficient": "N*s/m",
    "damper.bernoulli_coefficient": "N*s^2/m^2",
    "damper.compression_factor": "dimensionless",
    "valve.natural_frequency": "rad/s",
    "valve.damping_ratio": "dimensionless",
    "valve.area_ratio": "dimensionless",
    "valve.mass": "kg",
}
#: record fields a columnar table (:func:`smoothride.batch.run_columns`) may set beyond
#: a study's parameters, which identification fits (a measurement can tell them): the valve's
#: travel and preload, the orifice's rebound factor, Coulomb friction and blow-off valve: path ->
#: SI unit
EXTRA_PARAMETERS = {
    "valve.max_opening": "m",
    "valve.preload_force": "N",
    "damper.rebound_factor": "dimensionless",
    "damper.coulomb_friction": "N",
    "blowoff.pressure": "Pa",
    "blowoff.slope_ratio": "dimensionless",
}
#: every name a columnar table may hold: path -> SI unit
COLUMN_PARAMETERS = {**PARAMETERS, **EXTRA_PARAMETERS}
#: how a valve's travel follows its frequency (``base.valve_travel``)
VALVE_TRAVEL = ("needed", "fixed")


def sizing_options(raw: dict) -> tuple[str, float]:
    """The study's valve sizing options: ``base.valve_travel`` and ``base.design_step`` [m].

    Parameters
    ----------
    raw : dict
        The study's tables as read from TOML.

    Returns
    -------
    valve_travel : str
        ``"needed"`` or ``"fixed"``.
    design_step : float
        s_t [m].

    Raises
    ------
    ConfigError
        For another ``valve_travel``.
    """
    base = raw.get("base", {})
    travel = base.get("valve_travel", "needed")
    if travel not in VALVE_TRAVEL:
        raise ConfigError(f"base.valve_travel = {travel!r} must be 'needed' or 'fixed'")
    return travel, _design_step(base.get("design_step", "1 in"))


@lru_cache(maxsize=16)
def _design_step(text) -> float:
    """The design step in metres (converted once: pint costs ~0.4 ms a call)."""
    return quantity(text, "m", "base.design_step")


def apply(car: QuarterCar, names, row, raw: dict) -> QuarterCar:
    """``car`` with the parameters ``names`` set to ``row`` (SI); valve travel re-sized if asked.

    With ``base.valve_travel = "needed"`` the valve is re-tuned as the thesis's program sizes it
    (:func:`smoothride.design.procedure.retune_valve`: r_max = A2/omega_n^2, eqs. 2.15-2.17);
    with ``"fixed"`` only K and C follow from omega_n and zeta (eq. 2.8) and r_max is kept.  The
    fields of :data:`~smoothride.parameters.EXTRA_PARAMETERS` (not a study file's, but a
    columnar table's and identification's) are set after that: the valve's travel and preload,
    the orifice's rebound factor, Coulomb friction and blow-off (made, slope ratio 0.1, where the
    damper has none).

    Parameters
    ----------
    car : QuarterCar
        The base car.
    names : tuple of str
        The varied parameters, keys of :data:`smoothride.parameters.COLUMN_PARAMETERS`.
    row : array_like
        One case's values, in the SI unit :data:`~smoothride.parameters.COLUMN_PARAMETERS` gives each
        name [kg, N/m, m^2, N s/m, N s^2/m^2, rad/s or -].
    raw : dict
        The study's tables as read from TOML (its ``[base]`` sizing options).

    Returns
    -------
    QuarterCar
        The case's car (``car`` itself where nothing of it changes).

    Raises
    ------
    ParameterError
        If a value is refused, or valve parameters are varied on a car without a valve.
    """
    return _apply(car, names, row, *sizing_options(raw))


def _apply(car: QuarterCar, names, row, travel: str, design_step: float) -> QuarterCar:
    """:func:`apply` with the sizing options given (``travel``, ``design_step`` [m])."""
    values = dict(zip(names, (float(v) for v in row)))
    extra = {k: values.pop(k) for k in list(values) if k in EXTRA_PARAMETERS}
    if values or not extra:  # extras alone keep the valve: sizing it re-derives K and C from its frequency
        car = _apply_study(car, values, travel, design_step)
    return _apply_extra(car, extra) if extra else car


def _apply_extra(car: QuarterCar, extra: dict) -> QuarterCar:
    """``car`` with the fields of :data:`~smoothride.parameters.EXTRA_PARAMETERS` in ``extra``
    set (SI): the valve's travel and preload, the orifice's rebound factor and Coulomb friction,
    and its blow-off, made (slope ratio 0.1) where the damper has none."""
    damper = car.damper
    own = damper.orifice_damper
    valve, down_valve = damper.valves()
    if own is None:
        raise ParameterError(f"{next(iter(extra))}: the damper has no orifice (a {type(damper).__name__})")
    orifice: OrificeDamper = own
    fields = {k.split(".", 1)[1]: v for k, v in extra.items() if k.startswith("damper.")}
    if fields:
        orifice = replace(orifice, **fields)
    blow = {k.split(".", 1)[1]: v for k, v in extra.items() if k.startswith("blowoff.")}
    if blow:
        current = orifice.blowoff
        if current is None:
            if "pressure" not in blow:
                raise ParameterError("blowoff.slope_ratio is set but the damper has no blow-off valve; set "
                                     "blowoff.pressure too")
            current = BlowOff(blow["pressure"])
        orifice = replace(orifice, blowoff=replace(current, **blow))
    valve_fields = {k.split(".", 1)[1]: v for k, v in extra.items() if k.startswith("valve.")}
    if valve_fields:
        if valve is None:
            raise ParameterError(f"{next(iter(valve_fields))}: the damper has no valve")
        valve = replace(valve, **valve_fields)
    if valve is None:
        return car.with_damper(orifice)
    return car.with_damper(InertialValveDamper(orifice, valve, down_valve))


def _apply_study(car: QuarterCar, values: dict, travel: str, design_step: float) -> QuarterCar:
    """``car`` with the study parameters ``values`` (name -> SI value) set, sized as :func:`apply` says."""
    vehicle = {k.split(".", 1)[1]: v for k, v in values.items() if k.startswith("vehicle.")}
    damper_fields = {k.split(".", 1)[1]: v for k, v in values.items() if k.startswith("damper.")}
    valve_fields = {k.split(".", 1)[1]: v for k, v in values.items() if k.startswith("valve.")}
    # a record is only re-made (and re-checked) where something of it changes
    car = replace(car, **vehicle) if vehicle else car
    damper = car.damper
    if not isinstance(damper, InertialValveDamper):
        changed = replace(damper, **damper_fields) if damper_fields else damper
        if valve_fields:
            raise ParameterError("valve parameters are varied but the base damper has no valve")
        return car.with_damper(changed) if changed is not damper else car
    orifice = replace(damper.orifice, **damper_fields) if damper_fields else damper.orifice
    valve = damper.valve
    mass = valve_fields.get("mass", valve.mass)
    wn = valve_fields.get("natural_frequency", valve.natural_frequency)
    zeta = valve_fields.get("damping_ratio", valve.damping_ratio)
    ratio = valve_fields.get("area_ratio", valve.max_area / damper.orifice.orifice_area)
    if travel == "needed":  # the thesis program's sizing, with the new Ac, mass and frequency
        if mass != valve.mass:
            valve = replace(valve, mass=mass)
        if valve is not damper.valve or orifice is not damper.orifice:
            car = car.with_damper(InertialValveDamper(orifice, valve, damper.down_valve))
        return retune_valve(car, wn, area_ratio=ratio, damping_ratio=zeta, design_step=design_step)
    spring_rate, damping = eq.valve_spring_and_damping(mass, wn, zeta)
    valve = replace(valve, mass=mass, spring_rate=spring_rate, damping=damping, max_area=ratio * orifice.orifice_area)
    return car.with_damper(InertialValveDamper(orifice, valve, damper.down_valve))
