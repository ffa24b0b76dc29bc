"""Sobol sensitivity indices, first-order and total with bootstrap confidence intervals [-], of a
model over independent uniform inputs, by ``scipy.stats.sobol_indices``.

The design study behind eq. 2.14 (Chapter II) takes them of the optimum valve natural frequency
[rad/s] and of eq. 2.14's jerk penalty over its eight parameters
(:func:`smoothride.thesis.analysis.sensitivity`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from smoothride.errors import ParameterError

# --------------------------------------------------------------------------- Sobol indices


@dataclass(frozen=True)
class SobolIndices:
    """First-order and total Sobol indices of one model output, with bootstrap confidence intervals.

    Attributes
    ----------
    names : tuple of str
        The inputs.
    first, total : ndarray
        S_i and S_Ti per input [-].
    first_ci, total_ci : ndarray
        (n_inputs, 2) low and high of the BCa bootstrap intervals [-].
    n_base : int
        Base sample size N (the model was run on N (d + 2) rows).
    confidence_level : float
        Of the intervals [-].
    """

    names: tuple[str, ...]
    first: np.ndarray
    total: np.ndarray
    first_ci: np.ndarray
    total_ci: np.ndarray
    n_base: int
    confidence_level: float = 0.95

    def table(self) -> list[list]:
        """The indices as table rows.

        Returns
        -------
        list of list
            Per input: name, first-order index, its interval, total index, its interval (text).
        """
        return [[n, f"{s:.3f}", f"[{lo:.3f}, {hi:.3f}]", f"{t:.3f}", f"[{tlo:.3f}, {thi:.3f}]"]
                for n, s, (lo, hi), t, (tlo, thi) in zip(self.names, self.first, self.first_ci, self.total,
                                                          self.total_ci)]


def sobol_indices(model: Callable[[np.ndarray], np.ndarray], bounds, n: int = 1024,
                  names: Sequence[str] | None = None, seed: int = 0, n_bootstrap: int = 999,
                  confidence_level: float = 0.95) -> SobolIndices | tuple[SobolIndices, ...]:
    """Sobol indices of ``model`` over independent uniform inputs, by ``scipy.stats.sobol_indices``.

    Parameters
    ----------
    model : callable
        ``model(rows)``: inputs (m, d), in the units of ``bounds``, to outputs (m,), or (m, s)
        for s outputs of the same runs.  Called three times (on A, on B, then on the d matrices
        A_B^(i) together, N d rows): each call is one batch for the simulator.
    bounds : array_like
        (d, 2) low and high of each input, in the model's units [SI for the thesis study].
    n : int
        Base sample size N, a power of 2: the model runs N (d + 2) rows in all.
    names : sequence of str, optional
        The inputs' names (default ``x1``, ``x2``, ...).
    seed : int
        Seeds the scrambled Sobol sample and the bootstrap resampling.
    n_bootstrap : int
        Bootstrap resamples behind the intervals.
    confidence_level : float
        Of the intervals [-].

    Returns
    -------
    SobolIndices or tuple of SobolIndices
        One record for outputs (m,); one per output column for outputs (m, s).

    Raises
    ------
    ParameterError
        ``bounds`` not (d, 2) with low < high, ``names`` not d long, ``n`` not a power of 2,
        or a non-finite model output (every run is needed: the estimators have no gaps).

    Notes
    -----
    ``method="saltelli_2010"``: A and B are the two halves of a scrambled Sobol sequence in 2d
    dimensions, mapped onto ``bounds``; A_B^(i) is A with column i taken from B.  With the
    outputs centred on their mean over A and B and V their variance there,

        S_i  = mean(f_B (f_ABi - f_A)) / V             (Saltelli et al. 2010, Table 2 (b))
        S_Ti = mean((f_A - f_ABi)^2) / (2 V)           (Jansen 1999; Table 2 (f))

    The intervals are scipy's BCa bootstrap over the N base rows
    (``SobolResult.bootstrap``).  That method takes no seed and draws from numpy's global
    ``RandomState``, so it is seeded with ``seed`` for the call and the global state restored
    after (not thread-safe).  An input with no effect at all makes the bootstrap degenerate:
    scipy warns and that interval is NaN.

    References
    ----------
    A. Saltelli et al., "Variance based sensitivity analysis of model output. Design and
    estimator for the total sensitivity index", Comput. Phys. Commun. 181 (2010) 259-270.
    """
    from scipy.stats import sobol_indices as scipy_sobol_indices
    from scipy.stats import uniform

    bounds = np.asarray(bounds, dtype=float)
    if bounds.ndim != 2 or bounds.shape[1] != 2 or not np.all(bounds[:, 0] < bounds[:, 1]):
        raise ParameterError(f"Sobol bounds must be (d, 2) rows of low < high, got {bounds.tolist()}")
    d = bounds.shape[0]
    names = tuple(names) if names is not None else tuple(f"x{i + 1}" for i in range(d))
    if len(names) != d:
        raise ParameterError(f"{len(names)} names for {d} Sobol inputs")
    if n < 2 or n & (n - 1):
        near = 1 << max(1, round(math.log2(max(n, 1))))
        raise ParameterError(f"Sobol base sample n = {n}: must be a power of 2 (e.g. {near})")
    shape: dict[str, int] = {}

    def func(x):  # scipy passes the inputs as columns (d, m) and wants outputs (s, m)
        y = np.asarray(model(x.T), dtype=float)
        shape["ndim"], shape["s"] = y.ndim, (1 if y.ndim == 1 else y.shape[1])
        bad = ~np.isfinite(y)
        if bad.any():
            row = int(np.argwhere(bad)[0][0])
            raise ParameterError(f"Sobol indices: the model gave {int(bad.sum())} non-finite outputs on "
                                 f"{x.shape[1]} rows (the first at inputs {x[:, row].tolist()}); every "
                                 "run is needed: narrow the bounds or make the model finite there")
        return y.T

    lo, hi = bounds[:, 0], bounds[:, 1]
    result = scipy_sobol_indices(func=func, n=n, dists=[uniform(a, b - a) for a, b in zip(lo, hi)],
                                 method="saltelli_2010", random_state=seed)
    # SobolResult.bootstrap draws from NumPy's global generator: seed it for the call, then restore it
    state = np.random.get_state()  # noqa: NPY002
    np.random.seed(seed)  # noqa: NPY002
    try:
        boot = result.bootstrap(confidence_level=confidence_level, n_resamples=n_bootstrap)
    finally:
        np.random.set_state(state)  # noqa: NPY002

    s = shape["s"]

    def per_output(v):  # scipy squeezes a single output (and d = 1)
        return np.reshape(v, (s, d))

    first, total = per_output(result.first_order), per_output(result.total_order)
    first_ci = np.stack([per_output(boot.first_order.confidence_interval.low),
                         per_output(boot.first_order.confidence_interval.high)], axis=-1)
    total_ci = np.stack([per_output(boot.total_order.confidence_interval.low),
                         per_output(boot.total_order.confidence_interval.high)], axis=-1)
    records = tuple(SobolIndices(names, first[j], total[j], first_ci[j], total_ci[j], n, confidence_level)
                    for j in range(s))
    return records[0] if shape["ndim"] == 1 else records
