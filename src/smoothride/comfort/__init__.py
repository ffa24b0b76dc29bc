"""Ride comfort on measured or simulated motion: pure, vectorised functions of SI arrays.

Modules
-------
``iso2631``
    ISO 2631-1:1997 weightings Wk (vertical) and Wd (horizontal) from Annex A's transfer
    function: :func:`weighting_magnitude` (|H(f)|, Table 3's factors), :func:`weight_acceleration`
    (causal bilinear IIR run at >= 4 kHz; input >= 250 Hz), :func:`weighted_rms` (a_w),
    :func:`crest_factor`, :func:`vibration_dose_value` (VDV), :func:`running_rms` and
    :func:`maximum_transient_vibration_value` (MTVV, 1 s linear integration),
    :func:`additional_methods_needed` (crest > 9, MTVV/a_w > 1.5, VDV/(a_w T^0.25) > 1.75),
    :func:`comfort_reactions` (Annex C; overlapping bands give both labels) and
    :func:`evaluate_vibration`, all of it at once.
``jerk``
    :func:`peak_jerk`, :func:`rms_jerk`, :func:`jerk_spectrum` (Welch PSD) and
    :func:`jerk_from_acceleration` (Savitzky-Golay derivative, 0.05 s window, order 3: flat to
    1 % up to 9.5 Hz, -3 dB at 24.5 Hz), with its exact gain and white-noise gain.
``indices``
    The thesis's Chapter I indices for sinusoidal motion: :func:`jacklin_liddell_index`,
    :func:`janeway_index` and :func:`janeway_limit_ratio`, :func:`sperling_index` (the printed
    formula read as a tenth root), :func:`sperling_index_as_printed`, :func:`sperling_ride_index`
    (Sperling's Wz), and :func:`compare_comfort_indices`, Chapter I's observation that they rank
    the same motions differently.
``jerk_meter``
    Appendix A's seismic jerk meter: :class:`JerkMeter` with the presets
    :data:`THESIS_JERK_METER` (643 rad/s, 4 %) and :data:`RECOMMENDED_JERK_METER` (20 %), its
    closed-form response and error, a time-domain reading (``lsim``), the 14.2 rad/s calibration
    low-pass, and the slider-crank calibration's exact jerk.
``cams``
    Appendix B's parabolic and cycloidal rise-return cams and the cycloidal cam's maxima
    (Table 5).

Example
-------
>>> import numpy as np
>>> from smoothride.comfort import evaluate_vibration
>>> fs = 500.0
>>> t = np.arange(0.0, 60.0, 1.0 / fs)
>>> result = evaluate_vibration(0.5 * np.sin(2 * np.pi * 5.0 * t), fs)
>>> round(result.weighted_rms, 3), result.comfort, result.additional_methods
(0.367, ('a little uncomfortable',), ())
"""

from smoothride.comfort.cams import (
    CamMotion,
    cycloidal_cam_maxima,
    cycloidal_rise_return,
    parabolic_rise_return,
)
from smoothride.comfort.indices import (
    ComfortIndexComparison,
    compare_comfort_indices,
    jacklin_liddell_index,
    janeway_index,
    janeway_limit_ratio,
    sperling_frequency_factor,
    sperling_index,
    sperling_index_as_printed,
    sperling_ride_index,
)
from smoothride.comfort.iso2631 import (
    VibrationEvaluation,
    additional_methods_needed,
    comfort_reactions,
    crest_factor,
    evaluate_vibration,
    maximum_transient_vibration_value,
    running_rms,
    vibration_dose_value,
    weight_acceleration,
    weighted_rms,
    weighting_magnitude,
    weighting_response,
    weighting_zpk,
)
from smoothride.comfort.jerk import (
    jerk_from_acceleration,
    jerk_spectrum,
    peak_jerk,
    rms_jerk,
    savgol_derivative_gain,
    savgol_noise_gain,
)
from smoothride.comfort.jerk_meter import (
    RECOMMENDED_JERK_METER,
    THESIS_JERK_METER,
    JerkMeter,
    jerk_meter_amplitude_error,
    jerk_meter_reading,
    jerk_meter_response,
    low_pass_response,
    slider_crank_jerk,
    slider_crank_peak_jerk,
    slider_crank_position,
)
from smoothride.weighting import WD, WK, Weighting

__all__ = [
    "RECOMMENDED_JERK_METER", "THESIS_JERK_METER", "WD", "WK",
    "CamMotion", "ComfortIndexComparison", "JerkMeter", "VibrationEvaluation", "Weighting",
    "additional_methods_needed", "comfort_reactions", "compare_comfort_indices", "crest_factor",
    "cycloidal_cam_maxima", "cycloidal_rise_return", "evaluate_vibration", "jacklin_liddell_index",
    "janeway_index", "janeway_limit_ratio", "jerk_from_acceleration", "jerk_meter_amplitude_error",
    "jerk_meter_reading", "jerk_meter_response", "jerk_spectrum", "low_pass_response",
    "maximum_transient_vibration_value", "parabolic_rise_return", "peak_jerk", "rms_jerk",
    "running_rms", "savgol_derivative_gain", "savgol_noise_gain", "slider_crank_jerk",
    "slider_crank_peak_jerk", "slider_crank_position", "sperling_frequency_factor",
    "sperling_index", "sperling_index_as_printed", "sperling_ride_index",
    "vibration_dose_value", "weight_acceleration", "weighted_rms", "weighting_magnitude",
    "weighting_response", "weighting_zpk",
]
