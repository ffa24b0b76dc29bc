"""The study file (TOML) and the table of cases it defines.

::

    [study]
    name = "valve frequency"
    duration = "1.3 s"
    chunk_size = 2000          # cases per chunk (one Parquet file each)
    seed = 1                   # for quasi-random samples

    [base]
    preset = 1                 # the thesis car with shock 1, 2 or 3 (or: config = "car.toml", damper = "NAME")
    valve_travel = "needed"    # r_max = A2/omega_n^2 for the design step (the thesis's program), or "fixed"
    design_step = "1 in"

    [input]
    type = "step"              # step, ramp, sine, bump (as `smoothride simulate`)
    height = "1 in"

    [vary]                     # a full grid over every listed parameter ...
    "valve.natural_frequency" = { grid = ["20 rad/s", "160 rad/s", 29] }
    "vehicle.tire_rate" = { values = ["600 lbf/in", "1200 lbf/in", "1850 lbf/in"] }

    [sample]                   # ... and/or quasi-random samples; with both, every sample is
                               # crossed with every grid point (case = sample * n_grid + grid)
    method = "sobol"           # or "lhs"
    n = 4096
    "vehicle.sprung_mass" = { range = ["2 lbf*s^2/in", "4 lbf*s^2/in"] }

    [metrics]
    keep = ["max_jerk", "overshoot_percent", "comfort.weighted_rms"]   # Summary fields, comfort.* metrics

    [optimize]                 # optional: per case, the best value of one more parameter
    parameter = "valve.damping_ratio"
    range = [0.1, 0.6]
    objective = "max_jerk"     # minimised; any Summary field
    points = 13                # a grid, then a finer grid in the best bracket

``[study] model`` is ``"quarter_car"`` (the only model sweeps run so far).  ``comfort.*``
metrics (``weighted_rms``, ``vibration_dose_value``, ``rms_jerk``, ... of
:class:`smoothride.comfort.ride.RideMetrics`) need each case's time history, so they run case by
case instead of on the batch kernel.

The tables are the models below (:class:`StudyFile`); unknown keys are errors in every table.
Their JSON Schema ships as ``smoothride/schemas/study.schema.json``.
"""

from __future__ import annotations

import copy
import hashlib
import itertools
import json
import re
import tomllib
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, ClassVar, Literal

import numpy as np
from pydantic import ConfigDict, Field, StrictInt, StrictStr, create_model, model_validator

from smoothride.errors import ConfigError, ParameterError
from smoothride.parameters import PARAMETERS
from smoothride.response import Summary
from smoothride.schemas import Quantity, Table, refuse, tagged, to_si, validate
from smoothride.studies.sampling import CaseTable

#: the most points scipy's Sobol sequence makes (its 30-bit direction numbers)
SOBOL_MAX_POINTS = 2**30

SUMMARY_FIELDS = tuple(Summary.UNITS)
#: comfort metrics a study may keep (need a full time history per case: slower)
COMFORT_FIELDS = ("weighted_rms", "vibration_dose_value", "maximum_transient_vibration_value", "crest_factor",
                  "rms_jerk", "rms_dynamic_tire_load", "liftoff_fraction", "peak_travel", "rms_travel")
#: models a study can run
MODELS = ("quarter_car",)
#: the keys of a study file whose values name files, as (table, key): resolved relative to the
#: study file, and their content is part of the study (:attr:`Study.fingerprint`)
FILE_KEYS = (("base", "config"),)
#: The rule everywhere (CLI, car TOML, study TOML): a dimensional quantity carries its unit
#: (``duration = "0.5 s"``); a bare number is refused with the units to write.  Bare numbers are
#: only for dimensionless values (ratios, counts, seeds).  The one switch for study files.
BARE_NUMBERS_ARE_SI = False


def _quantity(unit: str, **options):
    """A value with units in a study file (bare numbers as :data:`BARE_NUMBERS_ARE_SI` says)."""
    return Quantity(unit, bare_numbers=BARE_NUMBERS_ARE_SI, **options)


# the names a key allows, built from the tuples above (to mypy: a str)
if TYPE_CHECKING:
    ModelName = str
    SummaryField = str
    KeptMetric = str
    ParameterName = str
else:
    ModelName = Literal[MODELS]
    SummaryField = Literal[SUMMARY_FIELDS]
    KeptMetric = Literal[SUMMARY_FIELDS + tuple(f"comfort.{c}" for c in COMFORT_FIELDS)]
    ParameterName = Literal[tuple(PARAMETERS)]


# --------------------------------------------------------------------------- the tables


class StudyTable(Table):
    """The study itself: ``[study]``."""

    name: StrictStr | None = Field(None, description="a title for reports")
    duration: Annotated[float, _quantity("s", positive=True)] = Field("1.3 s", validate_default=True,
                                                    description="simulated time of each case")
    chunk_size: StrictInt = Field(2000, ge=1, description="cases per chunk (one Parquet file each)")
    seed: StrictInt = Field(0, ge=0, description="seed of the quasi-random samples")
    model: ModelName = Field("quarter_car", description="the vehicle model the sweep runs")


class BaseTable(Table):
    """The base car every case starts from: ``[base]``."""

    preset: Literal[1, 2, 3] = Field(1, description="the thesis car with shock 1, 2 or 3")
    config: StrictStr | None = Field(None, description="a car file (TOML) instead of a preset")
    damper: StrictStr | None = Field(None, description="the damper of the car file (default: its first)")
    valve_travel: Literal["needed", "fixed"] = Field(
        "needed", description="needed: r_max = A2/omega_n^2 for the design step (as the thesis), or fixed")
    design_step: Annotated[float, _quantity("m")] = Field("1 in", validate_default=True,
                                        description="s_t, the design step of valve_travel = needed")


class StepInput(Table):
    """A step road input."""

    type: Literal["step"] = "step"
    height: Annotated[float, _quantity("m")] = Field("1 in", validate_default=True, description="step height")


class RampInput(Table):
    """A ramp road input."""

    type: Literal["ramp"]
    height: Annotated[float, _quantity("m")] = Field("1 in", validate_default=True, description="ramp height")
    velocity: Annotated[float, _quantity("m/s")] = Field("15.4 in/s", validate_default=True, description="rate of rise")


class SineInput(Table):
    """A sinusoidal road input."""

    type: Literal["sine"]
    amplitude: Annotated[float, _quantity("m")] = Field("1 in", validate_default=True, description="amplitude")
    angular_frequency: Annotated[float, _quantity("rad/s")] = Field("18 rad/s", validate_default=True,
                                                                    description="omega")


class BumpInput(Table):
    """A square bump driven over."""

    type: Literal["bump"]
    height: Annotated[float, _quantity("m")] = Field("1 in", validate_default=True, description="bump height")
    length: Annotated[float, _quantity("m")] = Field("1 ft", validate_default=True, description="bump length")
    speed: Annotated[float, _quantity("m/s")] = Field("20 mph", validate_default=True, description="driving speed")


#: the road input, chosen by its ``type``
if TYPE_CHECKING:
    RoadInput = StepInput | RampInput | SineInput | BumpInput
else:
    RoadInput = tagged("step", step=StepInput, ramp=RampInput, sine=SineInput, bump=BumpInput)


_AXES = "values = [...], grid = [low, high, n] or range = [low, high]"


class _Axis(Table):
    """Exactly one of values, grid, range; a range has low < high."""

    model_config = ConfigDict(json_schema_extra={"minProperties": 1, "maxProperties": 1})
    #: the SI unit of the values
    UNIT: ClassVar[str] = ""
    if TYPE_CHECKING:  # the keys of the models made by _axis ([sample]: range only)
        values: list[float] | None
        grid: tuple[float, float, int] | None
        range: tuple[float, float] | None

    @model_validator(mode="after")
    def _one_kind(self):
        if len(self.model_fields_set) != 1:
            raise refuse(f"{{name}}: give one of {_AXES}")
        span = getattr(self, "range", None)
        if span is not None and not span[0] < span[1]:
            got = f"[{span[0]:g} {self.UNIT}, {span[1]:g} {self.UNIT}]"
            raise refuse(f"{{name}}: range needs low < high, got {got}")
        return self


def _identifier(text: str) -> str:
    return re.sub(r"\W", "_", text)


@cache
def _axis(unit: str, sampled: bool = False) -> type[Table]:
    """The table of one parameter in ``unit``: values, grid or range ([sample]: range only)."""
    q = Annotated[float, _quantity(unit)]
    span: tuple[Any, Any] = (tuple[q, q], Field(... if sampled else None, description="[low, high]"))
    if sampled:
        kinds: dict[str, Any] = {"range": span}
        name, doc = f"Range_{_identifier(unit)}", f"A sampled parameter in {unit}: range = [low, high]."
    else:
        kinds = {
            "values": (list[q], Field(None, min_length=1, description="one or more values")),
            "grid": (tuple[q, q, Annotated[StrictInt, Field(ge=2)]],
                     Field(None, description="[low, high, n] for n values from low to high")),
            "range": span,
        }
        name, doc = f"Axis_{_identifier(unit)}", f"A varied parameter in {unit}: one of {_AXES}."
    model = create_model(name, __base__=_Axis, __doc__=doc, **kinds)
    model.UNIT = unit
    return model


class _Parameters(Table):
    KEY_NOUN = "parameter"


if TYPE_CHECKING:  # models made by create_model: one optional key per parameter (and method, n)
    class VaryTable(_Parameters):
        def __getattr__(self, name: str) -> Any: ...

    class SampleTable(_Parameters):
        method: str
        n: int

        def __getattr__(self, name: str) -> Any: ...
else:
    VaryTable = create_model(
        "VaryTable", __base__=_Parameters,
        __doc__="A full grid over every listed parameter: ``[vary]``.",
        **{_identifier(p): (_axis(u), Field(None, alias=p, description=_AXES)) for p, u in PARAMETERS.items()},
    )
    SampleTable = create_model(
        "SampleTable", __base__=_Parameters,
        __doc__="Quasi-random samples over the listed parameters' ranges: ``[sample]``.",
        method=(Literal["sobol", "lhs"], Field("sobol", description="Sobol (scrambled) or Latin hypercube")),
        n=(StrictInt, Field(ge=1, description="number of samples")),
        **{_identifier(p): (_axis(u, sampled=True), Field(None, alias=p, description="range = [low, high]"))
           for p, u in PARAMETERS.items()},
    )


class MetricsTable(Table):
    """What each case keeps: ``[metrics]``."""

    keep: list[KeptMetric] = Field(
        ["max_jerk", "overshoot_percent", "max_acceleration"],
        description="Summary fields, and comfort.* metrics (these need each case's time history: slower)")


class OptimizeTable(Table):
    """Per case, the best value of one more parameter: ``[optimize]``."""

    parameter: ParameterName = Field(description="the parameter to optimise")
    range: tuple[float | str, float | str] = Field(description="[low, high] with the parameter's unit")
    objective: SummaryField = Field("max_jerk", description="the Summary field minimised")
    points: StrictInt = Field(13, ge=3, description="points of the grid, then of the finer grid")


class StudyFile(Table):
    """A study file: the cases of a parameter sweep and what each keeps."""

    KEY_NOUN = "table"
    LABEL = "study"

    study: StudyTable = Field(default_factory=StudyTable, description="the study itself")
    base: BaseTable | None = Field(None, description="the base car (default: the thesis car with shock 1)")
    input: RoadInput | None = Field(
        None, description="the road input (default: a 1 in step)")
    vary: VaryTable | None = Field(None, description="a full grid over every listed parameter")
    sample: SampleTable | None = Field(None, description="quasi-random samples, crossed with the grid")
    metrics: MetricsTable = Field(default_factory=MetricsTable, description="what each case keeps")
    optimize: OptimizeTable | None = Field(None, description="per case, the best value of one more parameter")


# --------------------------------------------------------------------------- the study

@dataclass(frozen=True)
class Optimisation:
    """A per-case 1-D optimisation: the value of ``parameter`` in [low, high] that minimises the
    Summary field ``objective``, by a grid of ``points`` and a finer grid of ``points`` in the best
    bracket (resolution (high - low) / (points - 1)^2).

    Parameters
    ----------
    parameter : str
        The optimised parameter, a key of :data:`PARAMETERS`.
    low, high : float
        Its range [SI unit of ``parameter``, :data:`PARAMETERS`].
    objective : str
        The :class:`~smoothride.response.Summary` field minimised.
    points : int
        Points of each grid (>= 3).
    """

    parameter: str
    low: float
    high: float
    objective: str
    points: int


@dataclass(frozen=True)
class Study:
    """A parsed study: plain data (JSON-serialisable ``raw``) plus the case table.

    Parameters
    ----------
    raw : dict
        The study's tables as read from TOML.
    names : tuple of str
        The varied parameters (keys of :data:`PARAMETERS`): the sampled ones, then the grid's.
    table : CaseTable
        The case table, made a chunk at a time (:mod:`smoothride.studies.sampling`): rows of
        ``n_parameters`` values, column j in the SI unit of ``names[j]`` [kg, N/m, m^2, N s/m,
        N s^2/m^2, rad/s or -].
    metrics : tuple of str
        What each case keeps: Summary fields and ``comfort.*`` metrics.
    chunk_size : int
        Cases per chunk (one Parquet file each).
    duration : float
        Simulated time of each case [s].
    optimisation : Optimisation or None
        The per-case optimisation of ``[optimize]``, if any.
    inputs : tuple of (str, str, str)
        ``(key, absolute path, SHA-256)`` of every file the study names (:data:`FILE_KEYS`).
    """

    raw: dict
    names: tuple[str, ...]
    table: CaseTable
    metrics: tuple[str, ...]
    chunk_size: int
    duration: float
    optimisation: Optimisation | None = None
    #: ``(key, absolute path, SHA-256)`` of every file the study names (:data:`FILE_KEYS`)
    inputs: tuple[tuple[str, str, str], ...] = ()

    @property
    def summary_metrics(self) -> tuple[str, ...]:
        """The kept :class:`~smoothride.response.Summary` fields (from the batch kernel)."""
        return tuple(m for m in self.metrics if not m.startswith("comfort."))

    @property
    def comfort_metrics(self) -> tuple[str, ...]:
        """The kept ``comfort.*`` metrics, without the prefix (each needs its case's time history)."""
        return tuple(m.split(".", 1)[1] for m in self.metrics if m.startswith("comfort."))

    @property
    def n_cases(self) -> int:
        """The number of cases: rows of the case table."""
        return self.table.n_cases

    @property
    def values(self) -> np.ndarray:
        """The whole case table, shape (n_cases, n_parameters) [SI unit of each of :attr:`names`]
        (made on each call; runs take it a chunk at a time, :meth:`chunk`)."""
        return self.table.rows(0, self.n_cases)

    @property
    def n_chunks(self) -> int:
        """The number of chunks of :attr:`chunk_size` cases (the last one may be shorter)."""
        return -(-self.n_cases // self.chunk_size)

    def chunk(self, index: int) -> tuple[np.ndarray, np.ndarray]:
        """(case numbers, parameter rows) of chunk ``index``.

        Parameters
        ----------
        index : int
            The chunk's number, from 0 to :attr:`n_chunks` - 1.

        Returns
        -------
        cases : ndarray of int
            The case numbers of the chunk.
        rows : ndarray
            Their rows of the case table, shape (n, n_parameters) [SI unit of each of :attr:`names`].
        """
        lo = index * self.chunk_size
        hi = min(lo + self.chunk_size, self.n_cases)
        return np.arange(lo, hi), self.table.rows(lo, hi)

    @property
    def resolved(self) -> dict:
        """``raw`` with every file it names (:data:`FILE_KEYS`) as an absolute path: what workers
        rebuild the study from, in any working directory."""
        raw = copy.deepcopy(self.raw)
        for key, path, _ in self.inputs:
            table, name = key.split(".")
            raw[table][name] = path
        return raw

    @property
    def fingerprint(self) -> dict:
        """What the results depend on: the definition (file names left out), the SHA-256 of the
        content of every file it names, the package version and the kernel sources' hash."""
        from smoothride import __version__
        from smoothride.kernel.compiler import kernel_sources_hash

        definition = copy.deepcopy(self.raw)
        for key, _, _ in self.inputs:
            table, name = key.split(".")
            definition[table][name] = "<file>"
        return {"definition": _sha256(json.dumps(definition, sort_keys=True).encode()),
                "inputs": {key: sha for key, _, sha in self.inputs},
                "version": __version__, "kernel": kernel_sources_hash()}

    @property
    def digest(self) -> str:
        """SHA-256 of :attr:`fingerprint`: a results folder belongs to one study, its input files,
        package and kernel."""
        return _sha256(json.dumps(self.fingerprint, sort_keys=True).encode())


def _sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def _inputs(raw: dict, root: Path) -> tuple[tuple[str, str, str], ...]:
    """``(key, absolute path, SHA-256 of its content)`` of every file the study names, relative
    paths taken from ``root``."""
    found = []
    for table, name in FILE_KEYS:
        value = (raw.get(table) or {}).get(name)
        if value is None:
            continue
        path = None
        try:
            path = (root / Path(value).expanduser()).resolve()
            content = path.read_bytes()
        except (OSError, ValueError, RuntimeError) as exc:  # ValueError: a NUL; RuntimeError: a loop or ~user
            where = f" ({path})" if path is not None else ""
            reason = getattr(exc, "strerror", None) or exc
            raise ConfigError(f"{table}.{name} = {value!r}{where}: cannot read ({reason})") from None
        found.append((f"{table}.{name}", str(path), _sha256(content)))
    return tuple(found)


#: bytes a case costs while its chunk runs (its car, damper and valve records, its summary and row)
CASE_BYTES = 4000


def _axis_length(axis: _Axis) -> int:
    """How many values one [vary] parameter takes, counted before any is made."""
    if axis.values is not None:
        return len(axis.values)
    if axis.grid is not None:
        return int(axis.grid[2])
    assert axis.range is not None  # exactly one of the three (_Axis._one_kind)
    return len(axis.range)


def check_study_size(spec, grid_names: tuple[str, ...], sample_names: tuple[str, ...], optimisation) -> None:
    """Refuse, before any case is made, a study whose case table or chunk would not fit in memory.

    Parameters
    ----------
    spec : StudyFile
        The validated study.
    grid_names, sample_names : tuple of str
        The parameters on the grid and sampled.
    optimisation : Optimisation or None
        The per-case optimisation (each case then runs ``2 x points`` cars).

    Raises
    ------
    ResourceLimitError
        With what the study would need and how to ask for less.
    """
    from smoothride.resources import FLOAT_BYTES, check_memory

    n_grid = 1
    for p in grid_names:
        n_grid *= _axis_length(getattr(spec.vary, _identifier(p)))
    n_samples = spec.sample.n if sample_names else 1
    if sample_names and spec.sample.method == "sobol" and n_samples > SOBOL_MAX_POINTS:
        raise ConfigError(f"sample.n = {n_samples}: a Sobol sequence has at most 2**30 = {SOBOL_MAX_POINTS} points; "
                          "take fewer samples (or a [vary] grid beside them)")
    n_cases, n_params = n_grid * n_samples, len(grid_names) + len(sample_names)
    # what the case table holds (studies.sampling): the grid's points, made whole, and a Latin
    # hypercube's strata (4-byte integers); a Sobol sequence is drawn a chunk at a time
    held = 3.0 * n_grid * max(len(grid_names), 1) * FLOAT_BYTES
    if sample_names and spec.sample.method == "lhs":
        held += (4.0 if n_samples < 2**31 else 8.0) * n_samples * len(sample_names)
    check_memory(held, f"the study's case table ({float(n_cases):.3g} cases x {n_params} parameters)",
                 "vary fewer values, use a coarser grid or fewer samples, or split the study into several")
    per_case = (2 * optimisation.points if optimisation is not None else 1) * CASE_BYTES
    check_memory(float(min(spec.study.chunk_size, n_cases)) * per_case,
                 f"one chunk of {spec.study.chunk_size} cases"
                 + (f" with {optimisation.points}-point optimisations" if optimisation is not None else ""),
                 "lower study.chunk_size (or optimize.points)")


def _points(axis: _Axis) -> np.ndarray:
    """The values of one [vary] parameter (SI)."""
    if axis.values is not None:
        return np.array(axis.values)
    if axis.grid is not None:
        return np.linspace(*axis.grid)
    return np.array(axis.range)


def parse_study(raw: dict, root: str | Path | None = None) -> Study:
    """Validate a study definition (as read from TOML) and build its case table.

    Parameters
    ----------
    raw : dict
        The study's tables, as :func:`tomllib.loads` returns them.
    root : str, Path or None
        The folder that relative file names (``base.config``) are relative to: the study file's
        folder for :func:`load_study`; None is the working directory.

    Returns
    -------
    Study
        The study, its cases and the hash of every file it names.
    """
    spec = validate(StudyFile, raw)
    inputs = _inputs(raw, Path.cwd() if root is None else Path(root))
    study = spec.study
    vary, sample = raw.get("vary") or {}, raw.get("sample") or {}
    if not vary and not sample:
        raise ConfigError("a study needs a [vary] or a [sample] table")
    optimisation = _optimisation(spec.optimize)
    check_study_size(spec, tuple(vary), tuple(p for p in sample if p in PARAMETERS), optimisation)
    grid_names: tuple[str, ...] = ()
    grid = np.zeros((1, 0))
    if vary:
        grid_names = tuple(vary)
        axes = [_points(getattr(spec.vary, _identifier(p))) for p in grid_names]
        grid = np.array(list(itertools.product(*axes)), dtype=float)
    sample_names: tuple[str, ...] = ()
    table = CaseTable.make(grid)
    if sample:
        assert spec.sample is not None  # the [sample] table, validated
        sample_names = tuple(p for p in sample if p in PARAMETERS)
        table = _sampled(spec.sample, sample_names, study.seed, grid)
    both = sorted(set(grid_names) & set(sample_names))
    if both:
        raise ConfigError(f"{both[0]!r} is both sampled and on the grid; give it in one table")
    names = sample_names + grid_names
    if optimisation is not None and optimisation.parameter in names:
        raise ConfigError(f"optimize.parameter {optimisation.parameter!r} is also varied; optimise it or vary it")
    return Study(raw=raw, names=names, table=table, metrics=tuple(spec.metrics.keep),
                 chunk_size=study.chunk_size, duration=study.duration, optimisation=optimisation,
                 inputs=inputs)


def _optimisation(table: OptimizeTable | None) -> Optimisation | None:
    """The ``[optimize]`` table: parameter, range = [low, high] in its unit, objective, points."""
    if table is None:
        return None
    path, unit = table.parameter, PARAMETERS[table.parameter]
    lo, hi = (to_si(v, unit, f"optimize.range[{i}] ({path})", bare_numbers=BARE_NUMBERS_ARE_SI)
              for i, v in enumerate(table.range))
    if not lo < hi:
        raise ConfigError(f"optimize.range = {list(table.range)!r} needs low < high")
    return Optimisation(path, lo, hi, table.objective, table.points)


def _sampled(table: SampleTable, names: tuple[str, ...], seed: int, grid: np.ndarray) -> CaseTable:
    """The case table of the [sample] table (Sobol or Latin hypercube over the ranges) crossed with ``grid``."""
    if not names:
        raise ConfigError("sample: give at least one parameter, with range = [low, high]")
    bounds = np.array([getattr(table, _identifier(p)).range for p in names])
    return CaseTable.make(grid, table.method, table.n, bounds, seed)


def load_study(path: str | Path) -> Study:
    """Read and parse a study TOML file; the files it names are relative to its folder.

    Parameters
    ----------
    path : str or Path
        The study file (TOML).

    Returns
    -------
    Study
        The study, its cases and the hash of every file it names (:func:`parse_study`).

    Raises
    ------
    ConfigError
        If the file cannot be read, is not TOML, or the study is invalid (one line naming the file,
        ``table.key``, the value and the unit).
    """
    path = Path(path)
    try:
        raw = tomllib.loads(path.read_text())
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read ({exc.strerror})") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise ConfigError(f"{path}: not valid TOML ({exc})") from None
    try:
        return parse_study(raw, path.parent)
    except ParameterError as exc:
        raise ConfigError(f"{path}: {exc}") from None
