"""ISO 2631-1:1997's frequency weightings Wk and Wd (Annex A): their parameters, the analog
transfer function as four second-order sections in state space, and its exact discretisation over
a step, which the kernels' ride measures run (:func:`smoothride.kernel.metrics.weighted`).

Pure values and numpy (scipy's matrix exponential for the discretisation); nothing here
simulates.  :func:`smoothride.comfort.iso2631.weight_acceleration` filters recorded histories by
the same H(s) (its zeros and poles, :func:`smoothride.comfort.iso2631.weighting_zpk`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from smoothride.errors import ParameterError
from smoothride.kernel.layout import N_FILTER, WK_STATES
from smoothride.validation import positive


@dataclass(frozen=True)
class Weighting:
    """Parameters of an ISO 2631-1 frequency weighting (Annex A).

    Attributes
    ----------
    name : str
        The standard's symbol, e.g. ``"Wk"``.
    f1, f2 : float
        Band-limiting high-pass and low-pass corner frequencies [Hz] (Butterworth, Q = 1/sqrt 2).
    f3, f4, q4 : float
        Acceleration-velocity transition: zero at f3 [Hz], pole pair at f4 [Hz] with Q4 [-].
    f5, q5, f6, q6 : float or None
        Upward step: zero pair at f5 [Hz] (Q5), pole pair at f6 [Hz] (Q6); None where the
        weighting has no upward step (Wd).
    """

    name: str
    f1: float
    f2: float
    f3: float
    f4: float
    q4: float
    f5: float | None = None
    q5: float | None = None
    f6: float | None = None
    q6: float | None = None

    def __post_init__(self) -> None:
        for field_name in ("f1", "f2", "f3", "f4", "q4"):
            unit = "Hz" if field_name.startswith("f") else "-"
            positive(f"{self.name}.{field_name}", getattr(self, field_name), unit)
        step = (self.f5, self.q5, self.f6, self.q6)
        if any(v is None for v in step) and not all(v is None for v in step):
            raise ParameterError(f"{self.name}: give all of f5, q5, f6, q6 for an upward step, or none")
        if self.f1 >= self.f2:
            raise ParameterError(f"{self.name}.f1 = {self.f1:g} Hz must be below f2 = {self.f2:g} Hz")

    @property
    def has_upward_step(self) -> bool:
        """Whether the weighting has the upward step H_s (f5, f6 given: Wk has, Wd has not)."""
        return self.f5 is not None


    def analog_sections(self) -> np.ndarray:
        """Annex A's H(s) = H_h H_l H_t H_s as four analog second-order sections.

        Returns
        -------
        ndarray
            Shape (4, 6): per section (b2, b1, b0, a2, a1, a0) of
            (b2 s^2 + b1 s + b0) / (a2 s^2 + a1 s + a0) [s^2, s, 1 over the same]: the high-pass
            s^2 / (s^2 + sqrt2 omega1 s + omega1^2), the low-pass
            1 / (1 + sqrt2 s/omega2 + (s/omega2)^2), the a-v transition
            (1 + s/omega3) / (1 + s/(Q4 omega4) + (s/omega4)^2) and the upward step
            (1 + s/(Q5 omega5) + (s/omega5)^2) / (1 + s/(Q6 omega6) + (s/omega6)^2) (omega5/omega6)^2,
            or 1 for a weighting without it (omega_i = 2 pi f_i [rad/s]).
        """
        w1, w2, w3, w4 = (2.0 * math.pi * f for f in (self.f1, self.f2, self.f3, self.f4))
        root2 = math.sqrt(2.0)
        rows = [
            (1.0, 0.0, 0.0, 1.0, root2 * w1, w1 * w1),
            (0.0, 0.0, 1.0, 1.0 / (w2 * w2), root2 / w2, 1.0),
            (0.0, 1.0 / w3, 1.0, 1.0 / (w4 * w4), 1.0 / (self.q4 * w4), 1.0),
            (0.0, 0.0, 1.0, 0.0, 0.0, 1.0),
        ]
        if self.has_upward_step:
            assert self.f5 is not None and self.q5 is not None and self.f6 is not None and self.q6 is not None
            w5, w6 = 2.0 * math.pi * self.f5, 2.0 * math.pi * self.f6
            r = (w5 / w6) ** 2
            rows[3] = (r / (w5 * w5), r / (self.q5 * w5), r, 1.0 / (w6 * w6), 1.0 / (self.q6 * w6), 1.0)
        return np.array(rows)

    def state_space(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """H(s) as x' = A x + B a, a_w = C x: the sections of :meth:`analog_sections` in series,
        each in controllable canonical form (H(s) is strictly proper: no direct term).

        Returns
        -------
        A : ndarray
            Shape (8, 8) [1/s].
        B : ndarray
            Shape (8,) [-].
        C : ndarray
            Shape (8,) [-].
        """
        a_sys, b_sys, c_sys, d_sys = np.zeros((0, 0)), np.zeros(0), np.zeros(0), 1.0
        for section in self.analog_sections():
            if section[3] == 0.0:  # an identity (a weighting without an upward step): two states at rest
                a, b, c, d = np.diag([-1.0, -1.0]), np.zeros(2), np.zeros(2), section[2] / section[5]
            else:
                n2, n1, n0, _, d1, d0 = section / section[3]  # monic denominator
                a = np.array([[0.0, 1.0], [-d0, -d1]])
                b, c, d = np.array([0.0, 1.0]), np.array([n0 - d0 * n2, n1 - d1 * n2]), n2
            n = a_sys.shape[0]
            joined = np.zeros((n + 2, n + 2))
            joined[:n, :n], joined[n:, n:], joined[n:, :n] = a_sys, a, np.outer(b, c_sys)
            a_sys, b_sys = joined, np.concatenate([b_sys, b * d_sys])
            c_sys, d_sys = np.concatenate([d * c_sys, c]), d * d_sys
        if d_sys != 0.0 or a_sys.shape[0] != WK_STATES:
            raise ParameterError(f"{self.name}: the kernels' filter takes {WK_STATES} states and no direct term")
        return a_sys, b_sys, c_sys

    def step_filter(self, dt: float) -> np.ndarray:
        """The filter over one step of ``dt``, exact for an input that is the cubic Hermite
        interpolant of the acceleration a and its rate a' at the step's ends, packed as the
        kernels take it (``kernel.layout.F_*``): x(t + dt) = PHI x(t) + GAMMA (a0, a0', a1, a1').

        Parameters
        ----------
        dt : float
            The step [s].

        Returns
        -------
        ndarray
            Shape (N_FILTER,): PHI row by row [-], GAMMA row by row [-, s, -, s], C [-].
        """
        from scipy.linalg import expm

        dt = positive("dt", dt, "s")
        a, b, c = self.state_space()
        n = a.shape[0]
        # the input u(tau) = c0 + c1 tau + c2 tau^2 + c3 tau^3 and its three derivatives as four more states
        augmented = np.zeros((n + 4, n + 4))
        augmented[:n, :n], augmented[:n, n] = a, b
        augmented[n, n + 1] = augmented[n + 1, n + 2] = augmented[n + 2, n + 3] = 1.0
        e = expm(augmented * dt)
        # u and its three derivatives at the step's start, from (a0, a0', a1, a1') by the Hermite cubic
        hermite = np.array([[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0],
                            [-6.0 / dt**2, -4.0 / dt, 6.0 / dt**2, -2.0 / dt],
                            [12.0 / dt**3, 6.0 / dt**2, -12.0 / dt**3, 6.0 / dt**2]])
        packed = np.concatenate([e[:n, :n].ravel(), (e[:n, n:] @ hermite).ravel(), c])
        assert packed.size == N_FILTER
        return packed

    def step_filters(self, dts) -> np.ndarray:
        """:meth:`step_filter` of each step in ``dts`` (each distinct step discretised once).

        Parameters
        ----------
        dts : array_like
            Steps [s].

        Returns
        -------
        ndarray
            Shape (len(dts), N_FILTER) [as :meth:`step_filter`].
        """
        dts = np.asarray(dts, dtype=float).ravel()
        distinct, where = np.unique(dts, return_inverse=True)
        return np.array([self.step_filter(float(dt)) for dt in distinct]).reshape(len(distinct), N_FILTER)[where]


#: Vertical (z) weighting for seated, standing and recumbent persons (Annex A, "Wk").
WK = Weighting("Wk", f1=0.4, f2=100.0, f3=12.5, f4=12.5, q4=0.63, f5=2.37, q5=0.91, f6=3.35, q6=0.91)
#: Horizontal (x, y) weighting (Annex A, "Wd").
WD = Weighting("Wd", f1=0.4, f2=100.0, f3=2.0, f4=2.0, q4=0.63)
