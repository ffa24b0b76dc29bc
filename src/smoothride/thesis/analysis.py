"""The analysis of the design study behind eq. 2.14 (Chapter II, "Natural Frequency of Valve"):
the refits of the law, their errors, the jerk penalty of designing with a law, the Sobol indices
and the files that ``smoothride thesis-study`` writes.

"These best values ... were related to the parameters of the system by various polynomials"
(Speckhart 1966).  :func:`fit_laws` compares eq. 2.14 as printed with refits of its terms and of
better ones (:data:`CANDIDATES`) by k-fold cross-validation (:mod:`smoothride.studies.regression`);
a law's jerk penalty is the peak jerk [m/s^3] at its omega_n over that at the optimum [-];
:func:`analyse` recommends the refit of lowest CV error as a
:class:`smoothride.design.laws.FittedCoefficients`; :func:`run_and_write` runs the study
(:mod:`smoothride.thesis.study`), analyses it and writes ``results.parquet``,
``report.json`` and ``fitted_law.json``.
"""

from __future__ import annotations

import json
import math
import time
import warnings
from pathlib import Path
from typing import cast

import numpy as np

from smoothride.design.equations import EQ_2_14_COEFFICIENTS, MIN_VALVE_FREQUENCY, valve_natural_frequency
from smoothride.design.laws import EQ_2_14_TERMS, FittedCoefficients, TermSet, evaluate, save_coefficients
from smoothride.errors import ParameterError
from smoothride.studies.regression import (
    cross_validate,
    fit_errors,
    fixed_terms,
    forward_selection,
    least_squares,
    log_polynomial,
    selecting,
)
from smoothride.studies.sobol import SobolIndices, sobol_indices
from smoothride.thesis.study import (
    SYMBOLS,
    ThesisStudy,
    continuous_optimum,
    load_thesis_study,
    peak_jerk,
    run_thesis_study,
)

#: scale factors on the fitted law whose jerk penalty :func:`analyse` also reports
DESIGN_FACTORS = (0.95, 0.9, 0.85)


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
    "eq. 2.14 terms, refit": EQ_2_14_TERMS,
    "log-log degree 2 (relative)": log_polynomial(2),
    "log-log degree 3 (relative)": log_polynomial(3),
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
        As above; errors as :func:`smoothride.studies.regression.fit_errors` gives them.
    """
    ok = np.isfinite(frame[target].to_numpy())
    a = frame["area_ratio"].to_numpy()[ok]
    w = frame["wheel_frequency"].to_numpy()[ok]
    y = frame[target].to_numpy()[ok]
    out = {"eq. 2.14 as printed": {"terms": EQ_2_14_TERMS, "coefficients": np.array(EQ_2_14_COEFFICIENTS),
                                   "fit": fit_errors(frame["eq_2_14"].to_numpy()[ok], y)}}
    for name, fixed in CANDIDATES.items():
        relative = "relative" in name
        if fixed is None:
            terms = forward_selection(a, w, y, k=k_inner, log_output=relative, name=name)
            fitter = selecting(k=k_inner, log_output=relative)
        else:
            terms = fixed
            fitter = fixed_terms(terms)
        coef = least_squares(terms, a, w, y)
        pred, _ = cross_validate(fitter, a, w, y, k=k, seed=seed)
        pred = np.maximum(pred, MIN_VALVE_FREQUENCY)  # as the law is used: floored
        cv = fit_errors(pred, y)
        full = np.full(ok.shape, np.nan)
        full[ok] = pred
        out[name] = {"terms": terms, "coefficients": coef,
                     "fit": fit_errors(np.maximum(evaluate(terms, coef, a, w), MIN_VALVE_FREQUENCY), y),
                     "cv": cv, "cv_prediction": full}
    return out


def sensitivity(study: ThesisStudy, n_base: int = 128, xtol: float = 1.0, seed: int = 0,
                n_bootstrap: int = 999) -> tuple[SobolIndices, SobolIndices]:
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
        the same runs, by :func:`smoothride.studies.sobol.sobol_indices`.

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
    return cast(tuple[SobolIndices, SobolIndices],
                sobol_indices(outputs, study.bounds, n_base, names, seed, n_bootstrap))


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
    if isinstance(obj, TermSet):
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
              "eq_2_14_below_floor": int(np.sum(valve_frequency_raw(frame) < MIN_VALVE_FREQUENCY)),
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
        jerk[good] = peak_jerk(study, study.combinations[good], np.maximum(cv_w[good], MIN_VALVE_FREQUENCY))
        penalties[f"{best_name} (out-of-fold)"] = jerk / frame["optimum_jerk"].to_numpy()
        for factor in DESIGN_FACTORS:  # the penalty is asymmetric: too fast costs far more than too slow
            jerk = np.full(len(frame), np.nan)
            jerk[good] = peak_jerk(study, study.combinations[good],
                                   np.maximum(factor * cv_w[good], MIN_VALVE_FREQUENCY))
            penalties[f"{factor:g} x {best_name} (out-of-fold)"] = jerk / frame["optimum_jerk"].to_numpy()
    report["jerk_penalty"] = {n: penalty_statistics(p) for n, p in penalties.items()}
    a, w = frame["area_ratio"].to_numpy(), frame["wheel_frequency"].to_numpy()
    coefficients = FittedCoefficients(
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
        raise ParameterError(f"sobol_base = {sobol_base}: the base sample must be 0 or a power of 2 (e.g. 1024)",
                             parameter="sobol_base")
    return sobol_base


def run_and_write(n_combinations: int | None = None, xtol: float = 1.0, sobol_base: int = 0, out: Path | None = None,
                  progress=None) -> tuple[dict, FittedCoefficients]:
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
        save_coefficients(coefficients, out / "fitted_law.json")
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
