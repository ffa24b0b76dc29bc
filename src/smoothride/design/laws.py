"""The valve-frequency laws omega_n = f(A/Ac, omega_2) [rad/s] of the design: eq. 2.14 as printed
and its refit to the thesis's design study (Chapter II, "Natural Frequency of Valve").

Eq. 2.14 is a polynomial in sqrt(A/Ac), A/Ac and omega_2 = sqrt(Kt/m2) [rad/s] whose 14
coefficients (:data:`smoothride.design.equations.EQ_2_14_COEFFICIENTS`) Speckhart found by least
squares.  Here a law is a :class:`TermSet` with one coefficient per term and a floor (eq. 2.14's
20 rad/s), a :class:`FittedCoefficients` that is saved as JSON: :func:`eq_2_14_coefficients` is
eq. 2.14 as printed, :func:`thesis_study_coefficients` its refit to the full-simulation study
(:mod:`smoothride.thesis.study`, fitted by :mod:`smoothride.studies.regression`).

A term set is a list of exponent pairs (p, q): the term (A/Ac)^p omega_2^q, or with
``log_inputs`` ln(A/Ac)^p ln(omega_2)^q.  With ``log_output`` the polynomial gives ln(omega_n).

:data:`LAWS` names the laws ``smoothride design --law`` knows, and :func:`law_options` turns a
name into the options of :func:`smoothride.design.procedure.design_valve`.

Pure numpy; nothing here simulates.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from smoothride.design.equations import EQ_2_14_COEFFICIENTS, EQ_2_14_POWERS, MIN_VALVE_FREQUENCY
from smoothride.errors import ConfigError, ParameterError

# --------------------------------------------------------------------------- term sets


@dataclass(frozen=True)
class TermSet:
    """The terms of a polynomial law omega_n(A/Ac, omega_2).

    Parameters
    ----------
    name : str
        A label for tables.
    powers : tuple of (float, float)
        (p, q) per term, exponents [-]: (A/Ac)^p omega_2^q, or ln(A/Ac)^p ln(omega_2)^q with ``log_inputs``.
    log_inputs : bool
        Terms in the logarithms of the inputs.
    log_output : bool
        The polynomial gives ln(omega_n) (least squares then minimises relative errors).
    """

    name: str
    powers: tuple[tuple[float, float], ...]
    log_inputs: bool = False
    log_output: bool = False

    def __post_init__(self) -> None:
        powers = tuple((float(p), float(q)) for p, q in self.powers)
        if not powers:
            raise ParameterError(f"term set {self.name!r} needs at least one term")
        if len(set(powers)) != len(powers):
            raise ParameterError(f"term set {self.name!r} lists a term twice")
        object.__setattr__(self, "powers", powers)

    def __len__(self) -> int:
        return len(self.powers)

    def design_matrix(self, area_ratio, wheel_frequency) -> np.ndarray:
        """The (n, n_terms) matrix of the terms at the points given.

        Parameters
        ----------
        area_ratio : array_like
            A/Ac [-].
        wheel_frequency : array_like
            omega_2 [rad/s], as many as ``area_ratio``.

        Returns
        -------
        ndarray
            X, shape (n, n_terms), each column in its term's unit [rad/s to the power q].
        """
        a = np.atleast_1d(np.asarray(area_ratio, dtype=float))
        w = np.atleast_1d(np.asarray(wheel_frequency, dtype=float))
        if self.log_inputs:
            a, w = np.log(a), np.log(w)
        return np.stack([a**p * w**q for p, q in self.powers], axis=-1)

    def labels(self) -> list[str]:
        """Readable names of the terms, e.g. ``sqrt(r)*w^2`` (r = A/Ac, w = omega_2).

        Returns
        -------
        list of str
            One per term, in order.
        """
        x, y = ("ln r", "ln w") if self.log_inputs else ("r", "w")

        def one(sym, p):
            if p == 0:
                return ""
            if p == 0.5 and not self.log_inputs:
                return f"sqrt({sym})"
            if p == 1:
                return sym
            return f"({sym})^{p:g}" if self.log_inputs else f"{sym}^{p:g}"

        return ["*".join(s for s in (one(x, p), one(y, q)) if s) or "1" for p, q in self.powers]

    def to_dict(self) -> dict:
        """The term set as plain data (for JSON).

        Returns
        -------
        dict
            ``name``, ``powers``, ``log_inputs`` and ``log_output``.
        """
        return {"name": self.name, "powers": [list(p) for p in self.powers], "log_inputs": self.log_inputs,
                "log_output": self.log_output}

    @classmethod
    def from_dict(cls, d: Mapping) -> TermSet:
        """Read a term set written by :meth:`to_dict`.

        Parameters
        ----------
        d : mapping
            ``powers``, and optionally ``name``, ``log_inputs`` and ``log_output``.

        Returns
        -------
        TermSet
            The terms.

        Raises
        ------
        ConfigError
            When ``d`` has an unknown key.
        """
        unknown = sorted(set(d) - {"name", "powers", "log_inputs", "log_output"})
        if unknown:
            raise ConfigError(f"terms: unknown key {unknown[0]!r}")
        return cls(str(d.get("name", "")), tuple(tuple(p) for p in d["powers"]), bool(d.get("log_inputs", False)),
                   bool(d.get("log_output", False)))


#: The 14 terms of eq. 2.14 as printed, in its order (coefficients: :data:`EQ_2_14_COEFFICIENTS`)
EQ_2_14_TERMS = TermSet("eq. 2.14 terms", EQ_2_14_POWERS)


def evaluate(terms: TermSet, coefficients, area_ratio, wheel_frequency) -> np.ndarray:
    """The polynomial's value omega_n [rad/s], without any floor.

    Parameters
    ----------
    terms : TermSet
        The law's terms.
    coefficients : array_like
        One per term [rad/s per term unit].
    area_ratio, wheel_frequency : array_like
        A/Ac [-] and omega_2 [rad/s].

    Returns
    -------
    ndarray
        omega_n [rad/s].
    """
    v = terms.design_matrix(area_ratio, wheel_frequency) @ np.asarray(coefficients, dtype=float)
    return np.exp(v) if terms.log_output else v


# --------------------------------------------------------------------------- the fitted law


@dataclass(frozen=True)
class FittedCoefficients:
    """A fitted valve-frequency law: its terms, coefficients, floor and provenance.

    ``valid`` gives the ranges of A/Ac [-] and omega_2 [rad/s] of the data it was fitted to;
    ``info`` holds free-form provenance (the study, fit errors).

    Attributes
    ----------
    terms : TermSet
        The law's terms.
    coefficients : tuple of float
        One per term [rad/s per term unit].
    floor : float
        Least omega_n the law gives, as eq. 2.14's 20 rad/s [rad/s].
    valid : dict
        Ranges of the data it was fitted to.
    info : dict
        Free-form provenance.
    """

    terms: TermSet
    coefficients: tuple[float, ...]
    floor: float = MIN_VALVE_FREQUENCY
    valid: dict = field(default_factory=dict)
    info: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        coef = tuple(float(c) for c in self.coefficients)
        if len(coef) != len(self.terms):
            raise ParameterError(f"{len(coef)} coefficients for {len(self.terms)} terms of {self.terms.name!r}")
        if not all(math.isfinite(c) for c in coef):
            raise ParameterError("fitted coefficients must be finite")
        object.__setattr__(self, "coefficients", coef)

    def to_dict(self) -> dict:
        """The law as plain data (the JSON of :func:`save_coefficients`).

        Returns
        -------
        dict
            The format tag and version, the inputs' and output's units, the terms and their labels,
            the coefficients, the floor [rad/s], ``valid`` and ``info``.
        """
        return {"format": "smoothride valve-frequency law", "version": 1,
                "inputs": ["area_ratio = A/Ac [-]", "wheel_frequency = sqrt(Kt/m2) [rad/s]"],
                "output": "valve natural frequency sqrt(K/M) [rad/s]", "terms": self.terms.to_dict(),
                "term_labels": self.terms.labels(), "coefficients": list(self.coefficients), "floor": self.floor,
                "valid": self.valid, "info": self.info}

    @classmethod
    def from_dict(cls, d: Mapping) -> FittedCoefficients:
        """Read a law written by :meth:`to_dict`.

        Parameters
        ----------
        d : mapping
            The law's data, with its format tag and version 1.

        Returns
        -------
        FittedCoefficients
            The law.

        Raises
        ------
        ConfigError
            When ``d`` is not a law of this format or is malformed.
        """
        if d.get("format") != "smoothride valve-frequency law":
            raise ConfigError("not a smoothride valve-frequency law (missing format tag)")
        if d.get("version") != 1:
            raise ConfigError(f"valve-frequency law version {d.get('version')!r} is not supported (1 is)")
        try:
            return cls(TermSet.from_dict(d["terms"]), tuple(d["coefficients"]), float(d.get("floor", 20.0)),
                       dict(d.get("valid", {})), dict(d.get("info", {})))
        except (KeyError, TypeError, ValueError) as exc:
            raise ConfigError(f"valve-frequency law: malformed ({exc})") from None


def fitted_law(coefficients: FittedCoefficients | Mapping) -> Callable:
    """The law omega_n = f(area_ratio, wheel_frequency) [rad/s], floored like eq. 2.14.

    Parameters
    ----------
    coefficients : FittedCoefficients or dict
        As returned by a fit, by :func:`load_coefficients`, or its ``to_dict()``.

    Returns
    -------
    callable
        ``law(area_ratio, wheel_frequency)``, vectorised: A/Ac [-], sqrt(Kt/m2) [rad/s].
    """
    c = coefficients if isinstance(coefficients, FittedCoefficients) else FittedCoefficients.from_dict(coefficients)

    def law(area_ratio, wheel_frequency):
        v = np.maximum(evaluate(c.terms, c.coefficients, area_ratio, wheel_frequency), c.floor)
        return v if np.ndim(area_ratio) or np.ndim(wheel_frequency) else float(v[0])

    law.coefficients = c  # type: ignore[attr-defined]  # a function attribute: the law carries its fit
    law.__doc__ = f"Fitted valve natural frequency [rad/s] ({c.terms.name}, {len(c.terms)} terms)."
    return law


def eq_2_14_coefficients() -> FittedCoefficients:
    """Eq. 2.14 as printed, as a :class:`FittedCoefficients` (its law equals
    :func:`smoothride.design.equations.valve_natural_frequency`).

    Returns
    -------
    FittedCoefficients
        Eq. 2.14's 14 terms and coefficients, floor 20 rad/s.
    """
    return FittedCoefficients(EQ_2_14_TERMS, EQ_2_14_COEFFICIENTS, info={"source": "Speckhart 1966, eq. 2.14"})


def save_coefficients(coefficients: FittedCoefficients, path: str | Path) -> Path:
    """Write the law to ``path`` as JSON (read it back with :func:`load_coefficients`).

    Parameters
    ----------
    coefficients : FittedCoefficients
        The law.
    path : str or Path
        The JSON file to write.

    Returns
    -------
    Path
        ``path``.
    """
    path = Path(path)
    path.write_text(json.dumps(coefficients.to_dict(), indent=2, allow_nan=False) + "\n")
    return path


def load_coefficients(path: str | Path) -> FittedCoefficients:
    """Read a law written by :func:`save_coefficients`.

    Parameters
    ----------
    path : str or Path
        A JSON file written by :func:`save_coefficients`.

    Returns
    -------
    FittedCoefficients
        The law.

    Raises
    ------
    ConfigError
        When the file cannot be read or is not such a law.
    """
    path = Path(path)
    try:
        return FittedCoefficients.from_dict(json.loads(path.read_text()))
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read ({exc.strerror})") from None
    except json.JSONDecodeError as exc:
        raise ConfigError(f"{path}: not valid JSON ({exc})") from None
    except ConfigError as exc:
        raise ConfigError(f"{path}: {exc}") from None


#: The law refitted from the shipped design study (669 combinations, continuous optimum of the
#: peak step jerk by full simulation; ``smoothride thesis-study``): a cubic
#: in ln(A/Ac), ln(omega_2) fitted to ln(omega_n).  10-fold CV: median |error| 6.6 %, mean 10.3 %,
#: 38 % of combinations within 5 %.  Its jerk penalty (out-of-fold) is median 1.02, 90th
#: percentile 1.27; 0.9 x the law gives median 1.03, 90th percentile 1.07 (too fast a valve
#: costs far more than too slow a one).
THESIS_STUDY_LAW = {
    "format": "smoothride valve-frequency law", "version": 1,
    "terms": {"name": "log-log degree 3 (relative)", "log_inputs": True, "log_output": True,
              "powers": [[0, 0], [1, 0], [0, 1], [2, 0], [1, 1], [0, 2], [3, 0], [2, 1], [1, 2], [0, 3]]},
    "coefficients": [-35.05552949025722, 9.92870479822706, 18.253807703693706, -1.2054062878059724,
                     -2.5914831089484056, -3.131229715276643, 0.06388593819403711, 0.12668765382314884,
                     0.19392334150562798, 0.20328483602941355],
    "floor": MIN_VALVE_FREQUENCY,
    "valid": {"area_ratio": [4.4886, 253.17], "wheel_frequency": [33.458, 93.406]},
    "info": {"target": "continuous optimum of the peak positive body jerk, 1-in step, 1.3 s (full simulation)",
             "study": "smoothride/thesis/thesis_design_study.toml (669 combinations, seed 1966)",
             "cv_10_fold": {"median_abs": 6.62, "mean_abs": 10.28, "p90_abs": 24.0, "within_5": 38.4}},
}


def thesis_study_coefficients() -> FittedCoefficients:
    """:data:`THESIS_STUDY_LAW` as :class:`FittedCoefficients` (the default ``fitted`` law).

    Returns
    -------
    FittedCoefficients
        The law fitted to the thesis study.
    """
    return FittedCoefficients.from_dict(THESIS_STUDY_LAW)


# --------------------------------------------------------------------------- the laws by name

#: the frequency laws ``design`` knows: eq. 2.14 as printed, or its refit to the full-simulation study
LAWS = ("eq2.14", "fitted")


def law_options(law: str = "eq2.14", law_file=None) -> dict:
    """The options of :func:`smoothride.design.procedure.design_valve` that pick the law ``law``.

    Parameters
    ----------
    law : {"eq2.14", "fitted"}
        Valve frequency from eq. 2.14, or from its refit to the thesis study (``law_file``, or the
        built-in coefficients of :func:`thesis_study_coefficients`).
    law_file : path or None
        JSON coefficients of a fitted law (:func:`save_coefficients`).

    Returns
    -------
    dict
        Empty for eq. 2.14 (``design_valve``'s own law); for ``"fitted"``, ``frequency_law`` (the
        :func:`fitted_law`, omega_n [rad/s]) and ``law_name``.

    Raises
    ------
    ParameterError
        When ``law`` is not one of :data:`LAWS`.
    ConfigError
        When ``law_file`` cannot be read or is not such a law.
    """
    if law not in LAWS:
        raise ParameterError(f"law {law!r}: the valve-frequency law must be one of {', '.join(LAWS)}")
    if law != "fitted":
        return {}
    coefficients = load_coefficients(law_file) if law_file else thesis_study_coefficients()
    return {"frequency_law": fitted_law(coefficients),
            "law_name": f"refit of eq. 2.14 to the thesis study ({law_file or 'built in'})"}
