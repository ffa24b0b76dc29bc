"""The damper concepts of the benchmark, each with the parameters it is tuned on and their ranges.

Every concept is one damper type of the model (:mod:`smoothride.dampers`); the ranges scale with
the car, so that one definition serves the thesis's medium car, the modern car and any car file:
damping coefficients as fractions of the body's critical damping c_crit = 2 sqrt(k m1), the
inertance as a fraction of the sprung mass, the orifice area through the equivalent linear
coefficient it gives at :data:`REFERENCE_VELOCITY`.  A concept is a :class:`Concept` record whose
``build`` turns a parameter dict into a damper; nothing here dispatches on a concept's name.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from functools import partial

import numpy as np

from smoothride.dampers import (
    AccelerationDrivenDamper,
    GroundhookDamper,
    InertialValveDamper,
    LinearDamper,
    MixedSkyhookADDDamper,
    OrificeDamper,
    ParallelInerterDamper,
    SeriesInerterDamper,
    SkyhookDamper,
)
from smoothride.design.equations import design_step_acceleration
from smoothride.design.sizing import sized_valve
from smoothride.errors import ParameterError
from smoothride.units import INCH
from smoothride.vehicles import QuarterCar

#: the concept names, in the order of every table and figure (issue 16's damper concepts)
CONCEPT_NAMES = ("passive_linear", "orifice", "inertial_valve", "inertial_valve_double", "skyhook", "groundhook",
                 "add", "sh_add", "inerter_parallel", "inerter_series")
#: the semi-active concepts (switching control laws)
SEMI_ACTIVE = ("skyhook", "groundhook", "add", "sh_add")
#: the relative velocity at which an orifice's equivalent linear coefficient sets its range [m/s]
REFERENCE_VELOCITY = 0.25
#: the design step that sizes the valve's travel (the thesis's 1 in, eq. 2.15) [m]
DESIGN_STEP = INCH


@dataclass(frozen=True)
class Parameter:
    """One tuned parameter: its name, SI unit and range, sampled on a log scale.

    Attributes
    ----------
    name : str
        The key in a concept's parameter dict (``damping``, ``valve_natural_frequency``, ...).
    unit : str
        Its SI unit.
    low, high : float
        The range, 0 < low < high [in ``unit``].
    """

    name: str
    unit: str
    low: float
    high: float

    def __post_init__(self) -> None:
        if not (0.0 < self.low < self.high and math.isfinite(self.high)):
            raise ParameterError(f"{self.name}: range [{self.low:g}, {self.high:g}] {self.unit} must have "
                                 f"0 < low < high")

    def value(self, u):
        """The parameter at the unit-interval coordinate ``u`` (log-uniform between low and high).

        Parameters
        ----------
        u : numeric
            Coordinate in [0, 1] [-].

        Returns
        -------
        numeric
            low (high/low)^u [in ``unit``].
        """
        return self.low * (self.high / self.low) ** np.asarray(u, dtype=float)


@dataclass(frozen=True)
class Concept:
    """A damper concept as the benchmark tunes it.

    Attributes
    ----------
    name : str
        One of :data:`CONCEPT_NAMES`.
    damper_type : str
        The class of :mod:`smoothride.dampers` it builds.
    parameters : tuple of Parameter
        What is tuned, with ranges for the car at hand.
    build : callable
        ``build(values)`` -> the damper, ``values`` a mapping of the parameters' names to SI values.
    """

    name: str
    damper_type: str
    parameters: tuple[Parameter, ...]
    build: Callable[[Mapping[str, float]], object]

    def values(self, u: np.ndarray) -> list[dict[str, float]]:
        """The parameter dicts of unit-cube points ``u``.

        Parameters
        ----------
        u : ndarray
            Shape (n, len(parameters)), coordinates in [0, 1] [-].

        Returns
        -------
        list of dict
            One ``{name: value}`` per row, SI (each parameter's unit).
        """
        u = np.atleast_2d(np.asarray(u, dtype=float))
        columns = [p.value(u[:, i]) for i, p in enumerate(self.parameters)]
        return [{p.name: float(col[j]) for p, col in zip(self.parameters, columns)} for j in range(u.shape[0])]


def critical_damping(car: QuarterCar) -> float:
    """c_crit = 2 sqrt(k m1), the body mode's critical damping on a rigid wheel [N s/m].

    Parameters
    ----------
    car : QuarterCar
        The car.

    Returns
    -------
    float
        c_crit [N s/m].
    """
    return 2.0 * math.sqrt(car.suspension_rate * car.sprung_mass)


def orifice_area_for(base: OrificeDamper, coefficient: float, velocity: float = REFERENCE_VELOCITY) -> float:
    """The fixed orifice area Ac whose damper has the equivalent linear coefficient ``coefficient``
    at ``velocity``: c_eq = F / V = Cv m + Cb m^2 V with m = A / Ac (eq. 2.5), solved for m.

    Parameters
    ----------
    base : OrificeDamper
        Piston area A, Cv and Cb of the damper.
    coefficient : float
        c_eq [N s/m].
    velocity : float
        V [m/s].

    Returns
    -------
    float
        Ac [m^2].
    """
    cv, cb, a = base.viscous_coefficient, base.bernoulli_coefficient, base.piston_area
    if cb * velocity > 0.0:
        m = (-cv + math.sqrt(cv * cv + 4.0 * cb * velocity * coefficient)) / (2.0 * cb * velocity)
    else:
        m = coefficient / cv
    return a / m


def _orifice(base: OrificeDamper, values: Mapping[str, float]) -> OrificeDamper:
    from dataclasses import replace

    return replace(base, orifice_area=values["orifice_area"])


def _valve_damper(base: OrificeDamper, design_acceleration: float, gravity: float, double: bool,
                  values: Mapping[str, float]) -> InertialValveDamper:
    orifice = _orifice(base, values)
    valve = sized_valve(values["valve_natural_frequency"], design_acceleration=design_acceleration,
                        max_area=values["area_ratio"] * values["orifice_area"], gravity=gravity)
    return InertialValveDamper(orifice=orifice, valve=valve, down_valve=valve if double else None)


def _linear(values):
    return LinearDamper(values["damping"])


def _skyhook(values):
    low, high = _limits(values)
    return SkyhookDamper(low, high, sky_coefficient=values["sky_coefficient"])


def _groundhook(values):
    low, high = _limits(values)
    return GroundhookDamper(low, high, ground_coefficient=values["ground_coefficient"])


def _add(values):
    return AccelerationDrivenDamper(*_limits(values))


def _sh_add(values):
    return MixedSkyhookADDDamper(*_limits(values), crossover_frequency=values["crossover_frequency"])


def _parallel(values):
    return ParallelInerterDamper(values["inertance"], values["damping"])


def _series(values):
    return SeriesInerterDamper(values["inertance"], values["damping"])


def _limits(values) -> tuple[float, float]:
    """(c_min, c_max), c_max raised to c_min where a sample put it below."""
    low = values["min_coefficient"]
    return low, max(low, values["max_coefficient"])


def base_orifice(damper) -> OrificeDamper:
    """The orifice damper (piston area, Cv, Cb, asymmetry) the orifice and valve concepts start from:
    the reference's own, when it is an orifice or inertial-valve damper, else the thesis's constants.

    Parameters
    ----------
    damper : Damper
        The car's reference damper.

    Returns
    -------
    OrificeDamper
        Its orifice (its ``orifice_area`` is replaced by the tuning).
    """
    if damper.orifice_damper is not None:
        return damper.orifice_damper
    from smoothride.thesis.presets import thesis_shock

    return thesis_shock(2)


def benchmark_concepts(car: QuarterCar, reference=None) -> tuple[Concept, ...]:
    """Every concept of :data:`CONCEPT_NAMES`, its ranges scaled to ``car``.

    Damping coefficients span 0.05-1.5 c_crit (the passive and inerter dampers), c_min 0.02-0.4 and
    c_max 0.4-3 c_crit, c_sky and c_ground 0.2-4 c_crit (continuous clipped laws), the SH-ADD
    crossover alpha 2 pi (0.5-5 Hz); the orifice area Ac gives 0.05-1.5 c_crit at
    :data:`REFERENCE_VELOCITY`; the valve's omega_n 20-300 rad/s (the thesis's 65 rad/s inside)
    and Av_max/Ac 0.5-6 (the thesis's 2.5), the valve sized by :func:`smoothride.design.sizing.sized_valve`
    for the 1-inch design step (its travel A2/omega_n^2, eqs. 2.15-2.17); the inertance b
    0.005-0.5 m1 beside the damper and 0.01-1 m1 in series with it.

    Parameters
    ----------
    car : QuarterCar
        The car tuned for.
    reference : Damper or None
        Its reference damper, whose orifice (if any) the orifice and valve concepts keep
        (:func:`base_orifice`); ``None``: ``car.damper``.

    Returns
    -------
    tuple of Concept
        In the order of :data:`CONCEPT_NAMES`.
    """
    cc = critical_damping(car)
    base = base_orifice(car.damper if reference is None else reference)
    area = Parameter("orifice_area", "m^2", orifice_area_for(base, 1.5 * cc), orifice_area_for(base, 0.05 * cc))
    a2 = design_step_acceleration(car.tire_rate, car.unsprung_mass, DESIGN_STEP)
    valve = (Parameter("valve_natural_frequency", "rad/s", 20.0, 300.0), Parameter("area_ratio", "-", 0.5, 6.0), area)
    damping = Parameter("damping", "N*s/m", 0.05 * cc, 1.5 * cc)
    limits = (Parameter("min_coefficient", "N*s/m", 0.02 * cc, 0.4 * cc),
              Parameter("max_coefficient", "N*s/m", 0.4 * cc, 3.0 * cc))
    hook = partial(Parameter, unit="N*s/m", low=0.2 * cc, high=4.0 * cc)
    m1 = car.sprung_mass
    return (
        Concept("passive_linear", "LinearDamper", (damping,), _linear),
        Concept("orifice", "OrificeDamper", (area,), partial(_orifice, base)),
        Concept("inertial_valve", "InertialValveDamper", valve, partial(_valve_damper, base, a2, car.gravity, False)),
        Concept("inertial_valve_double", "InertialValveDamper", valve,
                partial(_valve_damper, base, a2, car.gravity, True)),
        Concept("skyhook", "SkyhookDamper", (hook("sky_coefficient"), *limits), _skyhook),
        Concept("groundhook", "GroundhookDamper", (hook("ground_coefficient"), *limits), _groundhook),
        Concept("add", "AccelerationDrivenDamper", limits, _add),
        Concept("sh_add", "MixedSkyhookADDDamper",
                (*limits, Parameter("crossover_frequency", "rad/s", 2 * math.pi * 0.5, 2 * math.pi * 5.0)), _sh_add),
        Concept("inerter_parallel", "ParallelInerterDamper",
                (Parameter("inertance", "kg", 0.005 * m1, 0.5 * m1), damping), _parallel),
        Concept("inerter_series", "SeriesInerterDamper",
                (Parameter("inertance", "kg", 0.01 * m1, 1.0 * m1), Parameter("damping", "N*s/m", 0.05 * cc, 2.0 * cc)),
                _series),
    )
