"""Write a design as a TOML file that ``smoothride simulate`` reads (SI, full precision)."""

from __future__ import annotations

from smoothride.dampers import Damper
from smoothride.dampers.base import quantity_text
from smoothride.vehicles import QuarterCar


def _value(value) -> str:
    """A value of a table as TOML writes it: a text (a quantity with its unit, a name) quoted, a number in full."""
    return f'"{value}"' if isinstance(value, str) else repr(value)


def _q(value: float, unit: str) -> str:
    return _value(quantity_text(value, unit))


def _lines(table: dict) -> list[str]:
    """The ``key = value`` lines of a table's values (its sub-tables aside)."""
    return [f"{key} = {_value(value)}" for key, value in table.items() if not isinstance(value, dict)]


def damper_table(name: str, damper: Damper) -> str:
    """A ``[dampers.NAME]`` table (with its sub-tables, such as ``blowoff`` and ``valve``), the
    damper's own (:meth:`~smoothride.dampers.base.BaseDamper.toml_table`).

    Parameters
    ----------
    name : str
        The damper's name, the table key.
    damper : Damper
        The damper to write.

    Returns
    -------
    str
        TOML text, quantities written with their SI units.
    """
    table = damper.toml_table()
    parts = [f'[dampers."{name}"]', *_lines(table)]
    for key, sub in table.items():
        if isinstance(sub, dict):
            parts += [f'\n[dampers."{name}".{key}]', *_lines(sub)]
    return "\n".join(parts) + "\n"


def vehicle_table(car: QuarterCar) -> str:
    """The ``[vehicle]`` table.

    Parameters
    ----------
    car : QuarterCar
        The car whose vehicle (masses, rates) is written.

    Returns
    -------
    str
        TOML text, quantities written with their SI units.
    """
    return "\n".join([
        "[vehicle]",
        f"sprung_mass = {_q(car.sprung_mass, 'kg')}",
        f"unsprung_mass = {_q(car.unsprung_mass, 'kg')}",
        f"suspension_rate = {_q(car.suspension_rate, 'N/m')}",
        f"tire_rate = {_q(car.tire_rate, 'N/m')}",
        f"tire_can_lift = {'true' if car.tire_can_lift else 'false'}",
        f"gravity = {_q(car.gravity, 'm/s^2')}",
    ]) + "\n"


def write_cars_toml(cars: dict[str, QuarterCar], header: str = "") -> str:
    """TOML text with the (common) vehicle and one damper table per car.

    Parameters
    ----------
    cars : dict of str to QuarterCar
        The cars by name; they share the first one's vehicle.
    header : str
        Text written first as ``#`` comments.

    Returns
    -------
    str
        The TOML file's text.
    """
    first = next(iter(cars.values()))
    comment = "".join(f"# {line}\n" for line in header.splitlines())
    body = "\n".join(damper_table(name, car.damper) for name, car in cars.items())
    return comment + vehicle_table(first) + "\n" + body
