"""The design study behind eq. 2.14, by full simulation (Chapter II, "Natural Frequency of Valve").

"A total of 669 different combinations of parameters were investigated.  For each combination,
nine values of natural frequencies were considered and a best value was chosen for each
combination.  These best values ... were related to the parameters of the system by various
polynomials" (Speckhart 1966).

The study file ``data/thesis_design_study.toml`` (shipped with the package) samples the eight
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

``python -m smoothride.studies.thesis_study --out DIR`` runs the study, the fits
(:mod:`smoothride.studies.fit`), the jerk penalty of eq. 2.14 and the Sobol indices, and writes
``results.parquet``, ``report.json`` and ``fitted_law.json``.
"""

from __future__ import annotations

import argparse
import json
import math
import time
import tomllib
import warnings
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import cast

import numpy as np

from smoothride.design.equations import valve_natural_frequency
from smoothride.errors import ConfigError, ParameterError
from smoothride.studies import fit
from smoothride.studies.cases import base_car, road
from smoothride.studies.spec import PARAMETERS, parse_study
from smoothride.units import INCH, POUND_FORCE, quantity
from smoothride.vehicles import QuarterCar

#: the study file shipped with the package, under ``smoothride/studies/data``
STUDY_FILE = "thesis_design_study.toml"
FREQUENCY = "valve.natural_frequency"
GOLDEN = (math.sqrt(5.0) - 1.0) / 2.0  # 0.618...
#: scale factors on the fitted law whose jerk penalty :func:`analyse` also reports
DESIGN_FACTORS = (0.95, 0.9, 0.85)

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
    return (resources.files("smoothride.studies") / "data" / STUDY_FILE).read_text(encoding="utf-8")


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
    from smoothride.studies.columns import run_columns, sizing_options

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


# --------------------------------------------------------------------------- analysis


def penalty_statistics(ratio) -> dict:
    """Distribution of a jerk penalty (peak jerk at a law's omega_n / at the optimum).

    Parameters
    ----------
    ratio : array_like
        Peak jerk at a law's omega_n over that at the optimum [-]; non-finite values are dropped.

    Returns
    -------
    dict
        ``n``; ``mean``, ``p05`` ... ``p95``, ``max`` of the ratio [-]; ``share_over_1.05``,
        ``share_over_1.10``, ``share_over_1.50`` [%].
    """
    r = np.asarray(ratio, dtype=float)
    r = r[np.isfinite(r)]
    q = np.percentile(r, [5, 25, 50, 75, 90, 95])
    return {"n": int(r.size), "mean": float(r.mean()), "p05": float(q[0]), "p25": float(q[1]),
            "median": float(q[2]), "p75": float(q[3]), "p90": float(q[4]), "p95": float(q[5]),
            "max": float(r.max()), "share_over_1.05": float(np.mean(r > 1.05) * 100),
            "share_over_1.10": float(np.mean(r > 1.10) * 100), "share_over_1.50": float(np.mean(r > 1.50) * 100)}


#: The refits compared: name -> fixed term set, or None for forward selection (by CV inside
#: the training data); names with "relative" fit ln(omega_n)
CANDIDATES = {
    "eq. 2.14 terms, refit": fit.EQ_2_14_TERMS,
    "log-log degree 2 (relative)": fit.log_polynomial(2),
    "log-log degree 3 (relative)": fit.log_polynomial(3),
    "forward-selected powers": None,
    "forward-selected powers (relative)": None,
}


def fit_laws(frame, target: str, k: int = 10, seed: int = 0, k_inner: int = 5) -> dict:
    """Eq. 2.14 as printed and the :data:`CANDIDATES` refits against ``frame[target]``.

    Returns {law name: {"terms": TermSet, "coefficients": ndarray, "fit": in-sample errors,
    "cv": k-fold errors, "cv_prediction": out-of-fold omega_n}}.  Eq. 2.14 as printed has only
    "fit" (it was not fitted to these data).  For the forward-selected laws the CV repeats the
    selection inside every training fold (nested), so their CV error is not optimistic.

    Parameters
    ----------
    frame : pandas.DataFrame
        From :func:`run_thesis_study`.
    target : str
        The column fitted: ``"optimum"`` or ``"best_of_grid"``.
    k : int
        Folds of the cross-validation.
    seed : int
        Seed of the folds.
    k_inner : int
        Folds of the forward selection inside each training fold.

    Returns
    -------
    dict
        As above; errors as :func:`smoothride.studies.fit.fit_errors` gives them.
    """
    ok = np.isfinite(frame[target].to_numpy())
    a = frame["area_ratio"].to_numpy()[ok]
    w = frame["wheel_frequency"].to_numpy()[ok]
    y = frame[target].to_numpy()[ok]
    out = {"eq. 2.14 as printed": {"terms": fit.EQ_2_14_TERMS, "coefficients": np.array(fit.EQ_2_14_COEFFICIENTS),
                                   "fit": fit.fit_errors(frame["eq_2_14"].to_numpy()[ok], y)}}
    for name, fixed in CANDIDATES.items():
        relative = "relative" in name
        if fixed is None:
            terms = fit.forward_selection(a, w, y, k=k_inner, log_output=relative, name=name)
            fitter = fit.selecting(k=k_inner, log_output=relative)
        else:
            terms = fixed
            fitter = fit.fixed_terms(terms)
        coef = fit.least_squares(terms, a, w, y)
        pred, _ = fit.cross_validate(fitter, a, w, y, k=k, seed=seed)
        pred = np.maximum(pred, fit.MIN_VALVE_FREQUENCY)  # as the law is used: floored
        cv = fit.fit_errors(pred, y)
        full = np.full(ok.shape, np.nan)
        full[ok] = pred
        out[name] = {"terms": terms, "coefficients": coef,
                     "fit": fit.fit_errors(np.maximum(fit.evaluate(terms, coef, a, w), fit.MIN_VALVE_FREQUENCY), y),
                     "cv": cv, "cv_prediction": full}
    return out


def sensitivity(study: ThesisStudy, n_base: int = 128, xtol: float = 1.0, seed: int = 0,
                n_bootstrap: int = 999) -> tuple[fit.SobolIndices, fit.SobolIndices]:
    """Sobol indices of the continuous optimum omega_n and of ln(eq. 2.14's jerk penalty) over the
    eight parameters, uniform on the study's ranges, by full simulations.

    Parameters
    ----------
    study : ThesisStudy
        Gives the parameters and their ranges (``study.bounds``, SI).
    n_base : int
        Base sample size N, a power of 2: N x 10 optimisations (about 20 simulations each).
    xtol : float
        Golden-section bracket width of the optimum [rad/s].
    seed : int
        Seeds the Sobol sample and the bootstrap.
    n_bootstrap : int
        Bootstrap resamples behind the intervals.

    Returns
    -------
    tuple of SobolIndices
        (indices of the optimum omega_n [rad/s], indices of the log penalty: the penalty itself
        is heavy-tailed, up to 10x, and its variance is dominated by a few cases); both from
        the same runs, by :func:`smoothride.studies.fit.sobol_indices`.

    Raises
    ------
    ParameterError
        ``n_base`` not a power of 2, or a run that failed (a refused car or a failed
        simulation): the estimators need every run.
    """

    def outputs(x):
        _, opt = continuous_optimum(study, x, xtol)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            eq = valve_natural_frequency(study.area_ratio(x), study.wheel_frequency(x))
        return np.stack([opt.frequency, np.log(peak_jerk(study, x, eq) / opt.jerk)], axis=1)

    names = [SYMBOLS.get(n, (n,))[0] for n in study.names]
    # outputs() has two columns, so sobol_indices gives one SobolIndices per column
    return cast(tuple[fit.SobolIndices, fit.SobolIndices],
                fit.sobol_indices(outputs, study.bounds, n_base, names, seed, n_bootstrap))


def _json_ready(obj):
    if isinstance(obj, dict):
        return {str(k): _json_ready(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_json_ready(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _json_ready(obj.tolist())
    if isinstance(obj, (np.floating, float)):
        return None if not math.isfinite(float(obj)) else float(obj)
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, fit.TermSet):
        return obj.to_dict() | {"labels": obj.labels()}
    return obj


def analyse(study: ThesisStudy, frame, k: int = 10, seed: int = 0, sobol_base: int = 0, xtol: float = 1.0):
    """Fits, CV errors, jerk penalties and (with ``sobol_base`` > 0) Sobol indices.

    Returns (report dict, FittedCoefficients of the recommended law fitted to the continuous
    optimum on all combinations).

    Parameters
    ----------
    study : ThesisStudy
        The study.
    frame : pandas.DataFrame
        From :func:`run_thesis_study`.
    k : int
        Folds of the cross-validation.
    seed : int
        Seed of the folds and of the Sobol sample.
    sobol_base : int
        Base sample N of the Sobol indices, a power of 2; 0 skips them.
    xtol : float
        Bracket width of the golden-section search in the Sobol runs [rad/s].

    Returns
    -------
    report : dict
        Counts, fits, errors, penalties and the recommended law, ready for JSON.
    coefficients : FittedCoefficients
        The recommended law.
    """
    target = "optimum" if "optimum" in frame else "best_of_grid"
    report = {"combinations": len(frame), "frequencies": study.frequencies.tolist(),
              "failed_cases": int(np.isnan(frame[[c for c in frame if c.startswith("max_jerk_at_")]].to_numpy()).sum()),
              "eq_2_14_below_floor": int(np.sum(valve_frequency_raw(frame) < fit.MIN_VALVE_FREQUENCY)),
              "eq_2_14_above_grid": int(np.sum(frame["eq_2_14"] > study.frequencies.max())),
              "optimum_at_grid_edge": {
                  "low": int(np.sum(frame["best_of_grid"] == study.frequencies.min())),
                  "high": int(np.sum(frame["best_of_grid"] == study.frequencies.max()))}}
    fits = {t: fit_laws(frame, t, k, seed) for t in ("best_of_grid", target) if t in frame}
    report["fits"] = {t: {name: {kk: v for kk, v in law.items() if kk != "cv_prediction"} for name, law in laws.items()}
                      for t, laws in fits.items()}
    refits = {n: law for n, law in fits[target].items() if "cv" in law}
    best_name = min(refits, key=lambda n: refits[n]["cv"]["mean_abs"])
    best = refits[best_name]
    report["recommended"] = best_name
    penalties = {"eq. 2.14 as printed": frame["eq_2_14_penalty"].to_numpy()}
    if target == "optimum":
        penalties["best of nine"] = (frame["best_of_grid_jerk"] / frame["optimum_jerk"]).to_numpy()
        cv_w = best["cv_prediction"]
        good = np.isfinite(cv_w)
        jerk = np.full(len(frame), np.nan)
        jerk[good] = peak_jerk(study, study.combinations[good], np.maximum(cv_w[good], fit.MIN_VALVE_FREQUENCY))
        penalties[f"{best_name} (out-of-fold)"] = jerk / frame["optimum_jerk"].to_numpy()
        for factor in DESIGN_FACTORS:  # the penalty is asymmetric: too fast costs far more than too slow
            jerk = np.full(len(frame), np.nan)
            jerk[good] = peak_jerk(study, study.combinations[good],
                                   np.maximum(factor * cv_w[good], fit.MIN_VALVE_FREQUENCY))
            penalties[f"{factor:g} x {best_name} (out-of-fold)"] = jerk / frame["optimum_jerk"].to_numpy()
    report["jerk_penalty"] = {n: penalty_statistics(p) for n, p in penalties.items()}
    a, w = frame["area_ratio"].to_numpy(), frame["wheel_frequency"].to_numpy()
    coefficients = fit.FittedCoefficients(
        best["terms"], tuple(best["coefficients"]),
        valid={"area_ratio": [float(a.min()), float(a.max())], "wheel_frequency": [float(w.min()), float(w.max())]},
        info={"target": f"{target}: frequency of lowest peak jerk on the 1-in step (full simulation)",
              "study": study.raw.get("study", {}).get("name", ""), "combinations": len(frame),
              "fit": best["fit"], "cv": best["cv"]})
    if sobol_base:
        s_opt, s_pen = sensitivity(study, sobol_base, xtol, seed)
        report["sobol"] = {"base_sample": sobol_base, "confidence_level": s_opt.confidence_level,
                           "optimum_frequency": {"names": s_opt.names, "first": s_opt.first, "total": s_opt.total,
                                                 "first_ci": s_opt.first_ci, "total_ci": s_opt.total_ci,
                                                 "n_base": s_opt.n_base},
                           "log_eq_2_14_penalty": {"names": s_pen.names, "first": s_pen.first, "total": s_pen.total,
                                               "first_ci": s_pen.first_ci, "total_ci": s_pen.total_ci,
                                               "n_base": s_pen.n_base}}
    return _json_ready(report), coefficients


def valve_frequency_raw(frame) -> np.ndarray:
    """Eq. 2.14 without its floor at each combination [rad/s].

    Parameters
    ----------
    frame : pandas.DataFrame
        With ``area_ratio`` and ``wheel_frequency`` [rad/s] columns.

    Returns
    -------
    ndarray
        omega_n by eq. 2.14 [rad/s].
    """
    from smoothride.design.equations import valve_frequency_polynomial

    return valve_frequency_polynomial(frame["area_ratio"].to_numpy(), frame["wheel_frequency"].to_numpy())


#: the stages of :func:`run_and_write`, in order (for progress bars)
STAGES = ("simulating the grid of valve frequencies and refining the optimum", "fitting the laws", "writing the files")


def check_sobol_base(sobol_base: int) -> int:
    """``sobol_base`` if it is 0 or a power of 2 (the Sobol sample's base size), else a ParameterError.

    Parameters
    ----------
    sobol_base : int
        The base sample N.

    Returns
    -------
    int
        ``sobol_base``.
    """
    if sobol_base < 0 or sobol_base & (sobol_base - 1):
        raise ParameterError(f"--sobol = {sobol_base}: the base sample must be 0 or a power of 2 (e.g. 1024)")
    return sobol_base


def run_and_write(n_combinations: int | None = None, xtol: float = 1.0, sobol_base: int = 0, out: Path | None = None,
                  progress=None) -> tuple[dict, fit.FittedCoefficients]:
    """Run the design study, analyse it and (with ``out``) write results.parquet, report.json and fitted_law.json.

    Parameters
    ----------
    n_combinations : int or None
        Combinations to run (default: the study file's 669).
    xtol : float
        Bracket width of the golden-section search [rad/s].
    sobol_base : int
        Base sample of the Sobol indices, 0 or a power of 2.
    out : Path or None
        The folder for the files.
    progress : callable or None
        Called with each stage of :data:`STAGES` when it is done.

    Returns
    -------
    report : dict
        As :func:`analyse`, with ``seconds`` (study and analysis).
    coefficients : FittedCoefficients
        The recommended law.
    """
    check_sobol_base(sobol_base)
    study = load_thesis_study(n_combinations=n_combinations)
    t0 = time.perf_counter()
    frame = run_thesis_study(study, xtol=xtol)
    t_study = time.perf_counter() - t0
    if progress is not None:
        progress(STAGES[0])
    t0 = time.perf_counter()
    report, coefficients = analyse(study, frame, sobol_base=sobol_base, xtol=xtol)
    report["seconds"] = {"study": t_study, "analysis": time.perf_counter() - t0}
    if progress is not None:
        progress(STAGES[1])
    if out is not None:
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        frame.to_parquet(out / "results.parquet", index=False)
        (out / "report.json").write_text(json.dumps(report, indent=1, allow_nan=False))
        fit.save_coefficients(coefficients, out / "fitted_law.json")
    if progress is not None:
        progress(STAGES[2])
    return report, coefficients


def summary_lines(report: dict) -> list[str]:
    """A few lines on a study's report: its size, eq. 2.14's jerk penalty, the recommended law.

    Parameters
    ----------
    report : dict
        From :func:`run_and_write` (or :func:`analyse`).

    Returns
    -------
    list of str
        The lines.
    """
    lines = [f"{report['combinations']} combinations, {report['failed_cases']} failed runs, "
             f"{report['seconds']['study']:.0f} s of simulation"]
    for name, p in report["jerk_penalty"].items():
        lines.append(f"peak-jerk penalty of {name}: median {p['median']:.3f}, 95th percentile {p['p95']:.3f}, "
                     f"{p['share_over_1.05']:.0f} % of cases over 5 %")
    lines.append(f"recommended law: {report['recommended']}")
    return lines


def main(argv=None) -> None:
    """Run the design study from the command line (``python -m smoothride.studies.thesis_study``).

    Prints the report as JSON; with ``--out DIR`` also writes results.parquet, report.json and
    fitted_law.json there.

    Parameters
    ----------
    argv : list of str, optional
        The arguments; default ``sys.argv[1:]``.
    """
    ap = argparse.ArgumentParser(description="Run the thesis's design study (eq. 2.14) and refit it.")
    ap.add_argument("--n", type=int, default=None, help="combinations (default: the study file's 669)")
    ap.add_argument("--xtol", type=float, default=1.0, help="golden-section bracket width [rad/s]")
    ap.add_argument("--sobol", type=int, default=0, help="base sample for Sobol indices, a power of 2 (0: skip)")
    ap.add_argument("--out", type=Path, default=None, help="folder for results.parquet, report.json, fitted_law.json")
    args = ap.parse_args(argv)
    if args.sobol < 0 or args.sobol & (args.sobol - 1):
        ap.error(f"--sobol {args.sobol}: the base sample must be 0 or a power of 2 (e.g. 1024)")
    report, _ = run_and_write(args.n, args.xtol, args.sobol, args.out)
    print(json.dumps(report, indent=1))


if __name__ == "__main__":
    main()
