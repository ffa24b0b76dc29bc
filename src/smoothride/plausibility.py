"""Plausible ranges of the model's parameters: values outside them are warned about, not refused.

A value can be physically valid and still almost certainly a typing or unit slip (a tyre rate of
1e9 N/m, a valve heavier than the wheel).  :data:`RANGES` documents what a road vehicle's quarter
car plausibly has, and each damper class its own values' ranges
(:meth:`~smoothride.dampers.base.BaseDamper.plausible_ranges`, and what is implausible together,
:meth:`~smoothride.dampers.base.BaseDamper.plausibility_messages`); :func:`plausibility_warnings`
lists what lies outside, and each message is also issued as a :class:`PlausibilityWarning`.
"""

from __future__ import annotations

import warnings

#: (lower, upper, SI unit): the range of each of the vehicle's checked quantities, from motorcycles
#: to trucks (a damper's are its class's: its ``plausible_ranges``)
RANGES = {
    "vehicle.sprung_mass": (10.0, 1.0e4, "kg"),
    "vehicle.unsprung_mass": (2.0, 1.0e3, "kg"),
    "vehicle.suspension_rate": (1.0e3, 1.0e6, "N/m"),
    "vehicle.tire_rate": (1.0e4, 1.0e8, "N/m"),
}


class PlausibilityWarning(UserWarning):
    """A parameter lies outside its plausible range (:data:`RANGES`, or its damper's)."""


def plausibility_warnings(car, name: str = "") -> list[str]:
    """Messages for every parameter of ``car`` outside :data:`RANGES`, and for inconsistent pairs.

    Parameters
    ----------
    car : QuarterCar
        The car (its damper and valves included).
    name : str
        The car's name, prefixed to each message.

    Returns
    -------
    list of str
        One message per implausible value; each is also issued as a :class:`PlausibilityWarning`.
    """
    prefix = f"{name}: " if name else ""
    checks = {key: (getattr(car, key.removeprefix("vehicle.")), *bounds) for key, bounds in RANGES.items()}
    checks.update(car.damper.plausible_ranges())
    messages = [f"{prefix}{key} = {value:.4g} {unit} is outside the plausible {low:g} to {high:g} {unit}"
                for key, (value, low, high, unit) in checks.items() if not low <= value <= high]
    messages += [prefix + message for message in car.damper.plausibility_messages(car.unsprung_mass)]
    for message in messages:
        warnings.warn(message, PlausibilityWarning, stacklevel=2)
    return messages
