"""The parameters an identification fits: their names, units, default bounds, and how they are set on a car.

Names are those of study files (:data:`smoothride.parameters.PARAMETERS`) and a few that study
files do not vary yet but a measurement can tell (:data:`smoothride.parameters.EXTRA_PARAMETERS`:
the valve's travel and preload, and the orifice damper's rebound factor, Coulomb friction and
blow-off valve), all set on a car by :func:`smoothride.parameters.apply`, the valve's travel
held as it is.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from smoothride.errors import ParameterError
from smoothride.parameters import COLUMN_PARAMETERS, apply
from smoothride.units import STANDARD_GRAVITY, angular_frequency, quantity

#: every parameter an identification may fit (``fit_names``: a study's, and
#: :data:`smoothride.parameters.EXTRA_PARAMETERS`): path -> SI unit
FITTABLE = COLUMN_PARAMETERS
#: a car's parameters set through :func:`smoothride.parameters.apply`, the valve's travel kept
_STUDY_BASE = {"base": {"valve_travel": "fixed"}}


@dataclass(frozen=True)
class Parameter:
    """One fitted parameter and the box it is searched in.

    Parameters
    ----------
    name : str
        Its path, a key of :data:`FITTABLE` (``valve.natural_frequency``).
    unit : str
        Its SI unit (``""`` when dimensionless).
    low, high : float
        The search bounds [``unit``].
    logarithmic : bool
        Searched on a logarithmic scale (bounds of one sign spanning more than a factor of 3).
    """

    name: str
    unit: str
    low: float
    high: float
    logarithmic: bool

    def __post_init__(self) -> None:
        if not (math.isfinite(self.low) and math.isfinite(self.high) and self.low < self.high):
            raise ParameterError(f"bounds {self.name} = {self.low:g}:{self.high:g} {self.unit}: needs two finite "
                                 f"values, the lower first", parameter="bounds")

    def value(self, u):
        """The parameter at the normalised coordinate ``u`` (0 at ``low``, 1 at ``high``).

        Parameters
        ----------
        u : numeric
            The normalised coordinate [-].

        Returns
        -------
        numeric
            The value [``unit``].
        """
        if self.logarithmic:
            return self.low * (self.high / self.low) ** u
        return self.low + (self.high - self.low) * u

    def coordinate(self, value):
        """The normalised coordinate of ``value``, the inverse of :meth:`value`.

        Parameters
        ----------
        value : numeric
            The parameter [``unit``].

        Returns
        -------
        numeric
            u [-].
        """
        if self.logarithmic:
            return math.log(value / self.low) / math.log(self.high / self.low)
        return (value - self.low) / (self.high - self.low)


def parse_fit(text: str) -> tuple[str, ...]:
    """The parameter names of ``fit_names`` (``--fit PARAM[,PARAM...]``), checked.

    Parameters
    ----------
    text : str
        Comma-separated names of :data:`FITTABLE`.

    Returns
    -------
    tuple of str
        The names, in the order given.

    Raises
    ------
    ParameterError
        For an unknown, repeated or missing name.
    """
    names = tuple(n.strip() for n in str(text).split(",") if n.strip())
    if not names:
        raise ParameterError("fit_names names no parameter; give e.g. fit_names='valve.natural_frequency'",
                             parameter="fit_names")
    for n in names:
        if n not in FITTABLE:
            raise ParameterError(f"fit_names {n!r} is not a parameter that can be fitted; one of "
                                 f"{', '.join(FITTABLE)}", parameter="fit_names")
    repeated = sorted({n for n in names if names.count(n) > 1})
    if repeated:
        raise ParameterError(f"fit_names names {repeated[0]!r} twice", parameter="fit_names")
    return names


def _side(text: str, unit: str, name: str, other: str) -> float:
    text = text.strip()
    if unit == "dimensionless":
        return quantity(text, "dimensionless", name)
    try:
        float(text)
        bare = True
    except ValueError:
        bare = False
    if bare and other:  # "20:200 rad/s": the bare bound takes the other's unit
        text = f"{text} {other}"
    if unit == "rad/s":
        if bare and not other:
            raise ParameterError(f"{name} = {text!r} needs a unit, e.g. '{text} rad/s' or '{text} Hz'")
        return angular_frequency(text, name)
    return quantity(text, unit, name)


def parse_bounds(items) -> dict[str, tuple[float, float]]:
    """``bounds`` as ``PARAM=LOW:HIGH`` texts (the ``--bounds`` options) as SI bounds.

    Each bound is a quantity with its unit (``valve.natural_frequency=20 rad/s:200 rad/s``); a
    bare lower bound takes the upper's unit (``=20:200 rad/s``); dimensionless parameters take
    bare numbers.

    Parameters
    ----------
    items : sequence of str
        The options' values.

    Returns
    -------
    dict of str to tuple
        Name -> (low, high) in the parameter's SI unit.

    Raises
    ------
    ParameterError
        For a malformed option, an unknown parameter, a bound without unit or low >= high.
    """
    out = {}
    for item in items or ():
        name, sep, rest = str(item).partition("=")
        name = name.strip()
        low, sep2, high = rest.partition(":")
        if not sep or not sep2 or not low.strip() or not high.strip():
            raise ParameterError(f"bounds {item!r} must read PARAM=LOW:HIGH, e.g. "
                                 f"valve.natural_frequency=20:200 rad/s", parameter="bounds")
        if name not in FITTABLE:
            raise ParameterError(f"bounds {name!r} is not a parameter that can be fitted; one of "
                                 f"{', '.join(FITTABLE)}", parameter="bounds")
        unit = FITTABLE[name]
        parts = high.strip().split(None, 1)
        high_unit = parts[1] if len(parts) == 2 and _is_number(parts[0]) else ""
        try:
            lo = _side(low, unit, f"bounds {name} (lower)", high_unit)
            hi = _side(high, unit, f"bounds {name} (upper)", "")
        except ParameterError as exc:
            raise ParameterError(str(exc), parameter="bounds") from None
        if not lo < hi:
            raise ParameterError(f"bounds {item!r}: the lower bound must be below the upper", parameter="bounds")
        out[name] = (lo, hi)
    return out


def _is_number(text: str) -> bool:
    try:
        float(text)
        return True
    except ValueError:
        return False


def base_value(car, name: str) -> float | None:
    """The value of parameter ``name`` on ``car`` (SI), ``None`` where the car has no such part.

    Parameters
    ----------
    car : QuarterCar
        The car.
    name : str
        A key of :data:`FITTABLE`.

    Returns
    -------
    float or None
        The value [the parameter's SI unit].
    """
    damper = car.damper
    orifice = damper.orifice_damper
    valve = damper.valves()[0]
    part, field = name.split(".", 1)
    if part == "vehicle":
        return float(getattr(car, field))
    if orifice is None:
        return None
    if part == "damper":
        return float(getattr(orifice, field))
    if part == "blowoff":
        return None if orifice.blowoff is None else float(getattr(orifice.blowoff, field))
    if valve is None:
        return None
    if field == "area_ratio":
        return valve.max_area / orifice.orifice_area
    if field == "preload_force":
        return valve.mass * car.gravity if valve.preload_force is None else valve.preload_force
    return float(getattr(valve, field))


def default_bounds(car, name: str, scale: float | None = None) -> tuple[float, float]:
    """The box ``name`` is searched in when ``bounds`` do not give one (SI).

    A valve's natural frequency 10-400 rad/s, damping ratio 0.02-2, area ratio 1-10; the
    slope ratio of a blow-off 0-1; the preload 0 to 4 M g; the compression and rebound factors
    0.05-5; Coulomb friction 0 to 4 times its value (or to ``scale`` / 2 where it is 0); any
    other a factor of 4 either side of the car's value.  A blow-off pressure the car has none of
    is searched from 0.05 to 1.5 times ``scale`` over the piston area.

    Parameters
    ----------
    car : QuarterCar
        The car the fit starts from.
    name : str
        A key of :data:`FITTABLE`.
    scale : float or None
        A force that sets the scale of forces where the car has none (a dyno record's largest
        force) [N].

    Returns
    -------
    tuple of float
        (low, high) [the parameter's SI unit].

    Raises
    ------
    ParameterError
        When the car has no such part, or no default can be found (give ``bounds``).
    """
    fixed = {"valve.natural_frequency": (10.0, 400.0), "valve.damping_ratio": (0.02, 2.0),
             "valve.area_ratio": (1.0, 10.0), "blowoff.slope_ratio": (0.0, 1.0),
             "damper.compression_factor": (0.05, 5.0), "damper.rebound_factor": (0.05, 5.0)}
    part = name.split(".", 1)[0]
    value = base_value(car, name)
    if value is None and part == "valve":
        raise ParameterError(f"fit_names {name}: the damper has no valve", parameter="fit_names")
    if name in fixed:
        return fixed[name]
    orifice = car.damper.orifice_damper
    if name == "valve.preload_force":
        weight = car.damper.valve.mass * STANDARD_GRAVITY
        return 0.0, 4.0 * weight
    if name == "damper.coulomb_friction":
        if value and value > 0.0:
            return 0.0, 4.0 * value
        if scale:
            return 0.0, 0.5 * scale
    if name == "blowoff.pressure" and value is None and scale:
        return 0.05 * scale / orifice.piston_area, 1.5 * scale / orifice.piston_area
    if value is None or not value > 0.0:
        raise ParameterError(f"fit_names {name}: no default range (the car's value is {value}); give "
                             f"bounds {name}=LOW:HIGH", parameter=("fit_names", "bounds"))
    return value / 4.0, value * 4.0


def make_parameters(car, names, bounds=None, scale: float | None = None) -> tuple[Parameter, ...]:
    """The :class:`Parameter` of each of ``names``: bounds from ``bounds`` or :func:`default_bounds`.

    Parameters
    ----------
    car : QuarterCar
        The car the fit starts from.
    names : sequence of str
        Keys of :data:`FITTABLE`.
    bounds : dict or None
        Name -> (low, high) [SI], from :func:`parse_bounds`.
    scale : float or None
        As for :func:`default_bounds` [N].

    Returns
    -------
    tuple of Parameter
        In the order of ``names``.
    """
    bounds = dict(bounds or {})
    unknown = sorted(set(bounds) - set(names))
    if unknown:
        raise ParameterError(f"bounds {unknown[0]}: the parameter is not in fit_names",
                             parameter=("bounds", "fit_names"))
    out = []
    for name in names:
        if name not in FITTABLE:
            raise ParameterError(f"{name!r} is not a parameter that can be fitted; one of {', '.join(FITTABLE)}")
        low, high = bounds.get(name) or default_bounds(car, name, scale)
        unit = FITTABLE[name]
        out.append(Parameter(name, "" if unit == "dimensionless" else unit, float(low), float(high),
                             bool(low > 0.0 and high / low > 3.0)))
    return tuple(out)


def with_parameters(car, names, values):
    """``car`` with the parameters ``names`` set to ``values`` (SI).

    :func:`smoothride.parameters.apply` with the valve's travel held (``valve_travel =
    "fixed"``: K and C follow from M, omega_n and zeta; Av_max from the area ratio), which also
    sets the fields of :data:`smoothride.parameters.EXTRA_PARAMETERS` (the valve's travel and
    preload, the orifice's rebound factor, Coulomb friction and blow-off, made with slope ratio
    0.1 where the damper has none).

    Parameters
    ----------
    car : QuarterCar
        The car.
    names : sequence of str
        Keys of :data:`FITTABLE`.
    values : sequence of float
        Their values [each parameter's SI unit].

    Returns
    -------
    QuarterCar
        A new car; ``car`` is unchanged.
    """
    return apply(car, names, values, _STUDY_BASE)
