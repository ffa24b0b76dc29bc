"""The cars a command runs: from a TOML file or the thesis's presets, one way for every command."""

from __future__ import annotations

from dataclasses import replace

from smoothride.config import load_config, vehicle_from_table
from smoothride.dampers import OrificeDamper
from smoothride.errors import ConfigError, ParameterError
from smoothride.thesis import presets
from smoothride.vehicles import QuarterCar


def parse_shocks(text: str) -> list[int]:
    """The thesis shocks of a comma list such as ``"1,2,3"``.

    Parameters
    ----------
    text : str
        Comma-separated shock numbers (1, 2 or 3).

    Returns
    -------
    list of int
        The shock numbers.
    """
    try:
        numbers = [int(s) for s in text.split(",") if s.strip()]
    except ValueError:
        raise ParameterError(f"shocks = {text!r} is not a comma list of 1, 2, 3", parameter="shocks") from None
    bad = [n for n in numbers if n not in presets.SHOCKS]
    if bad or not numbers:
        raise ParameterError(f"shocks = {text!r}: each shock must be 1, 2 or 3", parameter="shocks")
    return numbers


def cars_from_config(config=None, shocks=presets.SHOCKS, tire_can_lift: bool = False) -> dict[str, QuarterCar]:
    """``{name: QuarterCar}`` from a TOML file, or the thesis's medium car with ``shocks``.

    Parameters
    ----------
    config : path or None
        A TOML file with a ``[vehicle]`` table and ``[dampers.NAME]`` tables; without dampers the
        thesis's ``shocks`` are fitted to its vehicle, without a vehicle its dampers go on the
        thesis's medium car.
    shocks : sequence of int
        Thesis shocks (1, 2, 3) used when no damper is configured.
    tire_can_lift : bool
        Let the wheel leave the road.

    Returns
    -------
    dict of str to QuarterCar
        The cars, in the file's (or the shocks') order.
    """
    if config is None:
        cars = {f"shock #{n}": presets.thesis_car(n) for n in shocks}
    else:
        vehicle, dampers = load_config(config)
        if not dampers:
            dampers = {f"shock #{n}": presets.thesis_shock(n) for n in shocks}
        if vehicle is None:
            cars = {name: presets.thesis_car(1).with_damper(d) for name, d in dampers.items()}
        else:
            cars = {name: vehicle_from_table(vehicle, d) for name, d in dampers.items()}
    if tire_can_lift:
        cars = {name: replace(car, tire_can_lift=True) for name, car in cars.items()}
    return cars


def design_inputs(vehicle=None, reference=None) -> tuple[QuarterCar, OrificeDamper, dict[str, QuarterCar]]:
    """The car, the reference damper and the cars to compare for a valve design.

    Parameters
    ----------
    vehicle : path or None
        TOML with a ``[vehicle]`` table (and optionally a conventional damper to match); default
        the thesis's medium car.
    reference : path or None
        TOML with the conventional damper to match; default the vehicle file's first orifice
        damper, or the thesis's shock #3.

    Returns
    -------
    car : QuarterCar
        The vehicle with the reference damper.
    reference : OrificeDamper
        The damper matched by eq. 2.13.
    others : dict of str to QuarterCar
        The conventional cars the design is compared with.
    """
    ref: OrificeDamper | None = None
    if reference is not None:
        _, dampers = load_config(reference)
        if not dampers:
            raise ConfigError(f"{reference}: no damper table ([damper] or [dampers.NAME])")
        first = next(iter(dampers.values()))
        if not isinstance(first, OrificeDamper):
            raise ConfigError(f"{reference}: the reference must be a conventional (orifice) damper")
        ref = first
    if vehicle is None:
        car = presets.thesis_car(3)
        if ref is None:
            return car, presets.thesis_shock(3), {"shock #2": presets.thesis_car(2), "shock #3": car}
        return car, ref, {"reference": car.with_damper(ref)}
    table, dampers = load_config(vehicle)
    if table is None:
        raise ConfigError(f"{vehicle}: no [vehicle] table")
    if ref is None:
        orifices = [d for d in dampers.values() if isinstance(d, OrificeDamper)]
        if not orifices:
            raise ConfigError(f"{vehicle}: give reference DAMPER.toml or a conventional damper in the file",
                              parameter="reference")
        ref = orifices[0]
    car = vehicle_from_table(table, ref)
    return car, ref, {"reference": car}


def thesis_ride_cars() -> dict[str, QuarterCar]:
    """The cars ``compare`` rides by default: the thesis's shocks #1-#3 and the valve designed against #3.

    Returns
    -------
    dict of str to QuarterCar
        ``shock #1``, ``shock #2``, ``shock #3`` and ``inertial valve (designed)``.
    """
    from smoothride.design.procedure import design_valve

    cars = {f"shock #{n}": presets.thesis_car(n) for n in presets.SHOCKS}
    cars["inertial valve (designed)"] = design_valve(presets.thesis_car(3), presets.thesis_shock(3)).designed_car
    return cars
