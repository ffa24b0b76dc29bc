"""TOML configuration: vehicles and dampers with units, converted to SI records once.

A file may hold a ``[vehicle]`` table, and one ``[dampers.NAME]`` table per damper to compare::

    [vehicle]
    sprung_mass = "3.0 lbf*s^2/in"     # or "525 kg"
    unsprung_mass = "0.3 lbf*s^2/in"
    suspension_rate = "100 lbf/in"
    tire_rate = "1200 lbf/in"
    tire_can_lift = false

    [dampers.soft]
    type = "orifice"                   # or "inertial_valve"
    piston_area = "1 in^2"
    orifice_area = "0.014 in^2"
    viscous_coefficient = "0.1 lbf*s/in"
    bernoulli_coefficient = "0.0001 lbf*s^2/in^2"
    compression_factor = 0.5

Instead of ``orifice_area``/``viscous_coefficient``/``bernoulli_coefficient`` a damper may give
its geometry and oil: ``holes``, ``hole_diameter``, ``hole_length``, ``viscosity``, ``density``
and optionally ``loss_coefficient``, ``viscous_correction``, ``bernoulli_correction`` (eqs.
2.3, 2.4, 3.1).  Optional: ``rebound_factor``, ``coulomb_friction``, ``friction_velocity``, a
``[dampers.NAME.blowoff]`` table (``pressure``, ``slope_ratio``), and for an inertial-valve
damper a ``[dampers.NAME.valve]`` table (and optionally ``down_valve``) with ``mass``,
``spring_rate`` or ``natural_frequency``, ``damping`` or ``damping_ratio``, ``max_area``,
``max_opening``, and optionally ``preload_force``, ``flow_coefficient``,
``flow_coefficient_rebound``.  Unknown keys are errors.

The tables are the models below (:class:`CarFile`); every dimensional value needs a unit.  Their
JSON Schema ships as ``smoothride/schemas/car.schema.json``.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Literal

from pydantic import Field, StrictBool, StrictInt

from smoothride.dampers import (
    AccelerationDrivenDamper,
    Actuator,
    BlowOff,
    Damper,
    GroundhookDamper,
    InertialValveDamper,
    LinearDamper,
    MixedSkyhookADDDamper,
    OrificeDamper,
    ParallelInerterDamper,
    SeriesInerterDamper,
    SkyhookDamper,
    Valve,
)
from smoothride.design.equations import MAX_DAMPING_RATIO, VALVE_DAMPING_RATIO, valve_spring_and_damping
from smoothride.errors import ConfigError, ParameterError
from smoothride.schemas import AngularFrequency, Quantity, Table, tagged, validate
from smoothride.validation import positive
from smoothride.vehicles import QuarterCar


class VehicleTable(Table):
    """The quarter car: ``[vehicle]``."""

    sprung_mass: Annotated[float, Quantity("kg")] = Field(description="m1, the body's share on this wheel")
    unsprung_mass: Annotated[float, Quantity("kg")] = Field(description="m2, wheel, tire and axle")
    suspension_rate: Annotated[float, Quantity("N/m")] = Field(description="k, the suspension spring")
    tire_rate: Annotated[float, Quantity("N/m")] = Field(description="Kt, the tire's vertical stiffness")
    tire_can_lift: StrictBool = Field(False, description="whether the tire may leave the road")
    gravity: Annotated[float | None, Quantity("m/s^2")] = Field(None, description="g (default: standard gravity)")


class BlowOffTable(Table):
    """A blow-off valve: ``[dampers.NAME.blowoff]``."""

    pressure: Annotated[float, Quantity("Pa")] = Field(description="pressure at which it opens")
    slope_ratio: Annotated[float | None, Quantity("dimensionless")] = Field(
        None, description="slope after / before opening (0.1)")


class ValveTable(Table):
    """An inertial valve: ``[dampers.NAME.valve]`` or ``[dampers.NAME.down_valve]``."""

    mass: Annotated[float, Quantity("kg")] = Field(description="M, the valve's mass")
    spring_rate: Annotated[float | None, Quantity("N/m")] = Field(None, description="K (or give natural_frequency)")
    natural_frequency: Annotated[float | None, Quantity("rad/s")] = Field(
        None, description="omega_n = sqrt(K/M) (or spring_rate)")
    damping: Annotated[float | None, Quantity("N*s/m")] = Field(None, description="C (or give damping_ratio)")
    damping_ratio: Annotated[float | None, Quantity("dimensionless")] = Field(
        None, description=f"zeta = C / (2 sqrt(K M)) (default {VALVE_DAMPING_RATIO}, or give damping)")
    max_area: Annotated[float, Quantity("m^2")] = Field(description="Av_max, the valve's flow area when fully open")
    max_opening: Annotated[float, Quantity("m")] = Field(description="r_max, the valve travel to full opening")
    preload_force: Annotated[float | None, Quantity("N")] = Field(
        None, description="spring preload (default: the valve's weight)")
    flow_coefficient: Annotated[float | None, Quantity("N*s^2/m^2")] = Field(
        None, description="f_v, the flow force on the valve")
    flow_coefficient_rebound: Annotated[float | None, Quantity("N*s^2/m^2")] = Field(
        None, description="f_v in rebound (default: f_v)")


class DamperTable(Table):
    """A damper: ``[dampers.NAME]``: the coefficients, or the hole geometry and the oil."""

    type: Literal["orifice", "inertial_valve"] | None = Field(
        None, description="default: inertial_valve if there is a valve table, else orifice")
    piston_area: Annotated[float, Quantity("m^2")] = Field(description="A, the effective piston area")
    compression_factor: Annotated[float | None, Quantity("dimensionless")] = Field(
        None, description="force factor in compression (1)")
    rebound_factor: Annotated[float | None, Quantity("dimensionless")] = Field(
        None, description="force factor in rebound (1)")
    coulomb_friction: Annotated[float | None, Quantity("N")] = Field(None, description="dry friction force (0)")
    friction_velocity: Annotated[float | None, Quantity("m/s")] = Field(
        None, description="velocity over which friction builds up")
    orifice_area: Annotated[float | None, Quantity("m^2")] = Field(None, description="Ac, the orifice's flow area")
    viscous_coefficient: Annotated[float | None, Quantity("N*s/m")] = Field(
        None, description="Cv, the laminar force coefficient")
    bernoulli_coefficient: Annotated[float | None, Quantity("N*s^2/m^2")] = Field(
        None, description="Cb, the turbulent coefficient")
    holes: StrictInt | None = Field(None, ge=1, description="number of orifice holes (eq. 3.1)")
    hole_diameter: Annotated[float | None, Quantity("m")] = Field(None, description="D of each hole")
    hole_length: Annotated[float | None, Quantity("m")] = Field(None, description="L of each hole")
    viscosity: Annotated[float | None, Quantity("Pa*s")] = Field(None, description="dynamic viscosity of the oil")
    density: Annotated[float | None, Quantity("kg/m^3")] = Field(None, description="density of the oil")
    loss_coefficient: Annotated[float | None, Quantity("dimensionless")] = Field(None, description="C of eq. 2.4 (1)")
    viscous_correction: Annotated[float | None, Quantity("dimensionless")] = Field(
        None, description="factor on Cv, eq. 3.1 (1)")
    bernoulli_correction: Annotated[float | None, Quantity("dimensionless")] = Field(
        None, description="factor on Cb, eq. 3.1 (1)")
    blowoff: BlowOffTable | None = Field(None, description="a blow-off valve")
    valve: ValveTable | None = Field(None, description="the inertial valve (type = inertial_valve)")
    down_valve: ValveTable | None = Field(None, description="a second valve, for the double-acting damper")


class LinearTable(Table):
    """A linear damper: ``[dampers.NAME]`` with ``type = "passive_linear"``: F = c V."""

    type: Literal["passive_linear"] = Field(description="passive_linear")
    coefficient: Annotated[float, Quantity("N*s/m")] = Field(description="c, the damping coefficient")


class _SemiActiveTable(Table):
    """The keys every semi-active damper has."""

    min_coefficient: Annotated[float, Quantity("N*s/m")] = Field(description="c_min, the softest setting")
    max_coefficient: Annotated[float, Quantity("N*s/m")] = Field(description="c_max, the stiffest setting")
    actuator_bandwidth: Annotated[float | None, AngularFrequency()] = Field(
        None, description="the actuator's first-order lag, e.g. \"20 Hz\" (default 20 Hz) [rad/s or Hz]")
    rate_limit: Annotated[float | None, Quantity("N/m")] = Field(
        None, description="largest rate of change of the damping coefficient, N*s/m per s (default none)")


class SkyhookTable(_SemiActiveTable):
    """A skyhook damper: ``type = "skyhook"`` (two-state, or continuous with sky_coefficient)."""

    type: Literal["skyhook"] = Field(description="skyhook")
    sky_coefficient: Annotated[float | None, Quantity("N*s/m")] = Field(
        None, description="c_sky of the continuous clipped law (default: the two-state law)")


class GroundhookTable(_SemiActiveTable):
    """A groundhook damper: ``type = "groundhook"`` (two-state, or continuous with ground_coefficient)."""

    type: Literal["groundhook"] = Field(description="groundhook")
    ground_coefficient: Annotated[float | None, Quantity("N*s/m")] = Field(
        None, description="c_ground of the continuous clipped law (default: the two-state law)")


class AddTable(_SemiActiveTable):
    """An acceleration-driven damper: ``type = "add"`` (Savaresi et al. 2005)."""

    type: Literal["add"] = Field(description="add")


class ShAddTable(_SemiActiveTable):
    """A mixed skyhook-ADD damper: ``type = "sh_add"`` (Savaresi & Spelta 2007)."""

    type: Literal["sh_add"] = Field(description="sh_add")
    crossover_frequency: Annotated[float, AngularFrequency()] = Field(
        description="alpha, skyhook below it and ADD above, e.g. \"1.5 Hz\" [rad/s or Hz]")


class InerterTable(Table):
    """An inerter with a linear damper: ``type = "inerter_parallel"`` (beside it) or
    ``"inerter_series"`` (in series with it), the spring in parallel."""

    type: Literal["inerter_parallel", "inerter_series"] = Field(description="inerter_parallel or inerter_series")
    inertance: Annotated[float, Quantity("kg")] = Field(description="b, the inerter's inertance")
    damping: Annotated[float, Quantity("N*s/m")] = Field(description="c, the damper's coefficient")


#: the table of each damper ``type`` (an orifice or inertial-valve damper without one)
DAMPER_TABLES: dict[str, type[Table]] = {
    "orifice": DamperTable, "inertial_valve": DamperTable, "passive_linear": LinearTable,
    "skyhook": SkyhookTable, "groundhook": GroundhookTable, "add": AddTable, "sh_add": ShAddTable,
    "inerter_parallel": InerterTable, "inerter_series": InerterTable}
#: a damper table, chosen by its ``type``
if TYPE_CHECKING:
    AnyDamperTable = (DamperTable | LinearTable | SkyhookTable | GroundhookTable | AddTable | ShAddTable
                      | InerterTable)
else:
    AnyDamperTable = tagged("orifice", **DAMPER_TABLES)


class CarFile(Table):
    """A car file: an optional vehicle and the dampers to compare on it."""

    KEY_NOUN = "table"

    vehicle: VehicleTable | None = Field(None, description="the quarter car (default: the thesis car)")
    dampers: dict[str, AnyDamperTable] = Field(
        default_factory=dict, description="one table per damper, e.g. [dampers.soft]")
    damper: AnyDamperTable | None = Field(None, description="a single damper (instead of [dampers.NAME])")


#: the keys of each table (by role for the damper: the coefficients, or the hole geometry giving them)
_VEHICLE = VehicleTable.model_fields
_VALVE = ValveTable.model_fields
_DAMPER = DamperTable.model_fields
_ORIFICE_DIRECT = {k: _DAMPER[k] for k in ("orifice_area", "viscous_coefficient", "bernoulli_coefficient")}
_GEOMETRY_NEEDS = ("holes", "hole_diameter", "hole_length", "viscosity", "density")
_ORIFICE_GEOMETRY = {k: _DAMPER[k] for k in (*_GEOMETRY_NEEDS, "loss_coefficient", "viscous_correction",
                                             "bernoulli_correction")}
_ORIFICE_COMMON = {k: f for k, f in _DAMPER.items() if k not in _ORIFICE_DIRECT | _ORIFICE_GEOMETRY}


def vehicle_from_table(table: dict, damper, where: str = "vehicle") -> QuarterCar:
    """A :class:`QuarterCar` from a ``[vehicle]`` table (values with units).

    Parameters
    ----------
    table : dict
        The ``[vehicle]`` table as read from TOML (``sprung_mass = "3.0 lbf*s^2/in"``, ...).
    damper : Damper
        The damper on this wheel (:func:`damper_from_table`).
    where : str
        The table's name in error messages.

    Returns
    -------
    QuarterCar
        The quarter car, in SI.

    Raises
    ------
    ConfigError
        Naming ``where.key``, the value and the unit of the first bad entry.
    """
    values = validate(VehicleTable, table, where).model_dump(exclude_unset=True)
    try:
        return QuarterCar(damper=damper, **values)
    except ParameterError as exc:
        raise ConfigError(str(exc)) from None


def _valve(table: ValveTable, where: str) -> Valve:
    v = table.model_dump(exclude_unset=True)
    for key, unit in (("mass", "kg"), ("spring_rate", "N/m"), ("natural_frequency", "rad/s")):
        if key in v:
            positive(f"{where}.{key}", v[key], unit)
    if ("spring_rate" in v) == ("natural_frequency" in v):
        raise ConfigError(f"{where}: give exactly one of spring_rate, natural_frequency")
    if "damping" in v and "damping_ratio" in v:
        raise ConfigError(f"{where}: give at most one of damping, damping_ratio")
    if "natural_frequency" in v:
        v["spring_rate"] = valve_spring_and_damping(v["mass"], v.pop("natural_frequency"))[0]
    zeta = v.pop("damping_ratio", VALVE_DAMPING_RATIO if "damping" not in v else None)
    if zeta is not None:
        if not 0.0 <= zeta <= MAX_DAMPING_RATIO:
            raise ConfigError(f"{where}.damping_ratio = {zeta:g} must be between 0 and {MAX_DAMPING_RATIO:g} "
                              f"(as design bounds it)")
        v["damping"] = valve_spring_and_damping(v["mass"], math.sqrt(v["spring_rate"] / v["mass"]), zeta)[1]
    return Valve(**v)


def damper_from_table(table: dict, where: str = "damper") -> Damper:
    """A damper (any type of :data:`smoothride.dampers.DAMPER_TYPES`) from a damper table.

    Parameters
    ----------
    table : dict
        The ``[dampers.NAME]`` table as read from TOML; its ``type`` picks the table
        (:data:`DAMPER_TABLES`, ``"orifice"`` if absent).
    where : str
        The table's name in error messages (``dampers.soft``).

    Returns
    -------
    Damper
        The damper record, in SI.

    Raises
    ------
    ConfigError
        Naming ``where.key``, the value and the unit of the first bad entry.
    """
    kind = table.get("type", "orifice") if isinstance(table, dict) else "orifice"
    model = DAMPER_TABLES.get(kind) if isinstance(kind, str) else None
    if model is None:
        raise ConfigError(f"{where}.type = {kind!r} must be {', '.join(list(DAMPER_TABLES)[:-1])} or "
                          f"{list(DAMPER_TABLES)[-1]}")
    try:
        return _any_damper(validate(model, table, where), where)
    except ParameterError as exc:
        raise ConfigError(str(exc)) from None


def _limits(table: _SemiActiveTable) -> dict[str, Any]:
    """The fields every semi-active damper has, from the keys every semi-active table has."""
    bandwidth = 20.0 if table.actuator_bandwidth is None else table.actuator_bandwidth / (2.0 * math.pi)
    return {"min_coefficient": table.min_coefficient, "max_coefficient": table.max_coefficient,
            "actuator": Actuator(bandwidth=bandwidth, rate_limit=table.rate_limit)}


def _damper(table: DamperTable, where: str) -> OrificeDamper | InertialValveDamper:
    v = table.model_dump(exclude_unset=True, exclude={"type", "valve", "down_valve", "blowoff"})
    kind = table.type or ("inertial_valve" if table.valve is not None else "orifice")
    if kind == "inertial_valve" and table.valve is None:
        raise ConfigError(f"{where}: an inertial_valve damper needs a [{where}.valve] table")
    if kind == "orifice" and (table.valve is not None or table.down_valve is not None):
        raise ConfigError(f"{where}: an orifice damper has no valve; set type = 'inertial_valve'")
    if table.blowoff is not None:
        v["blowoff"] = BlowOff(**table.blowoff.model_dump(exclude_unset=True))
    geometry = {k: v.pop(k) for k in list(v) if k in _ORIFICE_GEOMETRY}
    direct = [k for k in _ORIFICE_DIRECT if k in v]
    if geometry and direct:
        raise ConfigError(f"{where}: give either {', '.join(_ORIFICE_DIRECT)} or the hole geometry, not both")
    if geometry:
        missing = [k for k in _GEOMETRY_NEEDS if k not in geometry]
        if missing:
            raise ConfigError(f"{where}: missing {', '.join(missing)} (for the hole geometry)")
        orifice = OrificeDamper.from_geometry(**geometry, **v)
    else:
        missing = [k for k in _ORIFICE_DIRECT if k not in v]
        if missing:
            raise ConfigError(f"{where}: missing {', '.join(missing)} (or give the hole geometry)")
        orifice = OrificeDamper(**v)
    if kind == "orifice":
        return orifice
    assert table.valve is not None  # an inertial_valve damper without one is refused above
    return InertialValveDamper(
        orifice=orifice,
        valve=_valve(table.valve, f"{where}.valve"),
        down_valve=None if table.down_valve is None else _valve(table.down_valve, f"{where}.down_valve"),
    )


#: how each damper table becomes its damper record (one registry, keyed by the table's model)
_BUILDERS: dict[type[Table], Callable[[Any, str], Damper]] = {
    DamperTable: _damper,
    LinearTable: lambda t, where: LinearDamper(coefficient=t.coefficient),
    SkyhookTable: lambda t, where: SkyhookDamper(sky_coefficient=t.sky_coefficient, **_limits(t)),
    GroundhookTable: lambda t, where: GroundhookDamper(ground_coefficient=t.ground_coefficient, **_limits(t)),
    AddTable: lambda t, where: AccelerationDrivenDamper(**_limits(t)),
    ShAddTable: lambda t, where: MixedSkyhookADDDamper(crossover_frequency=t.crossover_frequency, **_limits(t)),
    InerterTable: lambda t, where: (ParallelInerterDamper if t.type == "inerter_parallel" else SeriesInerterDamper)(
        inertance=t.inertance, damping=t.damping),
}


def _any_damper(table: Table, where: str) -> Damper:
    return _BUILDERS[type(table)](table, where)


def load_config(path: str | Path) -> tuple[dict | None, dict]:
    """Read a TOML file; return ``(vehicle_table or None, {name: damper})``.

    The vehicle stays a table so callers can pair it with each damper
    (:func:`vehicle_from_table`); it has been checked already.

    Parameters
    ----------
    path : str or Path
        The car file (TOML, UTF-8).

    Returns
    -------
    vehicle : dict or None
        The ``[vehicle]`` table as read (values with units), or None if the file has none.
    dampers : dict of str to Damper
        The dampers by name (``damper`` for a single ``[damper]`` table), in SI.

    Raises
    ------
    ConfigError
        If the file cannot be read, is not TOML, or a table is invalid (one line naming the
        file, ``table.key``, the value and the unit).
    """
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text())
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read ({exc.strerror})") from None
    except UnicodeDecodeError:
        raise ConfigError(f"{path}: not UTF-8 text (TOML files must be UTF-8)") from None
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{path}: not valid TOML ({exc})") from None
    try:
        car = validate(CarFile, data)
        tables = dict(car.dampers)
        if car.damper is not None:
            tables["damper"] = car.damper
        dampers = {name: _any_damper(t, "damper" if t is car.damper else f"dampers.{name}")
                   for name, t in tables.items()}
    except ParameterError as exc:
        raise ConfigError(f"{path}: {exc}") from None
    return data.get("vehicle"), dampers
