"""ISO 2631-1:1997's frequency weightings Wk and Wd (Annex A): their parameters, the analog
transfer function as four second-order sections in state space, and its exact discretisation over
a step, which the kernels' ride measures run (:func:`smoothride.kernel.metrics.weighted`).

Pure values and numpy; nothing here simulates.
:func:`smoothride.comfort.iso2631.weight_acceleration` filters recorded histories by the same H(s)
(its zeros and poles, :func:`smoothride.comfort.iso2631.weighting_zpk`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache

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
            Shape (N_FILTER,), in the modal states (:meth:`modal_basis`): PHI's 2 x 2 block of each
            mode row by row [-], GAMMA row by row [-, s, -, s], C [-].
        """
        return self.step_filters([positive("dt", dt, "s")])[0]

    def modal_basis(self) -> np.ndarray:
        """The real basis T of :meth:`state_space`'s states in which A is block diagonal, one 2 x 2
        block a mode (a complex pole pair, or two real poles), so that a step mixes the states only
        in pairs.

        Returns
        -------
        ndarray
            Shape (8, 8) [-]: columns (Re v, Im v) of each pole of positive imaginary part, then
            the real poles' eigenvectors.
        """
        return _modes(self)[4].copy()

    def step_filters(self, dts) -> np.ndarray:
        """:meth:`step_filter` of each step in ``dts``, each distinct step once, all at once.

        In the eigenbasis of A (its poles are distinct: A = V diag(lambda) V^-1) the step is
        diag(e^(lambda h)), and the input's response is diag(V^-1 B) sum_k c_k I_k, with
        I_k(lambda, h) = int_0^h e^(lambda (h - tau)) tau^k dtau = h^(k+1) k! sum_m (lambda h)^m /
        (m + k + 1)! summed as a series (no cancellation at small lambda h, where the closed form
        loses digits) and c_k the coefficients of the Hermite cubic in tau; both are then written in
        the real modal basis (:meth:`modal_basis`).  Agrees with the matrix exponential of the
        augmented system to 1e-14.

        Parameters
        ----------
        dts : array_like
            Steps [s], each > 0 and at most 20 / |lambda|_max (30 ms for Wk).

        Returns
        -------
        ndarray
            Shape (len(dts), N_FILTER) [as :meth:`step_filter`].
        """
        dts = np.asarray(dts, dtype=float).ravel()
        h, where = np.unique(dts, return_inverse=True)
        a, b, c, (poles, v), t = _modes(self)
        to_modal = np.linalg.solve(t, v)  # eigenvectors in the modal basis
        from_eigen = np.linalg.inv(v)
        x = poles[None, :] * h[:, None]
        largest = float(np.max(np.abs(x))) if x.size else 0.0
        if not (np.all(np.isfinite(h)) and np.all(h > 0.0) and largest <= _MAX_POLE_STEP):
            raise ParameterError(f"dts: every step must be > 0 s and at most {_MAX_POLE_STEP:g} / |pole| = "
                                 f"{_MAX_POLE_STEP / np.max(np.abs(poles)):.3g} s for {self.name}")
        terms = next(m for m in range(1, 200) if largest**m / math.factorial(m) < 1e-18)
        integrals = []
        for k in range(4):
            series = np.zeros_like(x)
            for m in range(terms, -1, -1):
                series = series * x + 1.0 / math.factorial(m + k + 1)
            integrals.append(h[:, None] ** (k + 1) * math.factorial(k) * series)
        # the Hermite cubic's coefficients of tau^0..tau^3 from (a0, a0', a1, a1')
        cubic = np.zeros((h.size, 4, 4))
        cubic[:, 0, 0] = cubic[:, 1, 1] = 1.0
        cubic[:, 2] = np.stack([-3.0 / h**2, -2.0 / h, 3.0 / h**2, -1.0 / h], axis=1)
        cubic[:, 3] = np.stack([2.0 / h**3, 1.0 / h**2, -2.0 / h**3, 1.0 / h**2], axis=1)
        phi = (to_modal @ (np.exp(x)[:, :, None] * (from_eigen @ t)[None])).real
        forced = (from_eigen @ b)[None, :, None] * (np.stack(integrals, axis=-1) @ cubic)
        gamma = (to_modal @ forced).real
        n = a.shape[0]
        blocks = np.stack([phi[:, 2 * k:2 * k + 2, 2 * k:2 * k + 2].reshape(h.size, 4) for k in range(n // 2)], axis=1)
        packed = np.concatenate([blocks.reshape(h.size, -1), gamma.reshape(h.size, -1),
                                 np.broadcast_to(c @ t, (h.size, n))], axis=1)
        assert packed.shape[1] == N_FILTER
        return packed[where]


@cache
def _modes(weighting: Weighting):
    """``(A, B, C, (poles, V), T)`` of a weighting: its state space, eigen-decomposition and modal
    basis, made once (every run discretises the filter at its own step)."""
    a, b, c = weighting.state_space()
    poles, v = np.linalg.eig(a)
    upper = [k for k in np.argsort(poles.imag, kind="stable")[::-1] if poles[k].imag > 0.0]
    real = [k for k in range(poles.size) if poles[k].imag == 0.0]
    columns = [part for k in upper for part in (v[:, k].real, v[:, k].imag)] + [v[:, k].real for k in real]
    t = np.array(columns).T
    modal = np.linalg.solve(t, a @ t)
    mask = np.kron(np.eye(WK_STATES // 2), np.ones((2, 2))) == 0.0
    if t.shape != a.shape or np.max(np.abs(modal[mask])) > 1e-9 * np.max(np.abs(modal)):
        raise ParameterError(f"{weighting.name}: its poles do not pair into {WK_STATES // 2} modes")
    return a, b, c, (poles, v), t


#: the largest |pole x step| the filter's series is summed for [-] (its terms then fall below 1e-18
#: within 60)
_MAX_POLE_STEP = 20.0


#: Vertical (z) weighting for seated, standing and recumbent persons (Annex A, "Wk").
WK = Weighting("Wk", f1=0.4, f2=100.0, f3=12.5, f4=12.5, q4=0.63, f5=2.37, q5=0.91, f6=3.35, q6=0.91)
#: Horizontal (x, y) weighting (Annex A, "Wd").
WD = Weighting("Wd", f1=0.4, f2=100.0, f3=2.0, f4=2.0, q4=0.63)
