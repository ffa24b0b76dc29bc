"""A study's case table, made a chunk at a time: every sample of its [sample] table crossed with
every point of its [vary] grid (the grid innermost: case = i_sample * n_grid + j_grid).

Implements no thesis equation.  A Sobol study's rows are drawn for each chunk alone
(:meth:`scipy.stats.qmc.Sobol.fast_forward` to the chunk's first sample), so its memory does not
grow with the number of cases.  A Latin hypercube needs each dimension's permutation of all
samples' strata, which is kept (4 bytes per sampled parameter and sample, up to 2**31 samples); the uniform offsets
within the strata are drawn again for each chunk alone.  Either way a chunk's rows are those of
the whole table, to the bit (tested against scipy's own draw).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np


def _sobol(dimension: int, seed: int):
    """scipy's scrambled Sobol engine, seeded."""
    from scipy.stats import qmc  # scipy.stats takes a while to import: only when a study samples

    return qmc.Sobol(dimension, seed=seed)


def _draw(engine, n: int) -> np.ndarray:
    """``engine.random(n)`` without Sobol's balance warning for an ``n`` not a power of 2."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        return engine.random(n)


def _generator(seed: int, skipped: int) -> np.random.Generator:
    """``numpy.random.default_rng(seed)`` (scipy's engine's generator) after ``skipped`` doubles:
    each double is one 64-bit draw of its PCG64."""
    bits = np.random.PCG64(int(seed))
    bits.advance(int(skipped))  # numpy integers are refused
    return np.random.Generator(bits)


def lhs_strata(dimension: int, n: int, seed: int) -> np.ndarray:
    """The strata of the scrambled Latin hypercube ``qmc.LatinHypercube(dimension, seed=seed).random(n)``.

    scipy draws that hypercube as (perm - u) / n: first u, n x ``dimension`` uniforms from
    ``numpy.random.default_rng(seed)``, then one shuffle of 1..n per dimension.  The same
    generator, advanced past the uniforms, gives the same shuffles here, in 4-byte integers, so
    that the whole draw need not be held (:func:`lhs_rows` draws a chunk's uniforms again).

    Parameters
    ----------
    dimension : int
        Sampled parameters d [-].
    n : int
        Samples [-].
    seed : int
        The engine's seed [-].

    Returns
    -------
    strata : ndarray of int32 (int64 from 2**31 samples)
        Each dimension's stratum (1..n) of each sample [-], shape (dimension, n).
    """
    rng = _generator(seed, n * dimension)  # past the uniforms
    dtype = np.int32 if n < 2**31 else np.int64
    strata = np.empty((dimension, n), dtype=dtype)
    for i in range(dimension):
        strata[i] = np.arange(1, n + 1, dtype=dtype)
        rng.shuffle(strata[i])
    return strata


def lhs_rows(strata: np.ndarray, seed: int, lo: int, hi: int) -> np.ndarray:
    """Samples ``lo`` to ``hi`` (excluded) of the Latin hypercube of :func:`lhs_strata`, in the unit cube.

    Parameters
    ----------
    strata : ndarray of int32 or int64
        :func:`lhs_strata`'s strata, shape (dimension, n) [-].
    seed : int
        Its seed [-].
    lo, hi : int
        The first sample and the one after the last [-].

    Returns
    -------
    unit : ndarray
        The samples [-], shape (hi - lo, dimension), equal to the rows of scipy's draw.
    """
    dimension, n = strata.shape
    rng = _generator(seed, lo * dimension)
    return (strata[:, lo:hi].T - rng.uniform(size=(hi - lo, dimension))) / n


@dataclass(frozen=True)
class CaseTable:
    """The cases of a study: ``n_samples`` quasi-random samples crossed with ``grid``.

    Parameters
    ----------
    grid : ndarray
        The [vary] grid's points, shape (n_grid, n_grid_parameters), SI; one point of no
        parameter, shape (1, 0), without a [vary] table.
    n_samples : int
        Samples of the [sample] table; 1 without one.
    method : str or None
        "sobol" or "lhs"; None without a [sample] table.
    bounds : ndarray or None
        Each sampled parameter's [low, high], shape (n_sampled, 2), SI.
    seed : int
        The engine's seed.
    strata : ndarray or None
        A Latin hypercube's strata (:func:`lhs_strata`) [-], shape (n_sampled, n_samples).
    """

    grid: np.ndarray
    n_samples: int = 1
    method: str | None = None
    bounds: np.ndarray | None = None
    seed: int = 0
    strata: np.ndarray | None = None

    @classmethod
    def make(cls, grid: np.ndarray, method: str | None = None, n_samples: int = 1, bounds: np.ndarray | None = None,
             seed: int = 0) -> CaseTable:
        """The table of ``n_samples`` samples by ``method`` within ``bounds``, crossed with ``grid``.

        Parameters
        ----------
        grid : ndarray
            The grid's points, shape (n_grid, n_grid_parameters) [SI].
        method : str or None
            "sobol", "lhs" or None (no samples).
        n_samples : int
            Samples (1 without a method).
        bounds : ndarray or None
            [low, high] of each sampled parameter, shape (n_sampled, 2) [SI].
        seed : int
            The engine's seed.

        Returns
        -------
        CaseTable
            The table (a Latin hypercube's strata drawn here, every sample's values a chunk at a time).
        """
        strata = None
        if method == "lhs":
            assert bounds is not None
            strata = lhs_strata(bounds.shape[0], n_samples, seed)
        return cls(grid=grid, n_samples=n_samples if method else 1, method=method, bounds=bounds, seed=seed,
                   strata=strata)

    @property
    def n_cases(self) -> int:
        """The number of cases: samples x grid points."""
        return self.n_samples * self.grid.shape[0]

    def _samples(self, lo: int, hi: int) -> np.ndarray:
        """Samples ``lo`` to ``hi`` (excluded), scaled to the bounds [SI]."""
        if self.method is None or self.bounds is None:
            return np.zeros((hi - lo, 0))
        if self.strata is not None:
            unit = lhs_rows(self.strata, self.seed, lo, hi)
        else:
            engine = _sobol(self.bounds.shape[0], self.seed)
            if lo > 0:  # scipy's fast_forward(0) fails
                engine.fast_forward(lo)
            unit = _draw(engine, hi - lo)
        from scipy.stats import qmc

        return qmc.scale(unit, self.bounds[:, 0], self.bounds[:, 1])

    def rows(self, lo: int, hi: int) -> np.ndarray:
        """Cases ``lo`` to ``hi`` (excluded): the sampled parameters, then the grid's.

        Parameters
        ----------
        lo, hi : int
            The first case and the one after the last, 0 <= lo <= hi <= :attr:`n_cases`.

        Returns
        -------
        rows : ndarray
            Shape (hi - lo, n_sampled + n_grid_parameters) [SI unit of each parameter].
        """
        g = self.grid.shape[0]
        first, last = lo // g, -(-hi // g)
        samples = self._samples(first, last)
        block = np.hstack([np.repeat(samples, g, axis=0), np.tile(self.grid, (last - first, 1))])
        return block[lo - first * g : hi - first * g]
