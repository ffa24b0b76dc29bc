"""Small helpers the explorer's state modules share: an error as the CLI's one-line message, a control's
text as a quantity (SI), a metric as the tables show it, an upload's bytes as text.
"""

from __future__ import annotations

import math

from smoothride.errors import ConfigError
from smoothride.units import quantity


def one_line(exc: BaseException) -> str:
    """The message the CLI prints for ``exc``: ``ErrorType: message``, on one line.

    Parameters
    ----------
    exc : BaseException
        The error.

    Returns
    -------
    str
        ``ErrorType: message`` with newlines folded.
    """
    text = " ".join(str(exc).split())
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


def optional_quantity(text: str | None, si_unit: str, name: str) -> float | None:
    """A control's text as a quantity in ``si_unit``, ``None`` when it is blank (the equation's value).

    Parameters
    ----------
    text : str or None
        What the user typed, e.g. ``"0.3 in"``; a bare number is SI.
    si_unit : str
        The SI unit, in pint's spelling.
    name : str
        The control's name in messages (the CLI's option where there is one, ``--travel``).

    Returns
    -------
    float or None
        The value [``si_unit``], or ``None`` for a blank control.

    Raises
    ------
    ParameterError
        When the text does not parse or has the wrong dimension.
    """
    if text is None or not str(text).strip():
        return None
    return quantity(str(text).strip(), si_unit, name)


def format_metric(value: float) -> str:
    """A metric as the table shows it: four significant figures, a dash for NaN.

    Parameters
    ----------
    value : float
        The metric [in its column's unit].

    Returns
    -------
    str
        The text.
    """
    return "-" if not math.isfinite(value) else f"{value:.4g}"


def _utf8(data: bytes, what: str, filename: str) -> str:
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        raise ConfigError(f"{what} {filename}: not UTF-8 text") from None
