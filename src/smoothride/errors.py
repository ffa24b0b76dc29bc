"""Typed exceptions.  Every message names the parameter, its value with unit, and what is allowed.

A message names the library's parameters as Python does (``bounds``, ``fit_names``, ``out``), and the
error lists those names in :attr:`SmoothrideError.parameters`; a front end shows them under its own
names with :meth:`SmoothrideError.named` (the CLI: its flags, ``--bounds``, ``--fit``, ``--out``).
"""

from __future__ import annotations

import re
from collections.abc import Mapping


class SmoothrideError(Exception):
    """Base class of the errors smoothride raises on purpose.

    Parameters
    ----------
    message : str
        One line naming the parameter, its value with unit, and what is allowed.
    parameter : str or tuple of str
        The parameters the message names as words (a function's argument or a record's field,
        ``bounds``, ``out``), for a front end to show under its own names (:meth:`named`).
    """

    def __init__(self, message: str = "", parameter: str | tuple[str, ...] = ()) -> None:
        super().__init__(message)
        self.parameters = (parameter,) if isinstance(parameter, str) else tuple(parameter)

    def named(self, names: Mapping[str, str]) -> str:
        """The message with each of :attr:`parameters` it names shown as ``names`` calls it.

        A parameter is replaced where it stands as a word: after the start, a space or ``(``, and before
        the end, a space or one of ``=:;,)`` (not inside a path or a quoted value).

        Parameters
        ----------
        names : mapping of str to str
            A parameter's name -> the front end's (``{"bounds": "--bounds"}``); others are kept.

        Returns
        -------
        str
            The message.
        """
        text = str(self)
        for parameter in self.parameters:
            if parameter in names:
                shown = names[parameter].replace("\\", "\\\\")  # a replacement template: its backslashes escaped
                text = re.sub(rf"(?<![^\s(]){re.escape(parameter)}(?=$|[\s=:;,)])", shown, text)
        return text


class ParameterError(SmoothrideError, ValueError):
    """A parameter is missing, of the wrong dimension, or outside its allowed range."""


class ConfigError(ParameterError):
    """A configuration file (TOML, CSV) cannot be read or has unknown or invalid entries."""


class SolverError(SmoothrideError, RuntimeError):
    """A solver cannot run with the given settings or failed to finish."""


class StepTooLargeError(SolverError):
    """The fixed time step is too large for the fastest mode of the model."""


class ResourceLimitError(SmoothrideError, ValueError):
    """A run would need more memory (or steps) than allowed; the message says how to ask for less."""


class SchedulerError(ConfigError):
    """A Dask scheduler's address is malformed, or the scheduler cannot be reached in time."""
