"""Fitting the best valve natural frequency [rad/s] by least squares as CURVEFIT did (Appendix F),
with k-fold cross-validation and forward selection of the terms.

Eq. 2.14 (Chapter II) is a polynomial in sqrt(A/Ac), A/Ac and omega_2 = sqrt(Kt/m2) whose
coefficients Speckhart found "by the method of least squares" with the ALGOL procedure
CURVEFIT of Appendix F.  CURVEFIT forms the normal equations X^T X a = X^T y (unweighted: it
minimises the sum of squared deviations in rad/s) and solves them by Gaussian elimination.
:func:`least_squares` minimises the same sum with an orthogonal factorisation of the
column-scaled design matrix, which gives the same coefficients without squaring the condition
number.

Note on the term count: Appendix F's listing is CURVEFIT with ``KK = 12`` terms for a seven
variable example; eq. 2.14 as printed has 14 terms (see
:data:`smoothride.design.laws.EQ_2_14_TERMS`).

The terms are a :class:`smoothride.design.laws.TermSet`; the law fitted is saved as a
:class:`smoothride.design.laws.FittedCoefficients`.  With ``log_output`` the fit is to
ln(omega_n), i.e. it minimises relative rather than absolute errors.

Pure numpy; nothing here simulates.  :mod:`smoothride.thesis.study` produces the data.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from smoothride.design.laws import TermSet, evaluate
from smoothride.errors import ParameterError

# --------------------------------------------------------------------------- term sets

#: Candidate terms for forward selection: (A/Ac)^p omega_2^q, p in {0, 1/2, 1, 3/2, 2}, q in 0..4
POWER_CANDIDATES = tuple((p, q) for q in range(5) for p in (0, 0.5, 1, 1.5, 2))


def log_polynomial(degree: int, log_output: bool = True) -> TermSet:
    """All terms ln(r)^i ln(w)^j with i + j <= ``degree`` (fitted to ln omega_n by default).

    Parameters
    ----------
    degree : int
        The largest i + j.
    log_output : bool
        Fit ln omega_n (relative errors) instead of omega_n.

    Returns
    -------
    TermSet
        The terms, in logarithms of the inputs.
    """
    powers = tuple((i, d - i) for d in range(degree + 1) for i in range(d, -1, -1))
    return TermSet(f"log-log degree {degree}" + (" (relative)" if log_output else ""), powers, True, log_output)


# --------------------------------------------------------------------------- least squares


def least_squares(terms: TermSet, area_ratio, wheel_frequency, target) -> np.ndarray:
    """Coefficients of ``terms`` minimising the sum of squared deviations from ``target``.

    Parameters
    ----------
    terms : TermSet
        The law's terms.
    area_ratio, wheel_frequency : array_like
        A/Ac [-] and omega_2 [rad/s] of the data points.
    target : array_like
        The best valve natural frequency [rad/s] at those points.

    Returns
    -------
    ndarray
        One coefficient per term, in the unit that makes its term [rad/s] (of ln omega_n with
        ``log_output``: [-]).

    Notes
    -----
    Minimises sum (X a - y)^2 with y = target (or ln target with ``log_output``), as CURVEFIT
    did, via ``numpy.linalg.lstsq`` on X with unit-norm columns (terms such as omega_2^4 are
    1e8 times others: without scaling, and even more through the normal equations, the
    solution loses most of its digits).
    """
    x = terms.design_matrix(area_ratio, wheel_frequency)
    y = _target(terms, target)
    if x.shape[0] < x.shape[1]:
        raise ParameterError(f"{terms.name}: {x.shape[0]} data points cannot fix {x.shape[1]} coefficients")
    scale = np.linalg.norm(x, axis=0)
    scale[scale == 0] = 1.0
    coef, *_ = np.linalg.lstsq(x / scale, y, rcond=None)
    return coef / scale


def _target(terms: TermSet, target) -> np.ndarray:
    y = np.asarray(target, dtype=float)
    if terms.log_output:
        if np.any(y <= 0):
            raise ParameterError(f"{terms.name}: a relative (log) fit needs positive targets")
        return np.log(y)
    return y


def fit_errors(predicted, observed) -> dict:
    """Errors of a law against the best frequencies found, over all points.

    Returns a dict: ``rms`` [rad/s]; with the relative error e = predicted/observed - 1 in %:
    ``mean_abs``, ``median_abs``, ``p90_abs``, ``max_abs``, ``within_5`` (share of points with
    |e| <= 5 %) and ``bias`` (mean e); ``curvefit_over_25`` (CURVEFIT's count of points with
    |e| > 25 %).

    Parameters
    ----------
    predicted : array_like
        The law's omega_n [rad/s].
    observed : array_like
        The best frequencies found [rad/s], as many.

    Returns
    -------
    dict
        ``n``; ``rms`` [rad/s]; ``mean_abs``, ``median_abs``, ``p90_abs``, ``max_abs``,
        ``within_5`` and ``bias`` [%]; ``curvefit_over_25``.
    """
    p = np.asarray(predicted, dtype=float)
    o = np.asarray(observed, dtype=float)
    e = (p / o - 1.0) * 100.0
    ae = np.abs(e)
    return {"n": int(o.size), "rms": float(np.sqrt(np.mean((p - o) ** 2))), "mean_abs": float(ae.mean()),
            "median_abs": float(np.median(ae)), "p90_abs": float(np.percentile(ae, 90)), "max_abs": float(ae.max()),
            "within_5": float(np.mean(ae <= 5.0) * 100.0), "bias": float(e.mean()),
            "curvefit_over_25": int(np.sum(ae > 25.0))}


# --------------------------------------------------------------------------- cross-validation


def kfold_indices(n: int, k: int = 10, seed: int = 0) -> list[np.ndarray]:
    """A random partition of range(n) into ``k`` folds of (nearly) equal size.

    Parameters
    ----------
    n : int
        Number of points.
    k : int
        Number of folds, 2 to ``n``.
    seed : int
        Seed of the permutation.

    Returns
    -------
    list of ndarray of int
        The sorted indices of each fold.
    """
    if not 2 <= k <= n:
        raise ParameterError(f"k = {k} folds needs 2 <= k <= n = {n}")
    perm = np.random.default_rng(seed).permutation(n)
    return [np.sort(f) for f in np.array_split(perm, k)]


Fitter = Callable[[np.ndarray, np.ndarray, np.ndarray], Callable[[np.ndarray, np.ndarray], np.ndarray]]


def fixed_terms(terms: TermSet) -> Fitter:
    """A fitter: least squares of ``terms``; returns the fitted polynomial as a function.

    Parameters
    ----------
    terms : TermSet
        The law's terms.

    Returns
    -------
    Fitter
        ``fit(a, w, y)`` -> ``law(a, w)`` [rad/s].
    """

    def fit(a, w, y):
        coef = least_squares(terms, a, w, y)
        return lambda a2, w2: evaluate(terms, coef, a2, w2)

    return fit


def cross_validate(fitter: Fitter, area_ratio, wheel_frequency, target, k: int = 10, seed: int = 0):
    """Out-of-fold predictions by k-fold cross-validation, and their :func:`fit_errors`.

    Every point is predicted by the law ``fitter`` built from the other k - 1 folds only (a
    fitter that selects terms selects them inside the training folds: nested, not optimistic).

    Parameters
    ----------
    fitter : Fitter
        ``fit(a, w, y)`` -> ``law(a, w)``, e.g. :func:`fixed_terms` or :func:`selecting`.
    area_ratio, wheel_frequency : array_like
        A/Ac [-] and omega_2 [rad/s] of the data points.
    target : array_like
        The best valve natural frequency [rad/s] at those points.
    k : int
        Number of folds.
    seed : int
        Seed of the folds.

    Returns
    -------
    predicted : ndarray
        The out-of-fold omega_n of every point [rad/s].
    errors : dict
        Their :func:`fit_errors`.
    """
    a = np.asarray(area_ratio, dtype=float)
    w = np.asarray(wheel_frequency, dtype=float)
    y = np.asarray(target, dtype=float)
    pred = np.full(y.shape, np.nan)
    for fold in kfold_indices(y.size, k, seed):
        train = np.ones(y.size, dtype=bool)
        train[fold] = False
        law = fitter(a[train], w[train], y[train])
        pred[fold] = law(a[fold], w[fold])
    return pred, fit_errors(pred, y)


def forward_selection(area_ratio, wheel_frequency, target, candidates=POWER_CANDIDATES, max_terms: int = 14,
                      k: int = 5, seed: int = 0, min_gain: float = 0.005, log_output: bool = False,
                      name: str = "forward-selected") -> TermSet:
    """Greedy term selection: add the candidate that most lowers the k-fold CV RMS error.

    Starts from the constant; stops at ``max_terms`` or when the best addition lowers the CV
    RMS by less than ``min_gain`` (relative).  Like the thesis's trial of "various polynomials,
    some up to 28 terms", but choosing by held-out error instead of fit error.

    Parameters
    ----------
    area_ratio, wheel_frequency : array_like
        A/Ac [-] and omega_2 [rad/s] of the data points.
    target : array_like
        The best valve natural frequency [rad/s] at those points.
    candidates : sequence of (float, float)
        The powers (p, q) to choose from, exponents [-].
    max_terms : int
        The most terms chosen.
    k : int
        Folds of the cross-validation.
    seed : int
        Seed of the folds.
    min_gain : float
        Least relative fall of the CV RMS error for a term to be added [-].
    log_output : bool
        Fit ln omega_n.
    name : str
        The term set's label.

    Returns
    -------
    TermSet
        The terms chosen.
    """
    a = np.asarray(area_ratio, dtype=float)
    w = np.asarray(wheel_frequency, dtype=float)
    y = np.asarray(target, dtype=float)
    folds = kfold_indices(y.size, k, seed)
    chosen = [(0.0, 0.0)] if (0.0, 0.0) in [(float(p), float(q)) for p, q in candidates] else []
    pool = [(float(p), float(q)) for p, q in candidates if (float(p), float(q)) not in chosen]

    def cv_rms(powers):
        ts = TermSet(name, tuple(powers), log_output=log_output)
        x = ts.design_matrix(a, w)
        yt = _target(ts, y)
        err = np.empty(y.size)
        for fold in folds:
            train = np.ones(y.size, dtype=bool)
            train[fold] = False
            xs = x[train]
            scale = np.linalg.norm(xs, axis=0)
            scale[scale == 0] = 1.0
            coef = np.linalg.lstsq(xs / scale, yt[train], rcond=None)[0] / scale
            v = x[fold] @ coef
            err[fold] = (np.exp(v) if log_output else v) - y[fold]
        return float(np.sqrt(np.mean(err**2)))

    best = cv_rms(chosen) if chosen else math.inf
    while pool and len(chosen) < max_terms:
        scores = [cv_rms(chosen + [c]) for c in pool]
        i = int(np.argmin(scores))
        if not scores[i] < best * (1.0 - min_gain):
            break
        best = scores[i]
        chosen.append(pool.pop(i))
    return TermSet(name, tuple(chosen), log_output=log_output)


def selecting(candidates=POWER_CANDIDATES, **options) -> Fitter:
    """A fitter that runs :func:`forward_selection` on its data, then least squares.

    Parameters
    ----------
    candidates : sequence of (float, float)
        The powers (p, q) to choose from, exponents [-].
    **options
        Passed to :func:`forward_selection`.

    Returns
    -------
    Fitter
        ``fit(a, w, y)`` -> ``law(a, w)`` [rad/s].
    """

    def fit(a, w, y):
        terms = forward_selection(a, w, y, candidates, **options)
        return fixed_terms(terms)(a, w, y)

    return fit
