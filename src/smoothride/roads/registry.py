"""One registry of road kinds: the thesis's deterministic inputs and the roads met at speed.

Two families:

- the thesis's deterministic inputs (:data:`INPUTS`: ``step``, ``ramp``, ``sine``, ``bump``), each
  with its parameters, their SI units and defaults, built by :func:`input_road` from values
  with units (a TOML table, CLI options);
- roads met at speed for ride comfort (:data:`RoadAtSpeed`): :class:`~smoothride.roads.iso8608.ISO8608Road`,
  :class:`~smoothride.roads.events.BumpRoad` (a bump or pothole), :class:`~smoothride.roads.events.WashboardRoad`
  and :class:`~smoothride.roads.inputs.ProfileRoad`, each made into samples for a speed, a duration and a
  seed by its ``profile`` and written as text by its ``spec`` (``iso8608:C``, ``bump:1:0.3``); the
  command line's text is read into them in :mod:`smoothride.commands._roads`.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass

from smoothride.errors import ConfigError
from smoothride.roads.events import BumpRoad, WashboardRoad
from smoothride.roads.inputs import ProfileRoad, Ramp, Sine, SquareBump, Step
from smoothride.roads.iso8608 import ISO8608Road
from smoothride.units import angular_frequency, quantity

#: a road met at speed: its ``profile(speed, duration, seed)`` are its samples, its ``spec`` its text
RoadAtSpeed = ISO8608Road | BumpRoad | WashboardRoad | ProfileRoad


@dataclass(frozen=True)
class InputKind:
    """A deterministic input: its builder and its parameters ``name -> (SI unit, default)``.

    Attributes
    ----------
    build : callable
        Makes the road from the parameters, in SI, by keyword.
    parameters : mapping of str to (str, str)
        Each parameter's SI unit and default as text (e.g. ``("m", "1 in")``).
    """

    build: Callable[..., object]
    parameters: Mapping[str, tuple[str, str]]


#: the thesis's inputs, their parameters (SI unit, default with units) in the builder's order
INPUTS: dict[str, InputKind] = {
    "step": InputKind(Step, {"height": ("m", "1 in")}),
    "ramp": InputKind(Ramp, {"height": ("m", "1 in"), "velocity": ("m/s", "15.4 in/s")}),
    "sine": InputKind(Sine.from_angular, {"amplitude": ("m", "1 in"), "angular_frequency": ("rad/s", "18 rad/s")}),
    "bump": InputKind(SquareBump, {"height": ("m", "1 in"), "length": ("m", "1 ft"), "speed": ("m/s", "20 mph")}),
}


def input_road(kind: str, values: Mapping[str, object], where: str = "input",
               labels: Mapping[str, str] | None = None):
    """The input ``kind`` with ``values`` (text with units, or SI numbers); missing ones take defaults.

    Parameters
    ----------
    kind : str
        One of :data:`INPUTS`.
    values : mapping
        Parameter name -> value; ``angular_frequency`` also takes Hz ("3 Hz" is 6.28 rad/s).
    where : str
        Prefix of the names in error messages (``input`` for a study table).
    labels : mapping or None
        Names to show in errors instead, e.g. ``{"angular_frequency": "--frequency"}`` for options.

    Returns
    -------
    Step, Ramp, Sine or SquareBump
        The road.

    Raises
    ------
    ConfigError
        For an unknown kind or parameter.
    ParameterError
        For a value of the wrong dimension or out of range.
    """
    if kind not in INPUTS:
        raise ConfigError(f"{where}.type = {kind!r} must be {', '.join(INPUTS)}")
    spec = INPUTS[kind]
    unknown = sorted(set(values) - set(spec.parameters))
    if unknown:
        raise ConfigError(f"{where}: unknown key {unknown[0]!r} for a {kind}; allowed: {', '.join(spec.parameters)}")
    args = []
    for name, (unit, default) in spec.parameters.items():
        text = values.get(name, default)
        label = labels[name] if labels else f"{where}.{name}"
        args.append(angular_frequency(text, label) if unit == "rad/s" else quantity(text, unit, label))
    return spec.build(*args)


#: simulated time of the thesis's program (Appendix F) [s], for inputs that do not set their own
DEFAULT_DURATION = 1.3


def default_duration(road) -> float:
    """How long to simulate ``road`` when no duration is given [s]: a profile to its end (at least
    :data:`DEFAULT_DURATION`), any other input :data:`DEFAULT_DURATION`.

    Parameters
    ----------
    road : road
        The input.

    Returns
    -------
    float
        The duration [s].
    """
    return max(DEFAULT_DURATION, getattr(road, "end_time", DEFAULT_DURATION))
