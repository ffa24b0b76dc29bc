"""ISO 2631-1:1997 whole-body vibration: frequency weightings Wk and Wd, and the evaluation
quantities a_w, crest factor, VDV and MTVV (clauses 6.1-6.3, Annex A, Annex C).

Clauses are those of ISO 2631-1:1997; Annex A's transfer function is written out in
:func:`weighting_zpk`.

Pure functions of SI arrays: acceleration in [m/s^2], sampling rate in [Hz], time in [s].
Signals may be batched; time runs along the last axis.

The weighting is the standard's analog transfer function (Annex A), realised for sampled data
as a causal IIR filter by the bilinear transform (:func:`weight_acceleration`).  Why a causal
filter rather than multiplying an FFT by |H|: the standard defines the weighting as a physical
filter (ISO 8041 meters realise it so), and VDV and MTVV exist for shocks and transients, where
an FFT weighting would wrap the response of an event at the end of the record round to its
start and put filter ringing before the event.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import signal

from smoothride.errors import ParameterError
from smoothride.validation import in_range, positive
from smoothride.weighting import WK, Weighting

# Clause 6.3 thresholds above which the basic (r.m.s.) method may underestimate the effect.
#: Crest factor above which the basic method is not sufficient (clause 6.2) [-]
CREST_FACTOR_LIMIT = 9.0
#: MTVV / a_w above which the running r.m.s. method should be used (clause 6.3.3) [-]
MTVV_RATIO_LIMIT = 1.5
#: VDV / (a_w T^(1/4)) above which the fourth-power method should be used (clause 6.3.3) [-]
VDV_RATIO_LIMIT = 1.75

#: Sampling rate at which the bilinear filter is run [Hz]; slower input is first interpolated
#: up to at least this rate (the filter's magnitude is then within 0.25 % of Annex A's
#: |H| from 0.5 to 80 Hz).
FILTER_RATE = 4000.0
#: Lowest accepted sampling rate [Hz]: 2.5 x f2 (the 100 Hz band limit), see weight_acceleration.
MIN_SAMPLING_RATE = 250.0


#: ISO 2631-1 Annex C, "likely reactions" to the vibration total value [m/s^2]: (label, lower,
#: upper); the bands overlap as in the standard.
COMFORT_REACTIONS = (
    ("not uncomfortable", 0.0, 0.315),
    ("a little uncomfortable", 0.315, 0.63),
    ("fairly uncomfortable", 0.5, 1.0),
    ("uncomfortable", 0.8, 1.6),
    ("very uncomfortable", 1.25, 2.5),
    ("extremely uncomfortable", 2.0, math.inf),
)


def _quadratic_roots(frequency: float, quality: float) -> np.ndarray:
    """Roots of s^2 + (omega/Q) s + omega^2 with omega = 2 pi frequency [rad/s]."""
    w = 2.0 * math.pi * frequency
    return np.roots([1.0, w / quality, w * w])


def weighting_zpk(weighting: Weighting = WK) -> tuple[np.ndarray, np.ndarray, float]:
    """Zeros, poles [rad/s] and gain of the analog weighting H(s) of ISO 2631-1 Annex A.

    Parameters
    ----------
    weighting : Weighting
        :data:`WK` (vertical) or :data:`WD` (horizontal).

    Returns
    -------
    zeros, poles : ndarray
        Of H(s) [rad/s].
    gain : float
        k of H(s) = k prod(s - z) / prod(s - p) [rad/s].

    Notes
    -----
    H(s) = H_h H_l H_t H_s with (omega_i = 2 pi f_i):

    * band limiting, high-pass  H_h = 1 / (1 + sqrt2 omega1/s + (omega1/s)^2)
    * band limiting, low-pass   H_l = 1 / (1 + sqrt2 s/omega2 + (s/omega2)^2)
    * a-v transition            H_t = (1 + s/omega3) / (1 + s/(Q4 omega4) + (s/omega4)^2)
    * upward step               H_s = (1 + s/(Q5 omega5) + (s/omega5)^2)
      / (1 + s/(Q6 omega6) + (s/omega6)^2) (omega5/omega6)^2

    so H_s tends to 1 at high frequency and to (f5/f6)^2 = 0.50 at low frequency.
    """
    w = weighting
    zeros = [np.zeros(2), np.array([-2.0 * math.pi * w.f3])]
    poles = [_quadratic_roots(w.f1, 1.0 / math.sqrt(2.0)), _quadratic_roots(w.f2, 1.0 / math.sqrt(2.0)),
             _quadratic_roots(w.f4, w.q4)]
    w2, w3, w4 = (2.0 * math.pi * f for f in (w.f2, w.f3, w.f4))
    gain = w2**2 * w4**2 / w3
    if w.has_upward_step:
        # __post_init__ allows all four or none, so has_upward_step means all are given
        assert w.f5 is not None and w.q5 is not None and w.f6 is not None and w.q6 is not None
        zeros.append(_quadratic_roots(w.f5, w.q5))
        poles.append(_quadratic_roots(w.f6, w.q6))
    return np.concatenate(zeros), np.concatenate(poles), gain


def weighting_response(frequency, weighting: Weighting = WK) -> np.ndarray:
    """Complex frequency response H(j 2 pi f) of an ISO 2631-1 weighting [-].

    Parameters
    ----------
    frequency : numeric
        Frequency f [Hz], >= 0.
    weighting : Weighting
        :data:`WK` (vertical) or :data:`WD` (horizontal).

    Returns
    -------
    ndarray
        Complex H(j 2 pi f), the shape of ``frequency`` [-].
    """
    f = np.asarray(frequency, dtype=float)
    if np.any(~np.isfinite(f)) or np.any(f < 0.0):
        raise ParameterError("frequency must be finite and >= 0 Hz")
    z, p, k = weighting_zpk(weighting)
    _, h = signal.freqs_zpk(z, p, k, worN=2.0 * math.pi * f.ravel())
    return h.reshape(f.shape)


def weighting_magnitude(frequency, weighting: Weighting = WK) -> np.ndarray:
    """|H(f)|, the weighting factor of ISO 2631-1 (Table 3 lists it at one-third-octave
    band centres) [-].

    Parameters
    ----------
    frequency : numeric
        Frequency f [Hz], >= 0.
    weighting : Weighting
        :data:`WK` or :data:`WD`.

    Returns
    -------
    ndarray
        |H(f)|, the shape of ``frequency`` [-].
    """
    return np.abs(weighting_response(frequency, weighting))


def _sampling_rate(sampling_rate: object) -> float:
    fs = positive("sampling_rate", sampling_rate, "Hz")
    if fs < MIN_SAMPLING_RATE:
        raise ParameterError(
            f"sampling_rate = {fs:g} Hz is too low for the ISO 2631-1 weighting: it needs >= "
            f"{MIN_SAMPLING_RATE:g} Hz (2.5 x its 100 Hz band limit f2, so the band up to 100 Hz "
            "lies below the Nyquist frequency with margin for the interpolation filter)")
    return fs


def weight_acceleration(acceleration, sampling_rate: float, weighting: Weighting = WK) -> np.ndarray:
    """Frequency-weighted acceleration a_w(t) of ISO 2631-1 [m/s^2].

    Parameters
    ----------
    acceleration : array_like
        Uniformly sampled acceleration [m/s^2], time along the last axis.  Remove gravity and
        any constant offset first: the 0.4 Hz high-pass removes it only with a transient.
    sampling_rate : float
        Samples per second [Hz], >= :data:`MIN_SAMPLING_RATE` (250 Hz).
    weighting : Weighting
        :data:`WK` (vertical) or :data:`WD` (horizontal).

    Returns
    -------
    numpy.ndarray
        a_w at the input's sample times [m/s^2].

    Raises
    ------
    ParameterError
        When the sampling rate is below 250 Hz or the signal is not finite.

    Notes
    -----
    The analog H(s) of :func:`weighting_zpk` is discretised by the bilinear transform and run as
    second-order sections from rest (causal, like a meter switched on at the first sample).
    The bilinear transform compresses frequency near the Nyquist frequency (the digital
    response at f equals the analog one at (fs/pi) tan(pi f/fs)), so it is run at
    >= :data:`FILTER_RATE`: slower input is first interpolated by an integer factor q
    (:func:`scipy.signal.resample_poly`, a zero-phase FIR spanning 10 input samples each side,
    so the result then looks ahead by up to 10 samples) and every q-th output sample kept, which
    adds no aliasing: the interpolated, and so the filtered, signal holds no energy above the
    input's Nyquist frequency (to the FIR's stopband attenuation).

    Why 250 Hz (2.5 f2): the weighting is band-limited at f2 = 100 Hz and the comfort range
    ends at the 80 Hz band (upper edge 89 Hz); at 250 Hz the Nyquist frequency of 125 Hz sits
    above f2 with the margin that the interpolation filter's transition band needs (the usual
    2.5-2.56 x rule of anti-aliased acquisition).  From 250 Hz up, the weighted r.m.s. of a sine is
    within 0.5 % of |H| times its r.m.s. from 0.5 to 80 Hz (tested; about 0.2 % seen).
    """
    fs = _sampling_rate(sampling_rate)
    a = np.asarray(acceleration, dtype=float)
    if a.shape[-1:] == (0,) or a.ndim == 0:
        raise ParameterError("acceleration must have at least one sample along its last axis")
    if not np.all(np.isfinite(a)):
        raise ParameterError("acceleration has non-finite samples; interpolate or trim them first")
    q = max(1, math.ceil(FILTER_RATE / fs))
    run_rate = q * fs
    z, p, k = weighting_zpk(weighting)
    sos = signal.zpk2sos(*signal.bilinear_zpk(z, p, k, run_rate))
    if q == 1:
        return signal.sosfilt(sos, a, axis=-1)
    fine = signal.resample_poly(a, q, 1, axis=-1)
    return signal.sosfilt(sos, fine, axis=-1)[..., ::q]


def weighted_rms(weighted_acceleration) -> np.ndarray:
    """Weighted r.m.s. acceleration a_w = [(1/T) int a_w(t)^2 dt]^(1/2), ISO 2631-1 eq. (1)
    [m/s^2].

    Parameters
    ----------
    weighted_acceleration : array_like
        a_w(t) from :func:`weight_acceleration` [m/s^2], time along the last axis.

    Returns
    -------
    ndarray
        a_w, one per record [m/s^2].
    """
    aw = np.asarray(weighted_acceleration, dtype=float)
    return np.sqrt(np.mean(aw**2, axis=-1))


def crest_factor(weighted_acceleration) -> np.ndarray:
    """Crest factor: max |a_w(t)| over the r.m.s. a_w, ISO 2631-1 clause 6.2 [-].

    Parameters
    ----------
    weighted_acceleration : array_like
        a_w(t) [m/s^2], time along the last axis; not identically zero.

    Returns
    -------
    ndarray
        max |a_w(t)| / a_w, one per record [-].
    """
    aw = np.asarray(weighted_acceleration, dtype=float)
    rms = weighted_rms(aw)
    if np.any(rms == 0.0):
        raise ParameterError("crest factor of a signal that is identically zero is undefined")
    return np.max(np.abs(aw), axis=-1) / rms


def vibration_dose_value(weighted_acceleration, sampling_rate: float) -> np.ndarray:
    """Fourth-power vibration dose value VDV = [int_0^T a_w(t)^4 dt]^(1/4), ISO 2631-1
    clause 6.3.2 [m/s^1.75].

    Parameters
    ----------
    weighted_acceleration : array_like
        a_w(t) [m/s^2], uniformly sampled, time along the last axis.
    sampling_rate : float
        [Hz]; the integral is the rectangle sum times 1/fs.

    Returns
    -------
    ndarray
        VDV, one per record [m/s^1.75].
    """
    fs = positive("sampling_rate", sampling_rate, "Hz")
    aw = np.asarray(weighted_acceleration, dtype=float)
    return (np.sum(aw**4, axis=-1) / fs) ** 0.25


def running_rms(weighted_acceleration, sampling_rate: float, integration_time: float = 1.0) -> np.ndarray:
    """Running r.m.s. a_w(t0) = {(1/tau) int_{t0-tau}^{t0} a_w(t)^2 dt}^(1/2), ISO 2631-1
    clause 6.3.1 (linear integration) [m/s^2].

    Parameters
    ----------
    weighted_acceleration : array_like
        a_w(t) [m/s^2], uniformly sampled, time along the last axis.
    sampling_rate : float
        [Hz].
    integration_time : float
        tau [s]; the standard recommends 1 s.  Rounded to a whole number of samples.

    Returns
    -------
    numpy.ndarray
        a_w(t0) [m/s^2], one value per full window inside the record, t0 = tau ... T (n - N + 1 values for n
        samples and N = round(tau fs) samples per window).
    """
    fs = positive("sampling_rate", sampling_rate, "Hz")
    tau = positive("integration_time", integration_time, "s")
    aw = np.asarray(weighted_acceleration, dtype=float)
    n_window = max(1, round(tau * fs))
    if aw.shape[-1] < n_window:
        raise ParameterError(
            f"record of {aw.shape[-1] / fs:g} s is shorter than integration_time = {tau:g} s; "
            "MTVV needs at least one full window")
    energy = np.cumsum(aw**2, axis=-1)
    energy = np.concatenate([np.zeros(aw.shape[:-1] + (1,)), energy], axis=-1)
    window_mean = (energy[..., n_window:] - energy[..., :-n_window]) / n_window
    return np.sqrt(np.maximum(window_mean, 0.0))


def maximum_transient_vibration_value(weighted_acceleration, sampling_rate: float,
                                      integration_time: float = 1.0) -> np.ndarray:
    """MTVV = max over t0 of the running r.m.s. a_w(t0), ISO 2631-1 clause 6.3.1 [m/s^2].

    Parameters
    ----------
    weighted_acceleration : array_like
        a_w(t) [m/s^2], uniformly sampled, time along the last axis.
    sampling_rate : float
        [Hz].
    integration_time : float
        tau [s], 1 s as the standard recommends.

    Returns
    -------
    ndarray
        MTVV, one per record [m/s^2].

    Notes
    -----
    MTVV >= a_w holds for stationary signals, not for every signal: with linear windows kept
    inside the record, energy near both ends is shared by fewer windows (three samples of
    squares 1, 0, 1 with two-sample windows give MTVV^2 = 0.5 < a_w^2 = 2/3).
    """
    return np.max(running_rms(weighted_acceleration, sampling_rate, integration_time), axis=-1)


def additional_methods_needed(weighted_rms_value: float, crest: float, mtvv: float, vdv: float,
                              duration: float) -> tuple[str, ...]:
    """Reasons ISO 2631-1 gives for adding the running r.m.s. or fourth-power method to the basic
    evaluation (clauses 6.2 and 6.3.3); empty when the basic method suffices.

    Parameters
    ----------
    weighted_rms_value : float
        a_w [m/s^2].
    crest : float
        Crest factor [-].
    mtvv : float
        MTVV [m/s^2].
    vdv : float
        VDV [m/s^1.75].
    duration : float
        Measurement duration T [s].

    Returns
    -------
    tuple of str
        One reason per criterion exceeded, e.g. ``"crest factor 9.80 > 9"``.

    Notes
    -----
    The reasons: crest factor > 9; MTVV / a_w > 1.5; VDV / (a_w T^(1/4)) > 1.75.  For a sine,
    MTVV / a_w = 1 and VDV / (a_w T^(1/4)) = sqrt(2) (3/8)^(1/4) = 1.107.
    """
    aw = positive("weighted_rms_value", weighted_rms_value, "m/s^2")
    t = positive("duration", duration, "s")
    reasons = []
    if crest > CREST_FACTOR_LIMIT:
        reasons.append(f"crest factor {crest:.2f} > {CREST_FACTOR_LIMIT:g}")
    if mtvv / aw > MTVV_RATIO_LIMIT:
        reasons.append(f"MTVV/a_w = {mtvv / aw:.2f} > {MTVV_RATIO_LIMIT:g}")
    if vdv / (aw * t**0.25) > VDV_RATIO_LIMIT:
        reasons.append(f"VDV/(a_w T^0.25) = {vdv / (aw * t**0.25):.2f} > {VDV_RATIO_LIMIT:g}")
    return tuple(reasons)


def comfort_reactions(vibration_value: float) -> tuple[str, ...]:
    """The likely reactions of ISO 2631-1 Annex C to a (weighted r.m.s. or vibration total)
    value [m/s^2], mildest first.

    Parameters
    ----------
    vibration_value : float
        a_w or the vibration total value a_v [m/s^2], >= 0.

    Returns
    -------
    tuple of str
        Every band containing the value.  The standard's bands overlap (0.5-0.63, 0.8-1.0,
        1.25-1.6 and 2.0-2.5 m/s^2 lie in two), so a value there gets both labels, e.g. 0.55 ->
        ("a little uncomfortable", "fairly uncomfortable").  "Less than 0.315" excludes 0.315;
        other band ends are inclusive; "greater than 2" includes 2.
    """
    a = in_range("vibration_value", vibration_value, "m/s^2", 0.0, math.inf)
    labels = []
    for label, low, high in COMFORT_REACTIONS:
        inside = a < high if low == 0.0 else low <= a <= high
        if inside:
            labels.append(label)
    return tuple(labels)


@dataclass(frozen=True)
class VibrationEvaluation:
    """The ISO 2631-1 evaluation of one weighted record.

    Attributes
    ----------
    weighting : str
        "Wk" or "Wd".
    weighted_rms : float
        a_w [m/s^2].
    crest_factor : float
        [-].
    vibration_dose_value : float
        VDV [m/s^1.75].
    maximum_transient_vibration_value : float
        MTVV with tau = ``integration_time`` [m/s^2].
    duration : float
        T [s].
    integration_time : float
        tau of the running r.m.s. [s].
    """

    weighting: str
    weighted_rms: float
    crest_factor: float
    vibration_dose_value: float
    maximum_transient_vibration_value: float
    duration: float
    integration_time: float

    @property
    def additional_methods(self) -> tuple[str, ...]:
        """Reasons to report VDV or MTVV as well (clause 6.3); empty if a_w suffices."""
        return additional_methods_needed(self.weighted_rms, self.crest_factor,
                                         self.maximum_transient_vibration_value,
                                         self.vibration_dose_value, self.duration)

    @property
    def comfort(self) -> tuple[str, ...]:
        """Annex C reactions to a_w (every overlapping band)."""
        return comfort_reactions(self.weighted_rms)


def evaluate_vibration(acceleration, sampling_rate: float, weighting: Weighting = WK,
                       integration_time: float = 1.0) -> VibrationEvaluation:
    """Weight one acceleration record and evaluate it by ISO 2631-1 clause 6.

    Parameters
    ----------
    acceleration : array_like
        1-D uniformly sampled acceleration [m/s^2], gravity removed.
    sampling_rate : float
        [Hz], >= 250 Hz.
    weighting : Weighting
        :data:`WK` (vertical) or :data:`WD` (horizontal).
    integration_time : float
        tau of the running r.m.s. for MTVV [s].

    Returns
    -------
    VibrationEvaluation
        a_w [m/s^2], crest factor [-], VDV [m/s^1.75] and MTVV [m/s^2] of the record.
    """
    a = np.asarray(acceleration, dtype=float)
    if a.ndim != 1:
        raise ParameterError(f"acceleration must be one record (1-D), got shape {a.shape}")
    aw = weight_acceleration(a, sampling_rate, weighting)
    fs = float(sampling_rate)
    rms = float(weighted_rms(aw))
    if rms == 0.0:
        raise ParameterError("the weighted acceleration is identically zero; nothing to evaluate")
    return VibrationEvaluation(
        weighting=weighting.name,
        weighted_rms=rms,
        crest_factor=float(crest_factor(aw)),
        vibration_dose_value=float(vibration_dose_value(aw, fs)),
        maximum_transient_vibration_value=float(maximum_transient_vibration_value(aw, fs, integration_time)),
        duration=a.size / fs,
        integration_time=float(integration_time),
    )
