"""Shared fixtures: the thesis's cars, a linear car for exact solutions, the CLI run in-process."""

from __future__ import annotations

import contextlib
import os
import sys
import warnings
from typing import NamedTuple
from unittest import mock

import pytest
from click.testing import CliRunner

from smoothride import OrificeDamper, QuarterCar
from smoothride.thesis.presets import thesis_car

INCH = 0.0254


@pytest.fixture(scope="session")
def shock1():
    return thesis_car(1)


@pytest.fixture(scope="session")
def linear_car():
    """Thesis car with Cb = 0 and no valve: a linear two-degree-of-freedom system."""
    car = thesis_car(2)
    d = car.damper
    damper = OrificeDamper(d.piston_area, d.orifice_area, d.viscous_coefficient, 0.0)
    return car.with_damper(damper)


def undamped(car: QuarterCar) -> QuarterCar:
    """The same car with a damper that transmits no force (Cv = Cb = 0, no valve)."""
    d = getattr(car.damper, "orifice", car.damper)
    return car.with_damper(OrificeDamper(d.piston_area, d.orifice_area, 0.0, 0.0))


class CliRun(NamedTuple):
    exit_code: int
    stdout: str
    stderr: str


# A fresh interpreter's warning filters (no -W): what `smoothride` itself would print on stderr.
_PYTHON_DEFAULT_FILTERS = (("ignore", DeprecationWarning), ("ignore", PendingDeprecationWarning),
                           ("ignore", ImportWarning), ("ignore", ResourceWarning))


def run_cli(*args, cwd=None) -> CliRun:
    """Run ``smoothride ARGS`` in this process, as the console entry point runs it.

    Calls ``smoothride.cli.main`` (where library errors become one line and exit status 2) with
    ``sys.argv`` set, inside click's ``CliRunner`` isolation (stdout and stderr captured apart),
    in ``cwd`` if given. Warnings go to the captured stderr as ``main`` prints them (one line each). An
    exception that ``main`` lets through is raised here, as it would end the command with a traceback.
    """
    from smoothride.cli import main

    runner = CliRunner()
    argv = ["smoothride", *map(str, args)]
    with (runner.isolation() as (out, err, _), contextlib.chdir(cwd or os.getcwd()),
          mock.patch.object(sys, "argv", argv), warnings.catch_warnings()):
        warnings.resetwarnings()
        for action, category in _PYTHON_DEFAULT_FILTERS:
            warnings.simplefilter(action, category)
        code = 0
        try:
            main()
        except SystemExit as exc:  # as the interpreter ends: None is 0, an int is itself, else printed and 1
            if exc.code is None or isinstance(exc.code, int):
                code = exc.code or 0
            else:
                print(exc.code, file=sys.stderr)
                code = 1
        finally:
            sys.stdout.flush()
            sys.stderr.flush()
        return CliRun(code, out.getvalue().decode(runner.charset), err.getvalue().decode(runner.charset))
