"""Dampers: the conventional orifice damper, the inertial-valve damper, and the concepts to
compare them with (linear, semi-active, inerter).  Each damper class answers what is asked of it
(:class:`~smoothride.dampers.base.BaseDamper`): its kernel values, its TOML table, its admittance,
its plausible ranges."""

from smoothride.dampers.base import BaseDamper
from smoothride.dampers.inerter import ParallelInerterDamper, SeriesInerterDamper
from smoothride.dampers.inertial_valve import InertialValveDamper, Valve
from smoothride.dampers.linear import LinearDamper
from smoothride.dampers.orifice import (
    BlowOff,
    OrificeDamper,
    bernoulli_coefficient,
    viscous_coefficient,
)
from smoothride.dampers.semi_active import (
    AccelerationDrivenDamper,
    Actuator,
    GroundhookDamper,
    MixedSkyhookADDDamper,
    SkyhookDamper,
)

Damper = (OrificeDamper | InertialValveDamper | LinearDamper | SkyhookDamper | GroundhookDamper
          | AccelerationDrivenDamper | MixedSkyhookADDDamper | ParallelInerterDamper | SeriesInerterDamper)
#: every damper type a quarter car takes
DAMPER_TYPES = Damper.__args__

__all__ = [
    "DAMPER_TYPES",
    "AccelerationDrivenDamper",
    "Actuator",
    "BaseDamper",
    "BlowOff",
    "Damper",
    "GroundhookDamper",
    "InertialValveDamper",
    "LinearDamper",
    "MixedSkyhookADDDamper",
    "OrificeDamper",
    "ParallelInerterDamper",
    "SeriesInerterDamper",
    "SkyhookDamper",
    "Valve",
    "bernoulli_coefficient",
    "viscous_coefficient",
]
