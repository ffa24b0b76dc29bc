"""Steady-state response to a sinusoidal road, z = d sin(omega t), by a convergence test
(Chapter II, Figures 7-8; the stepped sine of :mod:`smoothride.frequency.transmissibility`).

The one routine every sine of the package goes through.  The car is integrated with the
fixed-step RK4 at a step that divides the forcing period exactly, one cycle after another from
the last cycle's state, until the cycle's measures (amplitude, mean and peaks of the body's
displacement, acceleration and jerk, and the damper's energy per cycle) change by less than a
relative ``tolerance`` from one cycle to the next (over three consecutive pairs of cycles, and
the geometric tail of those changes below it too); the last cycle is then measured.  Past
``max_cycles`` the result says it did not converge (and a :class:`NotConvergedWarning` is
issued).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np

from smoothride.errors import ParameterError, SolverError
from smoothride.kernel import layout as L
from smoothride.roads import Sine
from smoothride.solvers import RK4
from smoothride.solvers.packing import initial_state, pack
from smoothride.validation import positive
from smoothride.vehicles import QuarterCar

#: relative change between consecutive cycles below which the response is steady [-]
TOLERANCE = 1e-4
#: cycles always simulated before the test may stop [-]
MIN_CYCLES = 12
#: cycles after which the routine gives up and reports non-convergence [-]
MAX_CYCLES = 400
#: consecutive pairs of cycles that must all differ by less than the tolerance [-]: one pair can
#: fall on a turning point of a transient that oscillates over several cycles (a body mode well
#: below the forcing frequency)
STEADY_PAIRS = 3
#: fewest integration steps per forcing period [-]
STEPS_PER_CYCLE = 200

#: the signals whose fundamental (first harmonic) each result keeps
FUNDAMENTAL_SIGNALS = ("road_height", "body_displacement", "body_acceleration", "body_jerk", "suspension_travel",
                       "tire_load", "damper_force")


class NotConvergedWarning(UserWarning):
    """A sine run reached its cap before its cycles stopped changing."""


@dataclass(frozen=True)
class SineResult:
    """The measured last cycle of a sine run, and how steady it was.

    Attributes
    ----------
    angular_frequency : float
        omega [rad/s].
    amplitude : float
        Road amplitude d [m].
    max_displacement, max_acceleration, max_jerk : float
        Largest |x| [m], |x''| [m/s^2], |x'''| [m/s^3] of the body in the last cycle (peaks
        refined between samples by a parabola through the three samples around them).
    mean_displacement : float
        Mean body displacement over the last cycle, from static equilibrium [m]; negative: the
        body rides below it.
    displacement_amplitude : float
        Half the body's peak-to-peak displacement in the last cycle [m].
    mean_wheel_displacement : float
        Mean wheel displacement over the last cycle [m].
    mean_damper_force : float
        Mean damper force on the body over the last cycle, upward positive [N].
    energy_per_cycle : float
        Energy the damper absorbed in the last cycle [J].
    max_valve_opening_fraction : float
        Largest r / r_max in the last cycle [-]; NaN without a valve.
    velocity_distortion : float
        Harmonic distortion of the relative velocity y' - x' in the last cycle
        (:func:`harmonic_distortion`): what a describing function neglects [-].
    fundamentals : dict of str to complex
        The first harmonic c of each of :data:`FUNDAMENTAL_SIGNALS` over the last cycle, the
        signal being about Re(c exp(i omega t)) [its SI unit: m, m/s^2, m/s^3, N]; ``tire_load``
        is the tire force's (compression positive; the static load has no harmonic).
    cycles : int
        Cycles simulated; the last is the one measured [-].
    converged : bool
        Whether the last two cycles differed by less than the tolerance.
    relative_change : float
        The largest relative change of any measure between the last two cycles [-].
    remaining_change : float
        What the following cycles would still change were the changes to keep falling as
        they did (:func:`remaining_change`) [-].
    step : float
        The integration step, an integer fraction of the period [s].
    last_cycle : Response
        The time histories of the measured cycle.
    """

    angular_frequency: float
    amplitude: float
    max_displacement: float
    max_acceleration: float
    max_jerk: float
    mean_displacement: float
    displacement_amplitude: float
    mean_wheel_displacement: float
    mean_damper_force: float
    energy_per_cycle: float
    max_valve_opening_fraction: float
    velocity_distortion: float
    fundamentals: dict = field(repr=False)
    cycles: int
    converged: bool
    relative_change: float
    remaining_change: float
    step: float
    last_cycle: object = field(repr=False, compare=False)

    def gain(self, signal: str) -> complex:
        """The describing function of ``signal``: its fundamental over the road's (complex).

        Parameters
        ----------
        signal : str
            One of :data:`FUNDAMENTAL_SIGNALS`.

        Returns
        -------
        complex
            Fundamental of ``signal`` divided by the road's, per metre of road [SI unit of the
            signal per m].
        """
        if signal not in self.fundamentals:
            raise ParameterError(f"signal = {signal!r} must be one of {', '.join(FUNDAMENTAL_SIGNALS)}")
        return self.fundamentals[signal] / self.fundamentals["road_height"]


def _peak(y: np.ndarray, sign: float) -> float:
    """The largest of ``sign * y`` (times ``sign``), refined by the parabola through the
    largest sample and its neighbours when it is an interior maximum."""
    z = sign * y
    i = int(np.argmax(z))
    best = float(z[i])
    if 0 < i < z.size - 1:
        a, b, c = float(z[i - 1]), best, float(z[i + 1])
        curvature = a - 2.0 * b + c
        if curvature < 0.0:
            best = b - 0.125 * (c - a) ** 2 / curvature
    return sign * best


def _cycle_measures(x, acc, jerk, energy) -> np.ndarray:
    """Max, min and mean of x, x'', x''' over one cycle's n + 1 samples, and the energy absorbed."""
    row = []
    for y in (x, acc, jerk):
        row += [_peak(y, 1.0), _peak(y, -1.0), float(np.mean(y[:-1]))]
    row.append(float(energy[-1] - energy[0]))
    return np.array(row)


def relative_change(previous: np.ndarray, current: np.ndarray) -> float:
    """The largest relative change between two cycles' measures (:func:`_cycle_measures` rows).

    For each of x, x'', x''': the amplitude's change relative to the amplitude, the mean's and
    each peak's change relative to the peak |.|; the energy's relative to the energy.

    Parameters
    ----------
    previous, current : ndarray
        The measures of two consecutive cycles [m, m/s^2, m/s^3 and J, entry by entry].

    Returns
    -------
    float
        The largest of the relative changes [-] (0 where a measure and its change are both 0).
    """
    changes = []
    for k in (0, 3, 6):
        hi0, lo0, mean0 = previous[k:k + 3]
        hi1, lo1, mean1 = current[k:k + 3]
        amp0, amp1 = 0.5 * (hi0 - lo0), 0.5 * (hi1 - lo1)
        peak = max(abs(hi1), abs(lo1))
        changes += [_ratio(amp1 - amp0, amp1), _ratio(mean1 - mean0, peak), _ratio(hi1 - hi0, peak),
                    _ratio(lo1 - lo0, peak)]
    changes.append(_ratio(current[9] - previous[9], current[9]))
    return max(changes)


def _ratio(change: float, scale: float) -> float:
    if change == 0.0:
        return 0.0
    return abs(change) / abs(scale) if scale != 0.0 else math.inf


def _resumable(p: np.ndarray) -> bool:
    """Whether the kernel resumes this damper exactly from a recorded state: it restarts a
    switching semi-active damper's actuator at c_min (:func:`smoothride.kernel.events.initial_modes`),
    so such a damper is rerun from rest instead."""
    return not (p[L.P_KIND] == L.DAMPER_SEMI_ACTIVE and p[L.P_CMIN] != p[L.P_CMAX])


def sine_steady_state(car: QuarterCar, amplitude: float, angular_frequency: float, *,
                      tolerance: float = TOLERANCE, min_cycles: int = MIN_CYCLES, max_cycles: int = MAX_CYCLES,
                      solver: RK4 | None = None, warn: bool = True) -> SineResult:
    """Run ``car`` on z = d sin(omega t) from rest until steady, and measure the last cycle.

    Parameters
    ----------
    car : QuarterCar
        The car.
    amplitude : float
        Road amplitude d [m].
    angular_frequency : float
        omega [rad/s].
    tolerance : float
        Largest relative change between consecutive cycles of a steady response
        (:func:`relative_change`) [-].
    min_cycles : int
        Cycles always simulated (at least 2).
    max_cycles : int
        Cycles after which the run stops unconverged.
    solver : RK4, optional
        Its step (or the car's default) is capped at 1/200 of the period and shortened to
        divide the period exactly.
    warn : bool
        Issue a :class:`NotConvergedWarning` when the cap is reached.

    Returns
    -------
    SineResult
        The last cycle's measures and fundamentals, the cycles run, and whether they converged.

    Notes
    -----
    Converged: each of the last :data:`STEADY_PAIRS` cycles differs from the one before by less
    than ``tolerance``, and so does the geometric tail of the changes (:func:`remaining_change`), at or after
    ``min_cycles``.  The kernel resumes each cycle from the last one's state (valves and energy included), so
    the cycles are those of one continuous run; only a switching semi-active damper, whose
    actuator the kernel restarts at c_min, is rerun from rest over ever more cycles.
    """
    from smoothride.kernel.model import concepts_of, outputs
    from smoothride.kernel.rk4 import integrate
    from smoothride.response import build_response
    from smoothride.solvers.notice import announce_compiling

    w = positive("angular_frequency", angular_frequency, "rad/s")
    d = positive("amplitude", amplitude, "m")
    positive("tolerance", tolerance, "-")
    if isinstance(min_cycles, bool) or not isinstance(min_cycles, int) or min_cycles < 2:
        raise ParameterError(f"min_cycles = {min_cycles!r} must be a whole number >= 2")
    if isinstance(max_cycles, bool) or not isinstance(max_cycles, int) or max_cycles < min_cycles:
        raise ParameterError(f"max_cycles = {max_cycles!r} must be a whole number >= min_cycles = {min_cycles}")
    announce_compiling()
    period = 2.0 * math.pi / w
    solver = solver or RK4()
    n = max(STEPS_PER_CYCLE, math.ceil(period / solver.step_for(car) - 1e-9))
    dt = period / n
    road = Sine.from_angular(d, w)
    p, rt, rz = pack(car, road)
    resumable = _resumable(p)

    def run(s0, first_cycle, cycles):
        times, states, modes = integrate(s0, p, rt, rz, first_cycle * period, dt, cycles * n, 1, concepts_of(p))
        if not np.all(np.isfinite(states[-1])):
            raise SolverError(f"the sine at omega = {w:g} rad/s became non-finite by t = {times[-1]:.6g} s with "
                              f"dt = {dt:.3g} s; try a smaller step (solver=RK4(dt=...))")
        return times, states, modes

    measures: list[np.ndarray] = []
    records = None
    s = initial_state(None)
    done, change, remaining, converged = 0, math.inf, math.inf, False
    recent: list[float] = []
    chunk = min_cycles
    while True:
        chunk = min(chunk, max_cycles - done)
        if resumable:
            times, states, modes = run(s, done, chunk)
            start = done
        else:  # from rest again, over every cycle so far and the new ones
            times, states, modes = run(initial_state(None), 0, done + chunk)
            times, states, modes = times[done * n:], states[done * n:], modes[done * n:]
            start = done
        out = outputs(times, states, modes, p, rt, rz, concepts_of(p))
        stop = None
        for j in range(chunk):
            sl = slice(j * n, (j + 1) * n + 1)
            measures.append(_cycle_measures(states[sl, L.S_X], out[sl, L.O_ACC_BODY], out[sl, L.O_JERK],
                                            states[sl, L.S_E]))
            cycle = start + j + 1
            if cycle >= 2:
                previous, change = change, relative_change(measures[-2], measures[-1])
                remaining = remaining_change(previous, change)
                recent = (recent + [change])[-STEADY_PAIRS:]
            if cycle >= min_cycles and max(recent) < tolerance and remaining < tolerance:
                converged, stop = True, j
                break
        last = chunk - 1 if stop is None else stop
        records = (times[last * n:(last + 1) * n + 1], states[last * n:(last + 1) * n + 1],
                   modes[last * n:(last + 1) * n + 1], out[last * n:(last + 1) * n + 1])
        done = start + last + 1
        s = states[-1].copy()
        if converged or done >= max_cycles:
            break
        chunk = max(1, done // 4)
    if not converged and warn:
        warnings.warn(f"the sine at omega = {w:g} rad/s (d = {d:g} m) did not reach a steady state in {done} cycles: "
                      f"the last cycle still changed by {change:.2g} (relative), more than {tolerance:g}; its "
                      f"numbers are those of cycle {done}", NotConvergedWarning, stacklevel=2)
    times, states, modes, out = records
    response = build_response(times, states, modes, p, rt, rz, label=f"sine {w:g} rad/s, cycle {done}",
                              info={"solver": "rk4", "dt": dt}, final_road_height=0.0, sample_interval=dt)
    return _measure(car, d, w, response, out, measures[-1], done, converged, change, remaining, dt)


def harmonic_distortion(cycle) -> float:
    """Harmonic distortion of one period of a signal: the r.m.s. of its harmonics 2, 3, ... over
    its fundamental's amplitude.

    Parameters
    ----------
    cycle : array_like
        One period, evenly sampled, the last sample (the period's end) left out [any unit].

    Returns
    -------
    float
        sqrt(sum_{k >= 2} |c_k|^2) / |c_1| [-], c_k the k-th Fourier coefficient (the mean left
        out); 0 for a pure sine.
    """
    c = np.abs(np.fft.rfft(np.asarray(cycle, dtype=float)))
    if c.size < 3 or c[1] == 0.0:
        raise ParameterError("the cycle needs at least 4 samples and a nonzero fundamental")
    return float(math.sqrt(np.sum(c[2:] ** 2)) / c[1])


def remaining_change(previous: float, change: float) -> float:
    """What the cycles after this one would still change, if the changes keep falling
    geometrically: change rho / (1 - rho), rho = change / previous [-].

    A transient that decays slowly per cycle (a body mode well below the forcing frequency)
    changes each cycle little while still far from steady; this tail catches it.  Changes down
    at rounding (below 1e-9) have no tail to speak of.

    Parameters
    ----------
    previous, change : float
        The relative changes of the last two pairs of cycles [-].

    Returns
    -------
    float
        The estimated remaining change [-]; inf when the changes do not fall.
    """
    if change < 1e-9:
        return change
    if not previous > change:
        return math.inf
    rho = change / previous
    return change * rho / (1.0 - rho)


def _measure(car, d, w, response, out, row, cycles, converged, change, remaining, dt) -> SineResult:
    """The :class:`SineResult` of the measured cycle ``response`` (``out``: its kernel outputs)."""
    t = response.time
    phase = np.exp(-1j * w * t[:-1])
    signals = {
        "road_height": out[:, L.O_ROAD],
        "body_displacement": response["body_displacement"],
        "body_acceleration": out[:, L.O_ACC_BODY],
        "body_jerk": out[:, L.O_JERK],
        "suspension_travel": response["suspension_travel"],
        "tire_load": out[:, L.O_TIRE],  # total; its static part is no harmonic
        "damper_force": out[:, L.O_FORCE],
    }
    fundamentals = {name: complex(2.0 * np.mean(y[:-1] * phase)) for name, y in signals.items()}
    fraction = math.nan
    if "valve_opening" in response.signals:
        fraction = float(np.max(response["valve_opening"]) / car.damper.valve.max_opening)
    x = response["body_displacement"]
    return SineResult(
        angular_frequency=w,
        amplitude=d,
        max_displacement=max(abs(row[0]), abs(row[1])),
        max_acceleration=max(abs(row[3]), abs(row[4])),
        max_jerk=max(abs(row[6]), abs(row[7])),
        mean_displacement=float(np.mean(x[:-1])),
        displacement_amplitude=0.5 * (row[0] - row[1]),
        mean_wheel_displacement=float(np.mean(response["wheel_displacement"][:-1])),
        mean_damper_force=float(np.mean(out[:-1, L.O_FORCE])),
        energy_per_cycle=float(row[9]),
        max_valve_opening_fraction=fraction,
        velocity_distortion=harmonic_distortion(response["relative_velocity"][:-1]),
        fundamentals=fundamentals,
        cycles=cycles,
        converged=converged,
        relative_change=change,
        remaining_change=remaining,
        step=dt,
        last_cycle=response,
    )
