"""The design study behind eq. 2.14, by full simulation (Chapter II, "Natural Frequency of Valve").

"A total of 669 different combinations of parameters were investigated.  For each combination,
nine values of natural frequencies were considered and a best value was chosen for each
combination.  These best values ... were related to the parameters of the system by various
polynomials" (Speckhart 1966).

The study file ``thesis_design_study.toml`` (shipped beside this module) samples the eight
parameters m1, m2, k, Kt, A, Ac, Cv, Cb by Sobol ([sample], 669 rows) and crosses every row
with the valve frequencies of [vary] (20, 40, ..., 180 rad/s).  The study spec
(:mod:`smoothride.studies.spec`) does not accept [sample] and [vary] together yet, so this
module builds that product itself and runs it on :func:`smoothride.simulate_batch`, building
each car with :func:`smoothride.studies.cases.apply` exactly as the sweep engine does.

Criterion (as the thesis's program, Appendix F): the largest positive body jerk on the 1-inch
step over 1.3 s, with valve damping zeta = 0.25, valve travel r_max = A2/omega_n^2
(A2 = Kt s_t/m2, s_t = 1 in), Av_max = 2.5 Ac and the valve mass of shock #1.

Two optima per combination:

- best of nine: the grid value with the lowest peak jerk (the thesis's way);
- continuous: bounded golden-section search of the same objective in the bracket
  [omega_(j-1), omega_(j+1)] around the best grid value j, run in lock step for all
  combinations (each iteration one batch).  The peak jerk has a kink (it can also jump) where
  the second jerk peak takes over from the first, so the search is confined to the grid's
  bracket and the result is the best point evaluated, grid points included: never worse than
  the best of nine.

``smoothride thesis-study --out DIR`` runs the study (this module), its analysis
(:mod:`smoothride.thesis.analysis`: the refits of :mod:`smoothride.studies.regression`,
the jerk penalty of eq. 2.14 and the Sobol indices of :mod:`smoothride.studies.sobol`), and
writes ``results.parquet``, ``report.json`` and ``fitted_law.json``.
"""

from __future__ import annotations

import json
import math
import tomllib
import warnings
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np

from smoothride.design.equations import valve_natural_frequency
from smoothride.errors import ConfigError
from smoothride.parameters import PARAMETERS
from smoothride.studies.cases import base_car, road
from smoothride.studies.spec import parse_study
from smoothride.units import INCH, POUND_FORCE, quantity
from smoothride.vehicles import QuarterCar

#: the study file shipped with the package, under ``smoothride/studies/data``
STUDY_FILE = "thesis_design_study.toml"
FREQUENCY = "valve.natural_frequency"
GOLDEN = (math.sqrt(5.0) - 1.0) / 2.0  # 0.618...

_LB_S2_IN = POUND_FORCE / INCH
#: the eight combination parameters: short symbol, factor SI -> inch-pound-second, IPS unit
SYMBOLS = {
    "vehicle.sprung_mass": ("m1", 1 / _LB_S2_IN, "lb s^2/in"),
    "vehicle.unsprung_mass": ("m2", 1 / _LB_S2_IN, "lb s^2/in"),
    "vehicle.suspension_rate": ("k", INCH / POUND_FORCE, "lb/in"),
    "vehicle.tire_rate": ("Kt", INCH / POUND_FORCE, "lb/in"),
    "damper.piston_area": ("A", 1 / INCH**2, "in^2"),
    "damper.orifice_area": ("Ac", 1 / INCH**2, "in^2"),
    "damper.viscous_coefficient": ("Cv", INCH / POUND_FORCE, "lb s/in"),
    "damper.bernoulli_coefficient": ("Cb", INCH**2 / POUND_FORCE, "lb s^2/in^2"),
}


def study_text() -> str:
    """The shipped study file's text (read through importlib.resources).

    Returns
    -------
    str
        The TOML of the study.
    """
    return (resources.files("smoothride.thesis") / STUDY_FILE).read_text(encoding="utf-8")


@dataclass(frozen=True)
class ThesisStudy:
    """The design study: parameter combinations (SI) crossed with valve frequencies.

    Attributes
    ----------
    raw : dict
        The study definition as read from TOML.
    names : tuple of str
        The sampled parameters (study paths such as ``vehicle.tire_rate``).
    combinations : ndarray
        (n_combinations, len(names)) sampled values, SI [m^2, N/m, kg as the names say].
    frequencies : ndarray
        The valve natural frequencies of the grid [rad/s].
    fixed : tuple of (str, float)
        Single-valued [vary] entries applied to every case (area ratio, damping ratio).
    bounds : ndarray
        (len(names), 2) sampling ranges, SI [as the names say].
    duration : float
        Simulated time [s].
    """

    raw: dict
    names: tuple[str, ...]
    combinations: np.ndarray
    frequencies: np.ndarray
    fixed: tuple[tuple[str, float], ...]
    bounds: np.ndarray
    duration: float

    @property
    def n_combinations(self) -> int:
        """How many parameter combinations the study has."""
        return self.combinations.shape[0]

    def column(self, name: str, rows: np.ndarray | None = None) -> np.ndarray:
        """One sampled parameter of each row.

        Parameters
        ----------
        name : str
            A study path of :attr:`names`, e.g. ``vehicle.tire_rate``.
        rows : ndarray or None
            Combinations, shape (m, len(names)), SI [as the names say]; default all.

        Returns
        -------
        ndarray
            Its values, SI [its unit: m^2 for an area, N/m for a rate, kg for a mass].
        """
        rows = self.combinations if rows is None else rows
        return rows[:, self.names.index(name)]

    def area_ratio(self, rows: np.ndarray | None = None) -> np.ndarray:
        """A/Ac [-] of each row.

        Parameters
        ----------
        rows : ndarray or None
            Combinations, shape (m, len(names)), SI [m^2, N/m, kg as the names say]; default all.

        Returns
        -------
        ndarray
            A/Ac [-].
        """
        return self.column("damper.piston_area", rows) / self.column("damper.orifice_area", rows)

    def wheel_frequency(self, rows: np.ndarray | None = None) -> np.ndarray:
        """omega_2 = sqrt(Kt/m2) [rad/s] of each row.

        Parameters
        ----------
        rows : ndarray or None
            Combinations, shape (m, len(names)), SI [m^2, N/m, kg as the names say]; default all.

        Returns
        -------
        ndarray
            omega_2 [rad/s].
        """
        return np.sqrt(self.column("vehicle.tire_rate", rows) / self.column("vehicle.unsprung_mass", rows))


def load_thesis_study(source: str | Path | None = None, n_combinations: int | None = None,
                      seed: int | None = None) -> ThesisStudy:
    """Read the study (the shipped file by default); optionally fewer combinations or another seed.

    The combinations are exactly the rows the sweep engine makes of the [sample] table
    (:func:`smoothride.studies.spec.parse_study`, scrambled Sobol with the study's seed).

    Parameters
    ----------
    source : str or Path or None
        A study TOML; default the shipped one.
    n_combinations : int or None
        How many combinations to sample instead of the file's.
    seed : int or None
        Seed of the Sobol sample instead of the file's.

    Returns
    -------
    ThesisStudy
        The study.

    Raises
    ------
    ConfigError
        When the file is not valid TOML or lacks its [sample] or [vary] table.
    """
    text = study_text() if source is None else Path(source).read_text()
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{source or STUDY_FILE}: not valid TOML ({exc})") from None
    vary, sample = raw.get("vary"), raw.get("sample")
    if not vary or not sample or FREQUENCY not in vary:
        raise ConfigError(f"the design study needs a [sample] table and a [vary] table with {FREQUENCY!r}")
    sample_raw = {k: v for k, v in raw.items() if k != "vary"}
    if n_combinations is not None or seed is not None:
        sample_raw = json.loads(json.dumps(sample_raw))
        if n_combinations is not None:
            sample_raw["sample"]["n"] = n_combinations
        if seed is not None:
            sample_raw.setdefault("study", {})["seed"] = seed
    with warnings.catch_warnings():  # 669 is not a power of two: scipy warns about balance
        warnings.filterwarnings("ignore", message=".*balance properties of Sobol.*")
        combos = parse_study(sample_raw)
    grid = parse_study({k: v for k, v in raw.items() if k != "sample"})
    col = grid.names.index(FREQUENCY)
    others = [j for j in range(len(grid.names)) if j != col]
    fixed = []
    for j in others:
        values = np.unique(grid.values[:, j])
        if values.size != 1:
            raise ConfigError(f"vary.{grid.names[j]}: the design study varies only {FREQUENCY}; give one value")
        fixed.append((grid.names[j], float(values[0])))
    frequencies = np.unique(grid.values[:, col])
    names = combos.names
    for needed in ("damper.piston_area", "damper.orifice_area", "vehicle.tire_rate", "vehicle.unsprung_mass"):
        if needed not in names:
            raise ConfigError(f"sample: the design study must sample {needed!r} (an input of eq. 2.14)")
    bounds = np.array([[quantity(v, PARAMETERS[p], f"sample.{p}") for v in sample_raw["sample"][p]["range"]]
                       for p in names])
    return ThesisStudy(raw=raw, names=names, combinations=combos.values, frequencies=frequencies,
                       fixed=tuple(fixed), bounds=bounds, duration=combos.duration)


# --------------------------------------------------------------------------- simulation


@dataclass(frozen=True)
class _Setup:
    car: QuarterCar
    road: object
    names: tuple[str, ...]
    fixed: np.ndarray
    raw: dict  # the study with base.design_step already in metres (apply() would parse it per case)


def _setup(study: ThesisStudy) -> _Setup:
    names = study.names + tuple(n for n, _ in study.fixed) + (FREQUENCY,)
    raw = json.loads(json.dumps(study.raw))
    base = raw.setdefault("base", {})
    base["design_step"] = quantity(base.get("design_step", "1 in"), "m", "base.design_step")
    return _Setup(base_car(study.raw), road(study.raw), names, np.array([v for _, v in study.fixed]), raw)


def peak_jerk(study: ThesisStudy, rows: np.ndarray, frequencies: np.ndarray, setup: _Setup | None = None) -> np.ndarray:
    """Largest positive body jerk [m/s^3] of each (row, frequency) pair, by full simulation.

    ``rows`` is (m, len(study.names)) SI, ``frequencies`` (m,) [rad/s].  NaN where the car is
    refused (``ParameterError``) or its simulation fails or is not finite.

    Parameters
    ----------
    study : ThesisStudy
        The study.
    rows : ndarray
        Combinations, shape (m, len(study.names)), SI [as the names say].
    frequencies : ndarray
        The valve natural frequency of each row [rad/s].
    setup : _Setup or None
        The base car, road and fixed values shared by calls; made from ``study`` when ``None``.

    Returns
    -------
    ndarray
        Peak jerk of each row [m/s^3].
    """
    from smoothride.batch import run_columns
    from smoothride.parameters import sizing_options

    setup = setup or _setup(study)
    rows = np.atleast_2d(np.asarray(rows, dtype=float))
    frequencies = np.broadcast_to(np.asarray(frequencies, dtype=float), (rows.shape[0],))
    values = np.column_stack([rows, np.broadcast_to(np.asarray(setup.fixed, dtype=float),
                                                    (rows.shape[0], len(setup.fixed))), frequencies])
    travel, step = sizing_options(setup.raw)
    result = run_columns(setup.car, {n: values[:, j] for j, n in enumerate(setup.names)}, setup.road,
                         study.duration, valve_travel=travel, design_step=step, metrics=("max_jerk",))
    jerk = result["max_jerk"]
    return np.where(np.isfinite(jerk), jerk, np.nan)


@dataclass(frozen=True)
class GridSearch:
    """Peak jerk of every combination at every grid frequency, and the best of them.

    Attributes
    ----------
    frequencies : ndarray
        (n_freq,) [rad/s].
    jerk : ndarray
        (n, n_freq) peak jerk [m/s^3]; NaN for failed cases.
    best_index : ndarray of int
        (n,) index of the lowest peak jerk.
    best_frequency, best_jerk : ndarray
        (n,) the best grid frequency [rad/s] and its peak jerk [m/s^3].
    """

    frequencies: np.ndarray
    jerk: np.ndarray
    best_index: np.ndarray
    best_frequency: np.ndarray
    best_jerk: np.ndarray


@dataclass(frozen=True)
class Optimum:
    """Continuous optimum of the peak jerk in each combination's bracket.

    Attributes
    ----------
    frequency, jerk : ndarray
        (n,) the best frequency evaluated [rad/s] and its peak jerk [m/s^3].
    bracket : ndarray
        (n, 2) the final search interval [rad/s].
    evaluations : int
        Simulations per combination spent by the refinement (beyond the grid).
    """

    frequency: np.ndarray
    jerk: np.ndarray
    bracket: np.ndarray
    evaluations: int


def best_of_grid(study: ThesisStudy, rows: np.ndarray | None = None, setup: _Setup | None = None) -> GridSearch:
    """The thesis's way: simulate every grid frequency, keep the one with the lowest peak jerk.

    Parameters
    ----------
    study : ThesisStudy
        The study.
    rows : ndarray or None
        Combinations, SI [as the names say]; default all.
    setup : _Setup or None
        Shared by calls; made from ``study`` when ``None``.

    Returns
    -------
    GridSearch
        Every grid frequency's peak jerk and the best.
    """
    setup = setup or _setup(study)
    rows = study.combinations if rows is None else np.atleast_2d(rows)
    n, f = rows.shape[0], study.frequencies
    jerk = peak_jerk(study, np.repeat(rows, f.size, axis=0), np.tile(f, n), setup).reshape(n, f.size)
    filled = np.where(np.isnan(jerk), np.inf, jerk)
    best = np.argmin(filled, axis=1)
    bj = filled[np.arange(n), best]
    return GridSearch(f, jerk, best, np.where(np.isfinite(bj), f[best], np.nan), np.where(np.isfinite(bj), bj, np.nan))


def refine(study: ThesisStudy, grid: GridSearch, rows: np.ndarray | None = None, xtol: float = 1.0,
           setup: _Setup | None = None) -> Optimum:
    """Golden-section search of the peak jerk in [omega_(j-1), omega_(j+1)] around each best grid value.

    All combinations advance in lock step, one batch of simulations per iteration, until every
    bracket is narrower than ``xtol`` [rad/s].  The result is the lowest peak jerk evaluated,
    the grid's best included, so it is never worse than the best of nine.

    Parameters
    ----------
    study : ThesisStudy
        The study.
    grid : GridSearch
        From :func:`best_of_grid` on the same rows.
    rows : ndarray or None
        Combinations, SI [as the names say]; default all.
    xtol : float
        Bracket width to stop at [rad/s].
    setup : _Setup or None
        Shared by calls; made from ``study`` when ``None``.

    Returns
    -------
    Optimum
        The best frequency of each combination and its peak jerk.
    """
    setup = setup or _setup(study)
    rows = study.combinations if rows is None else np.atleast_2d(rows)
    f = grid.frequencies
    j = grid.best_index
    lo = f[np.maximum(j - 1, 0)].astype(float)
    hi = f[np.minimum(j + 1, f.size - 1)].astype(float)
    best_x = grid.best_frequency.copy()
    best_f = np.where(np.isnan(grid.best_jerk), np.inf, grid.best_jerk)

    def objective(x):
        v = peak_jerk(study, rows, x, setup)
        return np.where(np.isnan(v), np.inf, v)

    def keep(x, v):
        better = v < best_f
        best_x[better], best_f[better] = x[better], v[better]

    c = hi - GOLDEN * (hi - lo)
    d = lo + GOLDEN * (hi - lo)
    both = peak_jerk(study, np.concatenate([rows, rows]), np.concatenate([c, d]), setup)
    both = np.where(np.isnan(both), np.inf, both)
    fc, fd = both[: rows.shape[0]], both[rows.shape[0]:]
    keep(c, fc)
    keep(d, fd)
    evaluations = 2
    while np.max(hi - lo) > xtol:
        left = fc < fd  # the minimum is in [lo, d]
        hi = np.where(left, d, hi)
        lo = np.where(left, lo, c)
        new_x = np.where(left, hi - GOLDEN * (hi - lo), lo + GOLDEN * (hi - lo))
        new_f = objective(new_x)
        evaluations += 1
        keep(new_x, new_f)
        c, d, fc, fd = (np.where(left, new_x, d), np.where(left, c, new_x),
                        np.where(left, new_f, fd), np.where(left, fc, new_f))
    return Optimum(best_x, np.where(np.isfinite(best_f), best_f, np.nan), np.stack([lo, hi], axis=1), evaluations)


def continuous_optimum(study: ThesisStudy, rows: np.ndarray | None = None, xtol: float = 1.0
                       ) -> tuple[GridSearch, Optimum]:
    """Best of the grid, then :func:`refine`: the continuous optimum of each combination.

    Parameters
    ----------
    study : ThesisStudy
        The study.
    rows : ndarray or None
        Combinations, SI [as the names say]; default all.
    xtol : float
        Bracket width of the golden-section search [rad/s].

    Returns
    -------
    grid : GridSearch
        The best of the grid.
    optimum : Optimum
        The refined optimum.
    """
    setup = _setup(study)
    grid = best_of_grid(study, rows, setup)
    return grid, refine(study, grid, rows, xtol, setup)


def run_thesis_study(study: ThesisStudy, continuous: bool = True, xtol: float = 1.0):
    """The whole design study: a ``pandas.DataFrame``, one row per combination.

    Columns: ``combination``; the sampled parameters (SI, study paths); ``area_ratio`` (A/Ac),
    ``wheel_frequency`` [rad/s]; ``max_jerk_at_<w>`` per grid frequency [m/s^3];
    ``best_of_grid`` [rad/s] and ``best_of_grid_jerk``; with ``continuous``, ``optimum`` and
    ``optimum_jerk``; ``eq_2_14`` (eq. 2.14 with its 20 rad/s floor) and ``eq_2_14_jerk``;
    ``eq_2_14_penalty`` = eq_2_14_jerk / (optimum_jerk, or best_of_grid_jerk).

    Parameters
    ----------
    study : ThesisStudy
        The study.
    continuous : bool
        Also refine each best grid frequency (:func:`refine`).
    xtol : float
        Bracket width of the golden-section search [rad/s].

    Returns
    -------
    pandas.DataFrame
        The columns above.
    """
    import pandas as pd

    setup = _setup(study)
    rows = study.combinations
    grid = best_of_grid(study, rows, setup)
    data = {"combination": np.arange(study.n_combinations)}
    for j, name in enumerate(study.names):
        data[name] = rows[:, j]
    a, w = study.area_ratio(), study.wheel_frequency()
    data["area_ratio"], data["wheel_frequency"] = a, w
    for k, f in enumerate(grid.frequencies):
        data[f"max_jerk_at_{f:g}"] = grid.jerk[:, k]
    data["best_of_grid"], data["best_of_grid_jerk"] = grid.best_frequency, grid.best_jerk
    reference = grid.best_jerk
    if continuous:
        opt = refine(study, grid, rows, xtol, setup)
        data["optimum"], data["optimum_jerk"] = opt.frequency, opt.jerk
        reference = opt.jerk
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        eq = valve_natural_frequency(a, w)
    data["eq_2_14"] = eq
    data["eq_2_14_jerk"] = peak_jerk(study, rows, eq, setup)
    data["eq_2_14_penalty"] = data["eq_2_14_jerk"] / reference
    return pd.DataFrame(data)
