"""Transmissibility of the quarter car: the gain from road displacement to body acceleration,
body jerk, suspension travel and dynamic tire load, against frequency (issue 16, part 2).

- Linear dampers (``passive_linear``, ``inerter_parallel``, ``inerter_series``, and semi-active
  laws with c_min = c_max) have an exact transfer function, :func:`closed_form`: the car's two
  equations of motion in the frequency domain with the damper branch's admittance Y(j omega)
  (F = Y V, the damper's own :meth:`~smoothride.dampers.base.BaseDamper.admittance`), solved in
  closed form.
- Nonlinear and switching dampers are estimated two ways: :func:`stepped_sine`, the fundamental's
  gain of a converged sine run at each frequency (the describing function, through
  :func:`smoothride.frequency.steady_state.sine_steady_state`), and :func:`random_road_estimate`,
  Welch's H1 = P_zy / P_zz on an ISO 8608 road, with the coherence.

Gains are per metre of road, SI: body acceleration [1/s^2], jerk [1/s^3], travel y - x [-] and
dynamic tire load Kt (z - y) [N/m].
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from smoothride.dampers import LinearDamper, OrificeDamper
from smoothride.design.equations import damper_energy_per_cycle
from smoothride.errors import ParameterError
from smoothride.frequency.equivalent import quarter_car_gains
from smoothride.frequency.steady_state import sine_steady_state
from smoothride.validation import positive
from smoothride.vehicles import QuarterCar

#: the outputs, by their JSON names, with their SI unit per metre of road
OUTPUTS = {"body_acceleration": "1/s^2", "body_jerk": "1/s^3", "travel": "m/m", "tire_load": "N/m"}
#: the simulated signal each output is estimated from
_SIGNALS = {"body_acceleration": "body_acceleration", "body_jerk": "body_jerk", "travel": "suspension_travel",
            "tire_load": "tire_load"}
#: the default band [Hz]
FREQUENCY_RANGE = (0.1, 30.0)
#: coherence above which the random-road estimate is trusted [-]
COHERENCE_THRESHOLD = 0.9


def default_frequencies(count: int = 40, band: tuple[float, float] = FREQUENCY_RANGE) -> np.ndarray:
    """``count`` frequencies spaced evenly in log over ``band`` [Hz].

    Parameters
    ----------
    count : int
        How many (at least 2).
    band : (float, float)
        Lowest and highest frequency [Hz].

    Returns
    -------
    ndarray
        The frequencies [Hz].
    """
    lo, hi = (positive("band", f, "Hz") for f in band)
    if hi <= lo or count < 2:
        raise ParameterError(f"band = ({lo:g}, {hi:g}) Hz must increase and count = {count} be >= 2")
    return np.geomspace(lo, hi, count)


def is_linear(car: QuarterCar) -> bool:
    """Whether ``car``'s transmissibility has a closed form (:func:`closed_form`).

    Parameters
    ----------
    car : QuarterCar
        The car.

    Returns
    -------
    bool
        True for a linear damper, an inerter layout, or a semi-active law with c_min = c_max on a
        tire that cannot lift.
    """
    return not car.tire_can_lift and car.damper.admittance(np.ones(1)) is not None


def closed_form(car: QuarterCar, frequency) -> dict[str, np.ndarray]:
    """Exact complex transmissibility of a car with a linear damper.

    Parameters
    ----------
    car : QuarterCar
        A car for which :func:`is_linear` holds.
    frequency : array_like
        f [Hz].

    Returns
    -------
    dict of str to ndarray
        :data:`OUTPUTS`' complex gains per metre of road, each the shape of ``frequency``
        [1/s^2, 1/s^3, m/m, N/m].

    Notes
    -----
    :func:`smoothride.frequency.equivalent.quarter_car_gains` with the damper branch's admittance
    Y (F = Y (y' - x')).
    """
    if not is_linear(car):
        raise ParameterError(f"the closed form needs a linear damper on a tire that cannot lift, got "
                             f"{type(car.damper).__name__}{' with tire_can_lift' if car.tire_can_lift else ''}")
    f = np.asarray(frequency, dtype=float)
    w = 2.0 * math.pi * f
    admittance = car.damper.admittance(w)
    assert admittance is not None  # is_linear(car), above
    return quarter_car_gains(car.sprung_mass, car.unsprung_mass, car.suspension_rate, car.tire_rate, admittance, w)


def equivalent_linear_damper(damper: OrificeDamper, amplitude: float, angular_frequency: float) -> LinearDamper:
    """The linear damper c that absorbs what ``damper`` (valve shut) does per cycle of a relative
    stroke d sin(omega t): c = E / (pi d^2 omega), E by eq. 2.13's integral.

    Parameters
    ----------
    damper : OrificeDamper
        The conventional damper (its compression factor over its rebound factor is R).
    amplitude : float
        Stroke amplitude d [m].
    angular_frequency : float
        omega [rad/s].

    Returns
    -------
    LinearDamper
        The equivalent damper.
    """
    d = positive("amplitude", amplitude, "m")
    w = positive("angular_frequency", angular_frequency, "rad/s")
    m = damper.orifice_ratio
    energy = damper.rebound_factor * damper_energy_per_cycle(
        damper.viscous_coefficient * m, damper.bernoulli_coefficient * m**2, d, w,
        damper.compression_factor / damper.rebound_factor)
    return LinearDamper(coefficient=float(energy / (math.pi * d**2 * w)))


def iso_road_velocity_psd(road_class: str, speed: float) -> float:
    """One-sided PSD of the velocity z' of an ISO 8608 road met at ``speed``, flat in frequency
    (waviness 2) [m^2/s^2 per Hz].

    Parameters
    ----------
    road_class : str
        "A" to "H".
    speed : float
        v [m/s].

    Returns
    -------
    float
        G_z'(f) = 4 pi^2 Gd(n0) n0^2 v [m^2/s^2 per Hz].
    """
    from smoothride.roads.iso8608 import REFERENCE_SPATIAL_FREQUENCY, class_reference_psd

    return 4.0 * math.pi**2 * class_reference_psd(road_class) * REFERENCE_SPATIAL_FREQUENCY**2 * speed


def iso_road_velocity(road_class: str, speed: float, band: tuple[float, float]) -> float:
    """R.m.s. road velocity of an ISO 8608 road met at ``speed`` over ``band`` [m/s].

    With waviness 2 the road's velocity PSD in time is flat (:func:`iso_road_velocity_psd`).

    Parameters
    ----------
    road_class : str
        "A" to "H".
    speed : float
        v [m/s].
    band : (float, float)
        f_low, f_high [Hz].

    Returns
    -------
    float
        The r.m.s. of z' over the band [m/s].
    """
    return math.sqrt(iso_road_velocity_psd(road_class, speed) * (band[1] - band[0]))


@dataclass(frozen=True)
class RandomRoadTest:
    """The ISO 8608 road of the random-road estimate, and how its record is cut.

    Parameters
    ----------
    road_class : str
        "A" to "H".
    speed : float
        Vehicle speed [m/s].
    segment : float or None
        Welch's segment length [s] (resolution 1/segment); ``None``: 10 / f_min, so that the
        gain hardly varies within a frequency bin at the lowest frequency.
    segments : int
        Record length in segments (Welch averages 2 segments - 1 of them, half overlapping).
    settle : float
        Time simulated and discarded before the record [s].
    seed : int
        The road's seed.
    """

    road_class: str = "C"
    speed: float = 20.0
    segment: float | None = None
    segments: int = 12
    settle: float = 10.0
    seed: int = 0

    def __post_init__(self) -> None:
        positive("speed", self.speed, "m/s")
        positive("settle", self.settle, "s")
        if self.segment is not None:
            positive("segment", self.segment, "s")
        if isinstance(self.segments, bool) or not isinstance(self.segments, int) or self.segments < 2:
            raise ParameterError(f"segments = {self.segments!r} must be a whole number >= 2")

    def segment_for(self, lowest_frequency: float) -> float:
        """The segment length used when the lowest frequency asked is ``lowest_frequency`` [s].

        Parameters
        ----------
        lowest_frequency : float
            f_min [Hz].

        Returns
        -------
        float
            ``segment``, or 10 / f_min [s].
        """
        return self.segment if self.segment is not None else 10.0 / lowest_frequency


def stepped_sine(car: QuarterCar, frequency, road_velocity: float, **options) -> dict[str, np.ndarray]:
    """Describing function of ``car``: the fundamental's gain of a converged sine run at each f.

    The road amplitude is d = V0 / omega, a constant road velocity amplitude V0 (an ISO 8608
    road's velocity spectrum is flat).

    Parameters
    ----------
    car : QuarterCar
        The car.
    frequency : array_like
        f [Hz].
    road_velocity : float
        V0 [m/s].
    **options
        ``tolerance``, ``min_cycles``, ``max_cycles`` of :func:`sine_steady_state`.

    Returns
    -------
    dict of str to ndarray
        :data:`OUTPUTS`' complex gains per metre of road [1/s^2, 1/s^3, m/m, N/m],
        ``converged`` (bool per frequency) and ``distortion``, the relative velocity's harmonic
        distortion in the measured cycle (:attr:`~smoothride.frequency.steady_state.SineResult.velocity_distortion`:
        what the describing function neglects) [-].
    """
    v0 = positive("road_velocity", road_velocity, "m/s")
    f = np.atleast_1d(np.asarray(frequency, dtype=float))
    out = {name: np.empty(f.shape, dtype=complex) for name in OUTPUTS}
    converged = np.empty(f.shape, dtype=bool)
    distortion = np.empty(f.shape)
    for i, fi in enumerate(f):
        w = 2.0 * math.pi * fi
        r = sine_steady_state(car, v0 / w, w, **options)
        for name, signal in _SIGNALS.items():
            out[name][i] = r.gain(signal)
        converged[i] = r.converged
        distortion[i] = r.velocity_distortion
    out["converged"] = converged
    out["distortion"] = distortion
    return out


def random_road_estimate(car: QuarterCar, frequency, test: RandomRoadTest = RandomRoadTest(),
                         band: tuple[float, float] | None = None) -> dict[str, np.ndarray]:
    """Welch's H1 = P_zy / P_zz from a simulated ISO 8608 road, at ``frequency`` (interpolated).

    Parameters
    ----------
    car : QuarterCar
        The car.
    frequency : array_like
        f [Hz].
    test : RandomRoadTest
        The road and the record.
    band : (float, float) or None
        Temporal band the road is generated over [Hz]; default half the lowest to 1.2 times the
        highest of ``frequency``.

    Returns
    -------
    dict of str to ndarray
        :data:`OUTPUTS`' complex gains per metre of road [1/s^2, 1/s^3, m/m, N/m],
        ``coherence`` of each, keyed ``coherence_<output>`` [-], and ``relative_velocity_rms``,
        the r.m.s. of y' - x' over the record (a 0-d array) [m/s].
    """
    from scipy import signal as sps

    from smoothride.roads import SampledProfile
    from smoothride.roads.iso8608 import road_profile
    from smoothride.simulation import simulate
    from smoothride.solvers import RK4

    f = np.atleast_1d(np.asarray(frequency, dtype=float))
    lo, hi = band if band is not None else (0.5 * f.min(), 1.2 * f.max())
    v = test.speed
    segment = test.segment_for(float(f.min()))
    total = test.settle + test.segments * segment
    spacing = v / (20.0 * hi)
    length = v * total + 2.0 * spacing
    # the profile must hold its longest wavelength
    length = max(length, 1.05 * v / lo)
    distance, height = road_profile(test.road_class, length, spacing, test.seed,
                                    spatial_frequency_range=(lo / v, hi / v))
    road = SampledProfile.from_distance(distance, height, v)
    solver = RK4()
    dt = solver.step_for(car)
    every = max(1, int(1.0 / (10.0 * hi * dt)))
    res = simulate(car, road, total, RK4(record_every=every))
    keep = res.time >= test.settle
    fs = 1.0 / (every * dt)
    # both signals differenced (pre-whitened: the road's velocity is white), which leaves H1 as
    # it is and keeps the steep displacement spectrum from leaking into the windowed segments
    z = np.diff(res["road_height"][keep])
    nper = round(segment * fs)
    out: dict[str, np.ndarray] = {}
    static = (car.sprung_mass + car.unsprung_mass) * car.gravity
    for name, sig in _SIGNALS.items():
        y = (res["tire_force"] - static) if name == "tire_load" else res[sig]
        y = np.diff(y[keep])
        fw, pzz = sps.welch(z, fs=fs, nperseg=nper)
        _, pzy = sps.csd(z, y, fs=fs, nperseg=nper)
        _, pyy = sps.welch(y, fs=fs, nperseg=nper)
        h = pzy / pzz
        coh = np.abs(pzy) ** 2 / (pzz * pyy)
        out[name] = np.interp(f, fw, h.real) + 1j * np.interp(f, fw, h.imag)
        out[f"coherence_{name}"] = np.interp(f, fw, coh)
    out["relative_velocity_rms"] = np.asarray(np.std(res["relative_velocity"][keep]))
    return out


#: what each estimate of a nonlinear damper is: two different linearisations
ESTIMATES = {
    "stepped_sine": "describing function: the fundamental's gain of the steady response to one sine at a time "
                    "(road velocity amplitude {road_velocity:.3g} m/s), a linearisation at that sine's amplitude, "
                    "which changes with frequency",
    "random_road": "best linear approximation (Welch's H1) at the level of an ISO 8608 class {road_class} road at "
                   "{speed:g} m/s (r.m.s. road velocity {road_rms:.3g} m/s): a linearisation at the road's r.m.s., "
                   "the same at every frequency",
}
#: the verdict on the two estimates of a nonlinear damper
VERDICT = ("The two estimates are different linearisations of a nonlinear damper; they must agree only where it "
           "is linear over its input (its linear limit, where both match the closed form within 2 %).")


@dataclass(frozen=True)
class Transmissibility:
    """The gains of one car over frequency, and how they were found.

    Attributes
    ----------
    frequency : ndarray
        f [Hz].
    gains : dict of str to ndarray
        |gain| of each of :data:`OUTPUTS` per metre of road [1/s^2, 1/s^3, m/m, N/m].
    method : str
        ``"closed_form"`` (linear damper) or ``"stepped_sine"`` (the describing function; the
        random-road estimate beside it).
    random_road : dict of str to ndarray
        |H1| of each output from the ISO 8608 road [1/s^2, 1/s^3, m/m, N/m] and its
        ``coherence_<output>`` [-]; empty for a linear damper.
    disagreement : float
        Largest relative difference of the two estimates over the frequencies where both apply
        (the sine converged, coherence >= :data:`COHERENCE_THRESHOLD`) [-]; NaN for a linear damper.
    converged : ndarray of bool
        Whether each stepped sine converged (all True for the closed form).
    estimates : dict of str to str
        For a nonlinear damper, which linearisation each estimate is (:data:`ESTIMATES`) and the
        ``verdict`` (:data:`VERDICT`, with the theory's numbers where there is one).
    theory : dict or None
        For a damper with a :func:`~smoothride.frequency.equivalent.quadratic_law`, each
        estimate's own theory: ``describing_function`` (``damping`` c_eq(f) [N s/m],
        ``velocity_amplitude`` V0(f) [m/s] and the |gains|) and ``statistical_linearization``
        (``damping`` [N s/m], ``velocity_rms`` [m/s] beside the random road's own
        ``simulated_velocity_rms`` [m/s], |gains|);
        ``predicted_disagreement``, the two theories' largest relative difference where both
        estimates apply, beside the measured ``disagreement``; ``stepped_sine_error`` and
        ``random_road_error``, each estimate's largest relative difference from its own theory
        there [-].  ``None`` otherwise.
    distortion : ndarray or None
        The stepped sine's relative-velocity harmonic distortion per frequency [-].
    """

    frequency: np.ndarray
    gains: dict
    method: str
    random_road: dict = field(default_factory=dict)
    disagreement: float = math.nan
    converged: np.ndarray | None = None
    estimates: dict = field(default_factory=dict)
    theory: dict | None = None
    distortion: np.ndarray | None = None

    def as_dict(self) -> dict:
        """The JSON form: gains per output as lists, the method, units and the random-road estimate.

        Returns
        -------
        dict
            ``body_acceleration``, ``body_jerk``, ``travel``, ``tire_load`` (lists, SI per metre
            of road), ``method``, ``units``, and for estimated dampers ``random_road``,
            ``disagreement``, ``converged``, ``distortion``, ``estimates`` and ``theory``.
        """
        doc: dict[str, Any] = {name: [float(g) for g in self.gains[name]] for name in OUTPUTS}
        doc["method"] = self.method
        doc["units"] = dict(OUTPUTS)
        if self.method != "closed_form":
            doc["random_road"] = {k: [float(g) for g in v] for k, v in self.random_road.items()}
            doc["disagreement"] = self.disagreement
            assert self.converged is not None  # every estimated record carries it (transmissibility())
            doc["converged"] = [bool(c) for c in self.converged]
            assert self.distortion is not None
            doc["distortion"] = [float(v) for v in self.distortion]
            doc["estimates"] = dict(self.estimates)
            doc["theory"] = _lists(self.theory)
        return doc


def _lists(value):
    """``value`` with its arrays as lists of floats (nested dicts kept)."""
    if isinstance(value, dict):
        return {k: _lists(v) for k, v in value.items()}
    if isinstance(value, np.ndarray):
        return [float(v) for v in value]
    return float(value) if isinstance(value, (float, np.floating)) else value


def _largest_difference(num: dict, den: dict, mask: dict) -> float:
    """Largest | |num| / |den| - 1 | over the outputs, each where its ``mask`` holds; NaN if nowhere."""
    worst = [float(np.max(np.abs(np.abs(num[k][m]) / np.abs(den[k][m]) - 1.0))) for k, m in mask.items() if np.any(m)]
    return max(worst) if worst else math.nan


def nonlinear_theory(car: QuarterCar, frequency, sine: dict, random_road: dict, mask: dict, road_velocity: float,
                     road_velocity_psd: float, band: tuple[float, float]) -> dict | None:
    """Each estimate of a quadratic damper against its own linearisation: the stepped sine
    against the describing function, Welch's H1 against the statistical linearisation.

    Parameters
    ----------
    car : QuarterCar
        The car.
    frequency : array_like
        f [Hz].
    sine : dict
        :func:`stepped_sine`'s result.
    random_road : dict
        :func:`random_road_estimate`'s result.
    mask : dict of str to ndarray of bool
        Per output, where both estimates apply.
    road_velocity : float
        The stepped sine's road velocity amplitude [m/s].
    road_velocity_psd : float
        The random road's velocity PSD [m^2/s^2 per Hz].
    band : (float, float)
        The random road's band [Hz].

    Returns
    -------
    dict or None
        As :attr:`Transmissibility.theory`; ``None`` for a damper without a quadratic law.
    """
    from smoothride.frequency.equivalent import (
        describing_function_equivalent,
        quadratic_law,
        statistical_linearization_equivalent,
    )

    if car.tire_can_lift or quadratic_law(car.damper) is None:
        return None
    df = describing_function_equivalent(car, frequency, road_velocity)
    sl = statistical_linearization_equivalent(car, frequency, road_velocity_psd, band)
    simulated = float(random_road["relative_velocity_rms"])
    return {
        "describing_function": {"damping": df.damping, "velocity_amplitude": df.velocity,
                                **{k: np.abs(df.gains[k]) for k in OUTPUTS}},
        "statistical_linearization": {"damping": sl.damping, "velocity_rms": sl.velocity,
                                      "simulated_velocity_rms": simulated,
                                      **{k: np.abs(sl.gains[k]) for k in OUTPUTS}},
        "predicted_disagreement": _largest_difference(sl.gains, df.gains, mask),
        "stepped_sine_error": _largest_difference(sine, df.gains, mask),
        "random_road_error": _largest_difference(random_road, sl.gains, mask),
    }


def transmissibility(car: QuarterCar, frequency, test: RandomRoadTest = RandomRoadTest(),
                     road_velocity: float | None = None) -> Transmissibility:
    """The transmissibility of ``car``: exact for a linear damper, else by stepped sine and
    random road, each beside its own linearisation's theory where there is one.

    Parameters
    ----------
    car : QuarterCar
        The car.
    frequency : array_like
        f [Hz].
    test : RandomRoadTest
        The random road of the estimate (nonlinear dampers).
    road_velocity : float or None
        V0 of the stepped sine [m/s]; default sqrt(2) times the random road's r.m.s. velocity
        over the band, so that both inputs carry the same r.m.s. road velocity.

    Returns
    -------
    Transmissibility
        Gains, method and, for a nonlinear damper, the random-road estimate, the two estimates'
        disagreement, what each is and, for a quadratic damper, the theory of each.
    """
    f = np.asarray(frequency, dtype=float)
    if is_linear(car):
        g = closed_form(car, f)
        return Transmissibility(f, {k: np.abs(v) for k, v in g.items()}, "closed_form",
                                converged=np.ones(f.shape, dtype=bool))
    band = (0.5 * f.min(), 1.2 * f.max())
    road_rms = iso_road_velocity(test.road_class, test.speed, band)
    if road_velocity is None:
        road_velocity = math.sqrt(2.0) * road_rms
    sine = stepped_sine(car, f, road_velocity)
    rand = random_road_estimate(car, f, test, band)
    both = sine["converged"].copy()
    mask = {name: both & (rand[f"coherence_{name}"] >= COHERENCE_THRESHOLD) for name in OUTPUTS}
    worst = _largest_difference(rand, sine, mask)
    theory = nonlinear_theory(car, f, sine, rand, mask, road_velocity,
                              iso_road_velocity_psd(test.road_class, test.speed), band)
    estimates = {k: v.format(road_velocity=road_velocity, road_class=test.road_class, speed=test.speed,
                             road_rms=road_rms) for k, v in ESTIMATES.items()}
    verdict = VERDICT
    if theory is not None:
        verdict += (f" Here they differ by up to {100 * worst:.1f} %, and the theories of the two linearisations "
                    f"(describing function and Gaussian statistical linearisation of the Bernoulli force) by "
                    f"{100 * theory['predicted_disagreement']:.1f} %; the stepped sine is within "
                    f"{100 * theory['stepped_sine_error']:.1f} % of its describing function, the random road within "
                    f"{100 * theory['random_road_error']:.1f} % of its statistical linearisation.")
    else:
        verdict += " This damper has no closed-form linearisation here (valve, switching law or friction)."
    estimates["verdict"] = verdict
    return Transmissibility(
        f, {k: np.abs(sine[k]) for k in OUTPUTS}, "stepped_sine",
        random_road={k: (np.abs(v) if not k.startswith("coherence") else v) for k, v in rand.items()
                     if k != "relative_velocity_rms"},
        disagreement=worst if np.any(both) else math.nan, converged=sine["converged"], estimates=estimates,
        theory=theory, distortion=sine["distortion"])


def default_cars() -> dict[str, QuarterCar]:
    """The dampers ``smoothride transmissibility`` compares by default: the thesis's shocks #1-#3
    and a ``passive_linear`` damper equivalent to #3 at the body frequency.

    The equivalent absorbs what #3 does per cycle of a 1 in relative stroke at omega_1
    (:func:`equivalent_linear_damper`).

    Returns
    -------
    dict of str to QuarterCar
        The cars, by name.
    """
    from smoothride.thesis.presets import thesis_car, thesis_shock
    from smoothride.units import INCH

    cars = {f"shock #{n}": thesis_car(n) for n in (1, 2, 3)}
    car3 = cars["shock #3"]
    cars["linear equivalent of #3"] = car3.with_damper(
        equivalent_linear_damper(thesis_shock(3), INCH, car3.body_frequency))
    return cars


def transmissibility_document(cars: dict[str, QuarterCar], frequency, test: RandomRoadTest = RandomRoadTest(),
                              progress=None) -> tuple[dict, dict[str, Transmissibility]]:
    """Every car's :func:`transmissibility`, and the JSON document of ``smoothride transmissibility``.

    Parameters
    ----------
    cars : dict of str to QuarterCar
        The cars, by damper name.
    frequency : array_like
        f [Hz].
    test : RandomRoadTest
        The random road of the estimates.
    progress : callable or None
        Called with each damper's name once it is done.

    Returns
    -------
    doc : dict
        ``frequency_hz``, ``dampers`` ({name: :meth:`Transmissibility.as_dict`}), ``units`` and
        ``random_road`` (its class, speed [m/s], segment [s] and seed).
    results : dict of str to Transmissibility
        The results, by name.
    """
    f = np.asarray(frequency, dtype=float)
    results = {}
    for name, car in cars.items():
        results[name] = transmissibility(car, f, test)
        if progress is not None:
            progress(name)
    doc = {"frequency_hz": [float(v) for v in f],
           "dampers": {name: r.as_dict() for name, r in results.items()},
           "units": dict(OUTPUTS),
           "random_road": {"road_class": test.road_class, "speed": test.speed,
                           "segment": test.segment_for(float(f.min())), "segments": test.segments,
                           "seed": test.seed}}
    return doc, results
