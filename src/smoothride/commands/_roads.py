"""The roads as the command line writes them, read into the library's road objects.

- ``smoothride simulate --input KIND`` and its options (:func:`option_road`): an input of
  :data:`smoothride.roads.registry.INPUTS` (``step``, ``ramp``, ``sine``, ``bump``) or a profile CSV;
- ``smoothride compare --road SPEC`` (:func:`parse_road`): ``iso8608:C``, ``bump[:IN[:M]]``,
  ``pothole[:IN[:M]]``, ``washboard[:IN]`` or ``profile:FILE.csv``, a road met at speed
  (:data:`smoothride.roads.registry.RoadAtSpeed`).

The explorer reads its controls with the same functions, so its messages name the same options.
"""

from __future__ import annotations

from collections.abc import Mapping

from smoothride.errors import ParameterError
from smoothride.roads.events import BumpRoad, WashboardRoad
from smoothride.roads.inputs import ProfileRoad, read_profile_csv
from smoothride.roads.iso8608 import ISO8608Road
from smoothride.roads.registry import INPUTS, RoadAtSpeed, input_road
from smoothride.units import INCH, quantity


def option_road(kind: str, options: Mapping[str, object], profile=None):
    """The road of ``smoothride simulate --input KIND``: an input of :data:`INPUTS` from the options
    that apply to it (the others ignored), or ``profile`` (a CSV, met at ``options["speed"]`` if its
    first column is distance).

    Parameters
    ----------
    kind : str
        One of :data:`INPUTS` or ``"profile"``.
    options : mapping
        Parameter name -> value with units, ``None`` where not given.
    profile : path or None
        The profile CSV, for ``kind="profile"``.

    Returns
    -------
    road
        The road.
    """
    if kind == "profile":
        if profile is None:
            raise ParameterError("--input profile needs --profile FILE.csv")
        speed = options.get("speed")
        return read_profile_csv(profile, None if speed is None else quantity(speed, "m/s", "--speed"))
    applies = INPUTS[kind].parameters if kind in INPUTS else {}
    labels = {k: "--frequency" if k == "angular_frequency" else f"--{k}" for k in options}
    return input_road(kind, {k: v for k, v in options.items() if v is not None and k in applies}, labels=labels)


def parse_road(spec: str) -> RoadAtSpeed:
    """The road of ``--road SPEC``: ``iso8608:C``, ``bump[:HEIGHT_in[:LENGTH_m]]``,
    ``pothole[:DEPTH_in[:LENGTH_m]]``, ``washboard[:AMPLITUDE_in]`` or ``profile:FILE.csv`` (distance
    or time vs height, units in the header, e.g. ``distance [m],height [mm]``).

    Parameters
    ----------
    spec : str
        The road, as above; heights in inches (default 1), lengths in metres (default 0.3).

    Returns
    -------
    ISO8608Road, BumpRoad, WashboardRoad or ProfileRoad
        The road, to be met at a speed for a time with a seed.

    Raises
    ------
    ParameterError
        When ``spec`` names no road or its numbers do not parse.
    """
    kind, *args = spec.split(":")
    if kind == "profile":
        if not args:
            raise ParameterError("--road profile:FILE.csv needs a file")
        return ProfileRoad(":".join(args))
    try:
        values = [float(a) for a in args] if kind != "iso8608" else []
    except ValueError:
        raise ParameterError(f"--road {spec!r}: the numbers after ':' must be numbers") from None
    if kind == "iso8608":
        if len(args) != 1:
            raise ParameterError(f"--road {spec!r}: write iso8608:A ... iso8608:H")
        return ISO8608Road(args[0])
    if kind in ("bump", "pothole"):
        h = (values[0] if values else 1.0) * INCH * (1 if kind == "bump" else -1)
        return BumpRoad(h, values[1] if len(values) > 1 else 0.3)
    if kind == "washboard":
        return WashboardRoad((values[0] if values else 1.0) * INCH)
    raise ParameterError(f"--road {spec!r}: use iso8608:CLASS, bump, pothole, washboard or profile:FILE.csv")
