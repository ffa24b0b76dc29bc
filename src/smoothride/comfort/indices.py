"""The comfort indices of the thesis's Chapter I for sinusoidal vertical motion, and the
Chapter I observation that they disagree.

"In all cases a low index implies a comfortable ride."  Inputs are SI; each index is evaluated
in the unit system of its formula (converted inside, stated per function):

* Jacklin and Liddell, C.I. = A e^(0.6 f): A the maximum acceleration, f in cps.  The thesis
  gives no unit for A; we use in/s^2, the thesis's own system.  The unit only scales the index,
  so comparisons between motions (Chapter I's point) do not depend on it.
* Janeway, C.I. = a f^x: a the displacement amplitude in inches, f in cps, x = 3 (1-6 cps),
  2 (6-20 cps), 1 (20-60 cps).  Janeway's comfort limits are a f^x = 2, 1/3 and 1/60 in
  these units (peak jerk 12.6 m/s^3, peak acceleration 0.33 m/s^2, peak velocity 2.7 mm/s);
  they meet at 6 and 20 cps, so the index over its band's limit is continuous.
* Sperling, printed as C.I. = 10 / sqrt(A^3/f), A the acceleration amplitude, f the frequency.
  As printed the index *falls* as the acceleration rises, against "a low index implies a
  comfortable ride"; it is the transcription of a tenth root, C.I. = (A^3/f)^(1/10), the core of
  Sperling's Wertungsziffer Wz = 0.896 (b^3 F(f) / f)^(1/10) with b in cm/s^2.  We implement
  the tenth root (the thesis's index), the printed form (to show the oddity) and Wz with
  Sperling's vertical frequency factor F(f).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from smoothride.comfort._checks import positive_array
from smoothride.comfort.iso2631 import weighting_magnitude
from smoothride.errors import ParameterError
from smoothride.units import INCH
from smoothride.weighting import WK

#: Janeway's bands: (lowest cps, highest cps, exponent x, comfort limit of a f^x [in cps^x]).
JANEWAY_BANDS = ((1.0, 6.0, 3, 2.0), (6.0, 20.0, 2, 1.0 / 3.0), (20.0, 60.0, 1, 1.0 / 60.0))
_CM = 0.01  # [m]


def jacklin_liddell_index(acceleration, frequency) -> np.ndarray:
    """Jacklin and Liddell's comfort index C.I. = A e^(0.6 f) (thesis, Chapter I).

    Parameters
    ----------
    acceleration : numeric
        Maximum acceleration A [m/s^2]; used in [in/s^2].
    frequency : numeric
        f [Hz] (= cps).

    Returns
    -------
    numpy.ndarray
        The index [in/s^2].
    """
    a = positive_array("acceleration", acceleration, "m/s^2") / INCH
    f = positive_array("frequency", frequency, "Hz")
    return a * np.exp(0.6 * f)


def _janeway_band(frequency: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Exponent x and comfort limit for each frequency [cps]; 1 <= f <= 60, bands [1, 6),
    [6, 20), [20, 60]."""
    outside = (frequency < 1.0) | (frequency > 60.0)
    if np.any(outside):
        raise ParameterError(f"frequency = {frequency[outside].flat[0]:g} Hz is outside 1-60 Hz, "
                             "where Janeway's index is defined")
    edges = np.array([6.0, 20.0])
    band = np.searchsorted(edges, frequency, side="right")
    exponents = np.array([b[2] for b in JANEWAY_BANDS])
    limits = np.array([b[3] for b in JANEWAY_BANDS])
    return exponents[band], limits[band]


def janeway_index(amplitude, frequency) -> np.ndarray:
    """Janeway's comfort index C.I. = a f^x (thesis, Chapter I).

    Parameters
    ----------
    amplitude : numeric
        Displacement amplitude a [m]; used in [in].
    frequency : numeric
        f [Hz], 1 to 60.  x = 3 on [1, 6), 2 on [6, 20), 1 on [20, 60] (the thesis's bands
        share their ends; we give each end to the higher band).

    Returns
    -------
    numpy.ndarray
        a f^x [in cps^x]: proportional to the peak jerk (x = 3), acceleration (x = 2) or
        velocity (x = 1) of the motion.
    """
    a = positive_array("amplitude", amplitude, "m") / INCH
    f = positive_array("frequency", frequency, "Hz")
    x, _ = _janeway_band(f)
    return a * f**x


def janeway_limit_ratio(amplitude, frequency) -> np.ndarray:
    """Janeway's index over his comfort limit for its band (1 = at the limit) [-].

    Parameters
    ----------
    amplitude : numeric
        Displacement amplitude [m].
    frequency : numeric
        f [Hz], 1 to 60.

    Returns
    -------
    ndarray
        a f^x over the limit of its band [-].

    Notes
    -----
    The limits a f^x = 2, 1/3, 1/60 [in cps^x] agree at 6 and 20 cps (2/6^3 = (1/3)/6^2,
    (1/3)/20^2 = (1/60)/20), so this ratio, unlike a f^x itself, is continuous in f and ranks
    motions in different bands consistently.
    """
    f = positive_array("frequency", frequency, "Hz")
    _, limit = _janeway_band(f)
    return janeway_index(amplitude, f) / limit


def sperling_index(acceleration, frequency) -> np.ndarray:
    """Sperling's comfort index as the thesis means it, C.I. = (A^3/f)^(1/10).

    Parameters
    ----------
    acceleration : numeric
        Acceleration amplitude A [m/s^2]; used in [cm/s^2], Sperling's unit.
    frequency : numeric
        f [Hz].

    Returns
    -------
    ndarray
        C.I. = (A^3/f)^(1/10), A in cm/s^2 [-].

    Notes
    -----
    The thesis prints 10 / sqrt(A^3/f) (:func:`sperling_index_as_printed`); we read the "10" as
    the index of the root.  This is Sperling's Wz / 0.896 without his frequency factor F(f).
    """
    a = positive_array("acceleration", acceleration, "m/s^2") / _CM
    f = positive_array("frequency", frequency, "Hz")
    return (a**3 / f) ** 0.1


def sperling_index_as_printed(acceleration, frequency) -> np.ndarray:
    """The thesis's printed Sperling formula, C.I. = 10 / sqrt(A^3/f), A in [cm/s^2], f [Hz].

    Kept to document the transcription: it decreases as the acceleration grows, so a "low index"
    would mean a *violent* ride.  Use :func:`sperling_index` or :func:`sperling_ride_index`.

    Parameters
    ----------
    acceleration : numeric
        Acceleration amplitude A [m/s^2]; used in [cm/s^2].
    frequency : numeric
        f [Hz].

    Returns
    -------
    ndarray
        C.I. = 10 / sqrt(A^3/f) [-].
    """
    a = positive_array("acceleration", acceleration, "m/s^2") / _CM
    f = positive_array("frequency", frequency, "Hz")
    return 10.0 / np.sqrt(a**3 / f)


def sperling_frequency_factor(frequency) -> np.ndarray:
    """Sperling's frequency factor F(f) for vertical vibration [-].

    F = 0.325 f^2 for 0.5 <= f < 5.9 Hz, 400 / f^2 for 5.9 <= f < 20 Hz, 1 for f >= 20 Hz.

    Parameters
    ----------
    frequency : numeric
        f [Hz], >= 0.5.

    Returns
    -------
    ndarray
        F(f) [-].
    """
    f = positive_array("frequency", frequency, "Hz")
    if np.any(f < 0.5):
        raise ParameterError(f"frequency = {f[f < 0.5].flat[0]:g} Hz is below 0.5 Hz, "
                             "where Sperling's F(f) begins")
    return np.where(f < 5.9, 0.325 * f**2, np.where(f < 20.0, 400.0 / f**2, 1.0))


def sperling_ride_index(acceleration, frequency) -> np.ndarray:
    """Sperling's ride index (Wertungsziffer) for vertical vibration, Wz = 0.896 (b^3 F(f)/f)^(1/10).

    Parameters
    ----------
    acceleration : numeric
        Acceleration amplitude b [m/s^2]; used in [cm/s^2].
    frequency : numeric
        f [Hz], >= 0.5.

    Returns
    -------
    numpy.ndarray
        Wz [-].
    """
    b = positive_array("acceleration", acceleration, "m/s^2") / _CM
    f = positive_array("frequency", frequency, "Hz")
    return 0.896 * (b**3 * sperling_frequency_factor(f) / f) ** 0.1


@dataclass(frozen=True)
class ComfortIndexComparison:
    """Indices and rankings of sinusoidal motions (rank 1 = lowest index = most comfortable).

    Attributes
    ----------
    frequency : numpy.ndarray
        [Hz].
    acceleration : numpy.ndarray
        Acceleration amplitudes [m/s^2].
    values : dict of str to numpy.ndarray
        Each index by name, in its own unit (see the functions).
    ranks : dict of str to numpy.ndarray
        Rank of each motion by each index.
    """

    frequency: np.ndarray = field(repr=False)
    acceleration: np.ndarray = field(repr=False)
    values: dict = field(repr=False)
    ranks: dict = field(repr=False)

    @property
    def rankings_agree(self) -> bool:
        """True when every index orders the motions the same way."""
        orders = [tuple(r) for r in self.ranks.values()]
        return all(o == orders[0] for o in orders)

    def to_pandas(self):
        """One row per motion: frequency, acceleration, each index and its rank.

        Returns
        -------
        pandas.DataFrame
            Columns ``frequency [Hz]``, ``acceleration [m/s^2]``, then each index and ``rank by``
            each index.
        """
        import pandas as pd

        columns = {"frequency [Hz]": self.frequency, "acceleration [m/s^2]": self.acceleration}
        for name in self.values:
            columns[name] = self.values[name]
            columns[f"rank by {name}"] = self.ranks[name]
        return pd.DataFrame(columns)


#: Sinusoidal motions used for the Chapter I table: (frequency [Hz], acceleration amplitude [m/s^2]).
CHAPTER_I_MOTIONS = ((1.5, 1.5), (4.0, 1.0), (8.0, 1.2), (15.0, 0.6), (40.0, 1.0))


def compare_comfort_indices(frequency=None, acceleration=None) -> ComfortIndexComparison:
    """Chapter I's observation as a table: the indices of the same sinusoidal motions, and their
    rankings, which differ.

    Parameters
    ----------
    frequency : array_like, optional
        Frequencies [Hz], 1 to 60 (Janeway's range); default :data:`CHAPTER_I_MOTIONS`.
    acceleration : array_like, optional
        Acceleration amplitudes [m/s^2], as many as ``frequency``.

    Returns
    -------
    ComfortIndexComparison
        The motions, each index's values and each index's ranks.

    Notes
    -----
    Indices compared: Jacklin-Liddell; Janeway over his limit (:func:`janeway_limit_ratio`,
    the displacement amplitude being A / (2 pi f)^2); Sperling's tenth root; the ISO 2631-1
    weighted r.m.s. |Wk(f)| A / sqrt 2; and the peak jerk A 2 pi f, the thesis's criterion.
    """
    if frequency is None and acceleration is None:
        frequency, acceleration = zip(*CHAPTER_I_MOTIONS)
    f = positive_array("frequency", frequency, "Hz").ravel()
    a = positive_array("acceleration", acceleration, "m/s^2").ravel()
    if f.shape != a.shape:
        raise ParameterError(f"frequency ({f.size}) and acceleration ({a.size}) need as many values")
    w = 2.0 * math.pi * f
    values = {
        "Jacklin-Liddell": jacklin_liddell_index(a, f),
        "Janeway / limit": janeway_limit_ratio(a / w**2, f),
        "Sperling": sperling_index(a, f),
        "ISO 2631-1 a_w": weighting_magnitude(f, WK) * a / math.sqrt(2.0),
        "peak jerk": a * w,
    }
    # rank = 1 + number of motions with a strictly lower index (ties share the lower rank)
    ranks = {name: 1 + np.sum(v[None, :] < v[:, None], axis=1) for name, v in values.items()}
    return ComfortIndexComparison(f, a, values, ranks)
