"""Units at the edge: one pint registry, used only to convert user input and presets to SI.

Kernels and records hold SI floats.  ``quantity("3.0 lbf*s^2/in", "kg")`` converts a string with
units once; a wrong dimension raises :class:`ParameterError` naming the parameter.
"""

from __future__ import annotations

import math
from functools import lru_cache

from smoothride.errors import ParameterError

STANDARD_GRAVITY = 9.80665  # [m/s^2]
INCH = 0.0254  # [m]
POUND_FORCE = 4.4482216152605  # [N]


@lru_cache(maxsize=1)
def registry():
    """The package's pint ``UnitRegistry`` (created on first use; pint is slow to import)."""
    import pint

    return pint.UnitRegistry()


def quantity(text: object, si_unit: str, name: str = "value") -> float:
    """Convert ``text`` (a number with units, e.g. ``"1.0 in"``) to a float in ``si_unit``.

    A bare number is taken to be in ``si_unit`` already.

    Parameters
    ----------
    text : str or float
        The quantity with its unit, e.g. ``"1.0 in"``; a bare number is taken to be in
        ``si_unit`` already [``si_unit``].
    si_unit : str
        The SI unit to convert to, in pint's spelling (``"m"``, ``"N*s/m"``).
    name : str
        The parameter's name, for errors.

    Returns
    -------
    float
        The quantity in ``si_unit`` [``si_unit``].

    Raises
    ------
    ParameterError
        When the text cannot be parsed or has the wrong dimension.
    """
    if isinstance(text, bool):
        raise ParameterError(f"{name} must be a quantity in [{si_unit}], got {text!r}")
    if isinstance(text, (int, float)):
        return float(text)
    if not isinstance(text, str):
        raise ParameterError(f"{name} must be a quantity such as '1.0 {si_unit}', got {text!r}")
    import pint

    ureg = registry()
    try:
        q = ureg.Quantity(text)
    except Exception as exc:  # noqa: BLE001 - pint's parser raises many kinds (TokenError, AssertionError, ...)
        detail = str(exc) or type(exc).__name__
        raise ParameterError(f"{name} = {text!r} is not a quantity with units ({detail})") from None
    try:
        return float(q.to(si_unit).magnitude)
    except OverflowError:
        raise ParameterError(f"{name} = {text!r} is too large to be a float") from None
    except pint.errors.DimensionalityError:
        if q.dimensionless:
            raise ParameterError(
                f"{name} = {text!r} needs a unit, e.g. {unit_examples(text.strip(), si_unit)}") from None
        raise ParameterError(
            f"{name} = {text!r} has dimension {q.dimensionality}, expected that of {si_unit}"
        ) from None


def angular_frequency(text: object, name: str = "frequency") -> float:
    """A frequency as an angular frequency [rad/s]: "25 rad/s" and "240 rpm" as they are, "4 Hz" times 2 pi.

    pint treats the radian as dimensionless, so "1 Hz" would otherwise become 1 rad/s.  A bare
    number is taken to be in rad/s.

    Parameters
    ----------
    text : str or float
        The frequency with its unit; a bare number is in [rad/s].
    name : str
        The parameter's name, for errors.

    Returns
    -------
    float
        omega [rad/s].
    """
    value = quantity(text, "1/s", name)
    if not isinstance(text, str):
        return value
    units = str(registry().Quantity(text).units)
    angular = any(word in units for word in ("radian", "revolution", "turn", "degree"))
    return value if angular else 2.0 * math.pi * value


#: inch-pound-second display units (``--units ips``), keyed by the SI unit they replace
IPS_UNITS = {
    "m": "in", "m^2": "in^2", "m/s": "in/s", "m/s^2": "in/s^2", "m/s^3": "in/s^3", "N": "lbf",
    "N/m": "lbf/in", "N*s/m": "lbf*s/in", "N*s^2/m^2": "lbf*s^2/in^2", "kg": "lbf*s^2/in",
    "m^2/m": "in^2/in", "J": "lbf*in", "m/s^1.75": "in/s^1.75",
}


def shown(value, unit: str, units: str) -> tuple:
    """``value`` in ``unit`` (SI) as displayed in ``units`` (``"si"`` or ``"ips"``): ``(value, unit)``.

    Non-numbers (flags, labels) and non-finite values are returned as they are.

    Parameters
    ----------
    value : object
        The value in SI; non-numbers (flags, labels) pass through.
    unit : str
        Its SI unit.
    units : str
        The system to show it in: ``"si"`` or ``"ips"`` (inch-pound-second).

    Returns
    -------
    tuple
        ``(value, unit)`` in the chosen system.
    """
    if units != "ips" or unit not in IPS_UNITS or isinstance(value, bool) or not isinstance(value, (int, float)):
        return value, unit
    if value != value or value in (float("inf"), float("-inf")):
        return value, IPS_UNITS[unit]
    return convert(value, unit, IPS_UNITS[unit]), IPS_UNITS[unit]


def unit_examples(number: str, si_unit: str) -> str:
    """How to write ``number`` with a unit: ``'1 in' or '1 m'`` (inch-pound first where there is one).

    Parameters
    ----------
    number : str
        The number as the user wrote it.
    si_unit : str
        The SI unit the quantity is expected in.

    Returns
    -------
    str
        ``'1 in' or '1 m'``, ready for an error message.
    """
    ips = IPS_UNITS.get(si_unit)
    return f"'{number} {ips}' or '{number} {si_unit}'" if ips else f"'{number} {si_unit}'"


def convert(value: float, from_unit: str, to_unit: str) -> float:
    """Convert a float between two units (for printing, e.g. SI to inch-pound-second).

    Parameters
    ----------
    value : float
        The value in ``from_unit`` [``from_unit``].
    from_unit, to_unit : str
        The units to convert between, in pint's spelling.

    Returns
    -------
    float
        The value in ``to_unit`` [``to_unit``].
    """
    ureg = registry()
    return float(ureg.Quantity(value, from_unit).to(to_unit).magnitude)


#: spellings in CSV headers that pint reads otherwise ("g" is the gram to pint, not gravity)
_HEADER_ALIASES = {"g": "standard_gravity", "G": "standard_gravity", "sec": "s"}


def unit_alias(unit: str) -> str:
    """The pint spelling of a unit written in a CSV header.

    Parameters
    ----------
    unit : str
        The unit as written in the header (``"m/s2"``, ``"g"``, ...).

    Returns
    -------
    str
        Its pint spelling.
    """
    return _HEADER_ALIASES.get(unit, unit)


def header_unit(header: str) -> tuple[str, str | None]:
    """Split a CSV column header into (name, unit or None).

    Accepts ``"time [s]"``, ``"time (s)"`` and ``"acceleration_m_s2"`` (the first token after the
    name is the numerator, the rest divide it, a trailing digit is a power: m/s^2).

    Parameters
    ----------
    header : str
        One column header of the CSV.

    Returns
    -------
    name : str
        The column's name.
    unit : str or None
        Its unit in pint's spelling, ``None`` when the header has none.
    """
    h = header.strip()
    for open_, close in (("[", "]"), ("(", ")")):
        if open_ in h and h.endswith(close):
            name, unit = h[:-1].split(open_, 1)
            return name.strip(), unit_alias(unit.strip())
    parts = h.split("_")
    if len(parts) == 1:
        return h, None
    tokens = parts[1:]
    den = []
    for tok in tokens[1:]:
        base = tok.rstrip("0123456789")
        power = tok[len(base):]
        den.append(f"{base}^{power}" if power else base)
    return parts[0], unit_alias(tokens[0]) + "".join(f"/{d}" for d in den)


def read_text_file(path, what: str) -> str:
    """The text of a UTF-8 file (``what`` names it in errors), newlines kept as written.

    Parameters
    ----------
    path : str or path-like
        The file.
    what : str
        What the file is, for errors (``"profile"``).

    Returns
    -------
    str
        Its content.

    Raises
    ------
    ConfigError
        When the file cannot be read or is not UTF-8.
    """
    from pathlib import Path

    from smoothride.errors import ConfigError

    path = Path(path)
    try:
        with path.open(newline="") as fh:
            return fh.read()
    except OSError as exc:
        raise ConfigError(f"{what} {path}: cannot read ({exc.strerror})") from None
    except UnicodeDecodeError:
        raise ConfigError(f"{what} {path}: not UTF-8 text") from None


def csv_rows(text: str, what: str, source) -> list[list[str]]:
    """Rows of CSV text with a header and at least two rows of two columns.

    Parameters
    ----------
    text : str
        The CSV's content.
    what : str
        What it is, for errors (``"profile"``).
    source : str or path-like
        Where it came from (a path, an uploaded file's name), for errors.

    Returns
    -------
    list of list of str
        Every row, the header first.

    Raises
    ------
    ConfigError
        When it is too short.
    """
    import csv
    import io

    from smoothride.errors import ConfigError

    rows = list(csv.reader(io.StringIO(text, newline="")))
    if len(rows) < 3 or len(rows[0]) < 2:
        raise ConfigError(f"{what} {source}: needs a header and at least two rows of two columns")
    return rows


def read_csv_rows(path, what: str) -> list[list[str]]:
    """Rows of a CSV file with a header and at least two rows of two columns (``what`` names it in errors).

    Parameters
    ----------
    path : str or path-like
        The CSV file.
    what : str
        What the file is, for errors (``"road profile"``).

    Returns
    -------
    list of list of str
        Every row, the header first.

    Raises
    ------
    ConfigError
        When the file cannot be read, is not UTF-8 or is too short.
    """
    from pathlib import Path

    return csv_rows(read_text_file(path, what), what, Path(path))
