"""Chapter II and Appendix C: the medium car's step and sine responses, Figures 5-10 and 28."""

from __future__ import annotations

import math
import time
from dataclasses import replace

import numpy as np

from smoothride.dampers import InertialValveDamper
from smoothride.design import equations as eq
from smoothride.design.closed_form import closed_form_step, first_jerk_peak
from smoothride.design.procedure import retune_valve
from smoothride.figures import finish, pyplot
from smoothride.frequency import SineResult, sine_steady_state
from smoothride.frequency.steady_state import MAX_CYCLES, TOLERANCE
from smoothride.reproduce.base import (
    Section,
    at_least,
    at_most,
    exactly,
    more_than,
    plus_minus,
    printed_digits,
    read_off_figure,
    stated_range,
)
from smoothride.roads import Step
from smoothride.simulation import simulate, simulate_batch
from smoothride.solvers import RK4
from smoothride.thesis.presets import thesis_car
from smoothride.units import INCH

#: the default of every valve-frequency sweep in the report (Fig. 10, its fine sweep, the best-frequency
#: search, eq. 2.14's check): the valve varied as the thesis's program varies it
PROGRAM_CONVENTION = ("the thesis program's convention (Appendix F): valve spring K = 1.0 lb/in held, "
                      "M = K/omega_n^2, the text's f_v = 0.00001 lb s^2/in^2, zeta = 0.25, r_max = A2/omega_n^2")
#: the variant shown beside it
FIXED_MASS_CONVENTION = ("fixed mass: valve M = 0.000237 lb s^2/in held, K = M omega_n^2, the text's "
                         "f_v = 0.00001 lb s^2/in^2, zeta = 0.25, r_max = A2/omega_n^2")
#: ``keep`` of :func:`~smoothride.design.procedure.retune_valve` for each convention
CONVENTIONS = {"spring": PROGRAM_CONVENTION, "mass": FIXED_MASS_CONVENTION}


def retuned_valve_car(natural_frequency: float, area_ratio: float | None = None, orifice_area: float | None = None,
                      keep: str = "spring"):
    """Shock #1 with its valve re-tuned the way the thesis's program sizes it (zeta = 0.25,
    r_max = A2/omega_n^2 for the 1-inch design step, Av_max = ratio x Ac), keeping its spring
    (the program's convention, the default) or its mass.

    Parameters
    ----------
    natural_frequency : float
        The valve's omega_n [rad/s].
    area_ratio : float or None
        Av_max / Ac [-]; ``None`` keeps shock #1's.
    orifice_area : float or None
        Fixed orifice area Ac [m^2]; ``None`` keeps shock #1's.
    keep : {"spring", "mass"}
        What the valve keeps as omega_n changes: its spring K = 1.0 lb/in (:data:`PROGRAM_CONVENTION`)
        or its mass M = 0.000237 lb s^2/in (:data:`FIXED_MASS_CONVENTION`).

    Returns
    -------
    QuarterCar
        The thesis's medium car with the re-tuned shock #1.
    """
    car = thesis_car(1)
    if orifice_area is not None:
        damper = car.damper
        assert isinstance(damper, InertialValveDamper)
        car = car.with_damper(replace(damper, orifice=replace(damper.orifice, orifice_area=orifice_area)))
    return retune_valve(car, natural_frequency, area_ratio=area_ratio, keep=keep)  # type: ignore[arg-type]


def figures_5_6(quick: bool = False) -> Section:
    """Step responses of shocks #1-#3 and the claimed reductions of jerk and acceleration.

    Parameters
    ----------
    quick : bool
        Coarser grids and fewer cases, for a fast check (the verdicts may differ).

    Returns
    -------
    Section
        Its claim, findings, numbers, tables, figures and verdict.
    """
    sec = Section("fig5_6", "Figures 5-6: unit step, shocks #1-#3",
                  "For a unit step the inertial valve (#1) transmits far less jerk and acceleration than the "
                  "conventional #2: 'approximately a 360 per cent reduction in jerk and a 250 per cent reduction "
                  "in acceleration' (Chapter III); all three allow about 50 % overshoot.")
    res = {n: simulate(thesis_car(n), Step(INCH), 1.3, label=f"shock #{n}") for n in (1, 2, 3)}
    s = {n: r.summary() for n, r in res.items()}
    plt = pyplot()
    fig, axes = plt.subplots(2, 2, figsize=(10, 6), sharex=True)
    for (signal, unit, ax) in zip(("body_displacement", "body_velocity", "body_acceleration", "body_jerk"),
                                  ("in", "in/s", "in/s^2", "in/s^3"), axes.ravel()):
        for r in res.values():
            ax.plot(r.time, r[signal] / INCH, label=r.label)
        ax.set_ylabel(f"{signal.replace('_', ' ')} [{unit}]")
        ax.grid(True, alpha=0.3)
    axes[0, 0].legend()
    for ax in axes[1]:
        ax.set_xlabel("time [s]")
    sec.figures["fig5_6_step.png"] = finish(fig)
    jr = s[2].max_jerk / s[1].max_jerk
    ar = s[2].max_acceleration / s[1].max_acceleration
    sec.tables["fig5_6_step.csv"] = (
        ["shock", "overshoot [%]", "max acceleration [in/s^2]", "max jerk [in/s^3]", "min jerk [in/s^3]"],
        [[n, round(s[n].overshoot_percent, 2), round(s[n].max_acceleration / INCH, 1),
          round(s[n].max_jerk / INCH, 0), round(s[n].min_jerk / INCH, 0)] for n in (1, 2, 3)])
    sec.numbers = {
        "jerk_ratio_2_over_1": {"thesis": 3.6, "ours": jr, "unit": ""},
        "acceleration_ratio_2_over_1": {"thesis": 2.5, "ours": ar, "unit": ""},
        **{f"overshoot_shock{n}": {"thesis": 50.0, "ours": s[n].overshoot_percent, "unit": "%"} for n in (1, 2, 3)},
    }
    sec.findings = [
        f"Overshoot: #1 {s[1].overshoot_percent:.1f} %, #2 {s[2].overshoot_percent:.1f} %, #3 "
        f"{s[3].overshoot_percent:.1f} % (thesis: all about 50 %).",
        f"Peak jerk #2/#1 = {jr:.2f} and peak acceleration #2/#1 = {ar:.2f}. A reduction of more than 100 % is "
        f"impossible, so the thesis's '360 per cent' and '250 per cent' must be #2's peaks as a percentage of #1's "
        f"(3.6x and 2.5x); read so, we find {jr * 100:.0f} % and {ar * 100:.0f} % "
        f"(as reductions relative to #2: {(1 - 1 / jr) * 100:.0f} % less jerk, {(1 - 1 / ar) * 100:.0f} % less "
        f"acceleration).",
    ]
    program = simulate(thesis_car(1, program_flow=True), Step(INCH), 1.3).summary().max_valve_opening_fraction
    opening = s[1].max_valve_opening_fraction
    sec.numbers["valve_opening_fraction"] = {"thesis": "0.75-0.85", "ours": opening, "program_flow": program}
    sec.findings.append(
        f"The valve of #1 opens {opening:.0%} of its travel on the design step ({program:.0%} with the program's flow "
        f"force, 200x stronger in rebound); the thesis says 'only approximately 75 to 85 per cent'. Not reproduced: "
        f"plausibly because the wheel's acceleration (A2 at the step) decays within a quarter of the wheel's 0.1 s "
        f"period, sooner than the 65 rad/s valve, itself near the wheel frequency, can open fully.")
    for n in (1, 2, 3):
        sec.check(f"Shock #{n} allows a 50 per cent overshoot on the unit step", s[n].overshoot_percent, "%",
                  plus_minus(50.0, 1.5, "'50 per cent (+/- 1 1/2 per cent)', the band of its 50 % designs, Figure 9"))
    reading = ("a reduction above 100 % is impossible, so the percentage is read as #2's peak as a percentage of "
               "#1's; 'approximately' rounds it to the tens of per cent")
    sec.check("'Approximately a 360 per cent reduction in jerk' (Chapter III): #2's peak step jerk as a percentage "
              "of #1's", jr * 100.0, "%", printed_digits(360.0, 2, reading))
    sec.check("'A 250 per cent reduction in acceleration': #2's peak step acceleration as a percentage of #1's",
              ar * 100.0, "%", printed_digits(250.0, 2, reading))
    sec.check("'The valve is only opened approximately 75 to 85 per cent of the maximum by the step input' "
              "(shock #1, the text's f_v)", opening * 100.0, "% of r_max",
              stated_range(75.0, 85.0, "'approximately 75 to 85 per cent'"))
    return sec


def figures_7_8(quick: bool = False) -> Section:
    """Sine sweep of shocks #1 and #3: maxima, mean body displacement and energy per cycle over
    the forcing frequency, each at its steady state (a convergence test), and the cause of the
    body's sink at high frequency.

    Parameters
    ----------
    quick : bool
        Coarser grids and fewer cases, for a fast check (the verdicts may differ).

    Returns
    -------
    Section
        Its claim, findings, numbers, tables, figures and verdict.
    """
    sec = Section("fig7_8", "Figures 7-8: sine input z = sin(omega t), shocks #1 and #3",
                  "At low frequency #1 and #3 hardly differ; above about 18 rad/s the valve opens and #1 gives less "
                  "jerk and acceleration, while absorbing more energy than #3.")
    omegas = np.array([3, 6, 10, 14, 18, 22, 30, 40, 60] if quick else [2, 3, 4, 5, 6, 8, 10, 12, 14, 16, 18, 20, 22,
                                                                         25, 30, 35, 40, 50, 60], dtype=float)
    rows = []
    data: dict[int, list[SineResult]] = {1: [], 3: []}
    for w in omegas:
        for n in (1, 3):
            data[n].append(sine_steady_state(thesis_car(n), INCH, float(w), warn=False))
    lbf_in = 4.4482216152605 * INCH
    for i, w in enumerate(omegas):
        a, b = data[1][i], data[3][i]
        rows.append([w, a.max_displacement / INCH, b.max_displacement / INCH, a.max_acceleration / INCH,
                     b.max_acceleration / INCH, a.max_jerk / INCH, b.max_jerk / INCH, a.energy_per_cycle / lbf_in,
                     b.energy_per_cycle / lbf_in, a.max_valve_opening_fraction, a.mean_displacement / INCH,
                     b.mean_displacement / INCH, a.cycles, b.cycles])
    sec.tables["fig7_8_sine.csv"] = (
        ["omega [rad/s]", "#1 max x [in]", "#3 max x [in]", "#1 max acc [in/s^2]", "#3 max acc [in/s^2]",
         "#1 max jerk [in/s^3]", "#3 max jerk [in/s^3]", "#1 energy/cycle [lb in]", "#3 energy/cycle [lb in]",
         "#1 valve opening [fraction of r_max]", "#1 mean x [in]", "#3 mean x [in]", "#1 cycles to steady state",
         "#3 cycles to steady state"],
        [[f"{v:.4g}" for v in r] for r in rows])
    arr = np.array(rows)
    plt = pyplot()
    fig, axes = plt.subplots(2, 2, figsize=(10, 6), sharex=True)
    for ax, (c1, c3, label) in zip(axes.ravel(), ((1, 2, "max |x| (solid), mean x (dashed) [in]"),
                                                   (3, 4, "max acceleration [in/s^2]"),
                                                   (5, 6, "max jerk [in/s^3]"), (7, 8, "energy per cycle [lb in]"))):
        ax.plot(arr[:, 0], arr[:, c1], "o-", label="#1 inertial valve")
        ax.plot(arr[:, 0], arr[:, c3], "s-", label="#3 conventional")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[0, 0].plot(arr[:, 0], arr[:, 10], "o--", color="C0")
    axes[0, 0].plot(arr[:, 0], arr[:, 11], "s--", color="C1")
    axes[0, 0].legend()
    for ax in axes[1]:
        ax.set_xlabel("forcing frequency [rad/s]")
    sec.figures["fig7_8_sine.png"] = finish(fig)

    def band(c1, c3):
        """The contiguous band of forcing frequencies around 18 rad/s where #1 is below #3."""
        better = arr[:, c1] < arr[:, c3]
        k = int(np.argmin(np.abs(omegas - 18.0)))
        if not better[k]:
            return math.nan, math.nan
        lo = hi = k
        while lo > 0 and better[lo - 1]:
            lo -= 1
        while hi < len(omegas) - 1 and better[hi + 1]:
            hi += 1
        return float(omegas[lo]), float(omegas[hi])

    jerk_band, acc_band = band(5, 6), band(3, 4)
    low = omegas <= 6
    low_diff = float(np.max(np.abs(arr[low, 5] / arr[low, 6] - 1)) * 100)
    more_energy = omegas[arr[:, 7] >= arr[:, 8]]
    top = float(omegas[-1])
    sink = sink_explanation(top)
    unsteady = [f"#{n} at {r.angular_frequency:g} rad/s" for n in (1, 3) for r in data[n] if not r.converged]
    sec.numbers = {"jerk_lower_from": {"thesis": 18.0, "ours": jerk_band[0], "unit": "rad/s"},
                   "jerk_lower_up_to": {"ours": jerk_band[1], "unit": "rad/s"},
                   "acceleration_lower_from": {"thesis": 18.0, "ours": acc_band[0], "unit": "rad/s"},
                   "acceleration_lower_up_to": {"ours": acc_band[1], "unit": "rad/s"},
                   "low_frequency_jerk_difference": {"ours": low_diff, "unit": "%"},
                   "share_of_frequencies_where_1_absorbs_more": {
                       "ours": 100.0 * more_energy.size / omegas.size, "unit": "%"},
                   "mean_displacement_shock1_top": {"ours": sink["valve"] / INCH, "unit": "in", "omega": top},
                   "mean_displacement_shock3_top": {"ours": data[3][-1].mean_displacement / INCH, "unit": "in",
                                                    "omega": top},
                   "mean_displacement_valve_locked_top": {"ours": sink["locked"] / INCH, "unit": "in", "omega": top},
                   "mean_damper_force_over_k_shock1_top": {"ours": sink["force_over_k"] / INCH, "unit": "in",
                                                           "omega": top},
                   "steady_state_tolerance": {"ours": TOLERANCE, "unit": ""},
                   "sines_not_converged": {"ours": len(unsteady), "unit": ""}}
    sec.findings = [
        f"Every sine is measured on its last cycle once amplitude, mean and peaks of displacement, acceleration and "
        f"jerk and the energy per cycle change by less than {TOLERANCE:g} (relative) from one cycle to the next "
        f"(at least 12 cycles; #1 needs up to {int(arr[:, 12].max())} at high frequency, where 8 cycles from rest "
        f"left the body still sinking)"
        + (f"; not converged in {MAX_CYCLES} cycles: {', '.join(unsteady)}." if unsteady else "."),
        f"Up to 6 rad/s the two differ in peak jerk by at most {low_diff:.1f} %.",
        f"#1 has less jerk than #3 from {jerk_band[0]:g} to {jerk_band[1]:g} rad/s and less acceleration from "
        f"{acc_band[0]:g} to {acc_band[1]:g} rad/s (thesis: less of both above about 18 rad/s). Above that band "
        f"(up to {top:g} rad/s) the valve reaches its open stop (opening fraction column) and #1's jerk exceeds #3's.",
        f"#1 absorbs at least as much energy per cycle as #3 only at {', '.join(f'{w:g}' for w in more_energy)} rad/s; "
        f"the thesis found #1 absorbing more. Not reproduced with the text's valve parameters.",
        f"At high frequency the body sinks below its static position, a finding the thesis does not report: at "
        f"{top:g} rad/s by {-sink['valve'] / INCH:.2f} in with #1 and {-data[3][-1].mean_displacement / INCH:.2f} in "
        f"with #3. The cause is rectification by an asymmetric damper: over a steady cycle the body's acceleration "
        f"averages zero, so k (mean x - mean y) equals the mean damper force, and the tire keeps the wheel's mean at "
        f"the road's (mean y = {sink['wheel'] / INCH:.1e} in). The valve opens only in compression, on part of the "
        f"cycle, so #1 pushes up less than it pulls down: its mean force is {sink['force']:.0f} N, and "
        f"mean F / k = {sink['force_over_k'] / INCH:.3f} in against the body's {sink['valve'] / INCH:.3f} in. With "
        f"the valve locked shut (#1's symmetric orifice alone) the body stays at {sink['locked'] / INCH:.4f} in; #3 "
        f"sinks by its halved compression force.",
    ]
    sec.check(f"'The difference between the two shock absorbers is very small for low values of the forcing "
              f"frequency': the largest difference of their peak jerks up to 6 rad/s (about the body's "
              f"{thesis_car(1).body_frequency:.1f} rad/s), read as under 10 % (no number printed)",
              low_diff, "%", at_most(10.0, "'very small' read as under 10 %; the thesis prints no number"))
    above = omegas >= 20.0
    n_above = int(np.sum(above))

    def share(mask):
        return 100.0 * float(np.sum(mask & above)) / n_above

    every = "'for sinusoidal inputs of frequencies greater than approximately 18 rad/sec' (Chapter IV): every one"
    sec.check(f"#1 gives less peak jerk than #3 at forcing frequencies above about 18 rad/s: the share of our "
              f"{n_above} frequencies from 20 to {top:g} rad/s where it does", share(arr[:, 5] < arr[:, 6]), "%",
              at_least(100.0, every))
    sec.check(f"#1 gives less peak acceleration than #3 above about 18 rad/s: the share of our {n_above} "
              f"frequencies from 20 to {top:g} rad/s where it does", share(arr[:, 3] < arr[:, 4]), "%",
              at_least(100.0, every))
    sec.check(f"'Even though the inertial valve shock absorber allowed lower values of acceleration and jerk, it "
              f"absorbed more energy': the share of our {n_above} frequencies from 20 to {top:g} rad/s (where the "
              f"valve works) at which #1 absorbs at least as much energy per cycle as #3",
              share(arr[:, 7] >= arr[:, 8]), "%", at_least(100.0, "the text names no frequency it fails at"))
    return sec


def sink_explanation(angular_frequency: float, amplitude: float = INCH) -> dict[str, float]:
    """Why shock #1's body sinks on a fast sine: the mean damper force against the mean
    displacement, with the valve working and locked shut.

    Over a steady cycle the mean of m1 x'' is zero, so eq. 2.1 gives k (mean x - mean y) =
    mean F; with a tire that cannot lift mean y = mean z = 0.

    Parameters
    ----------
    angular_frequency : float
        omega [rad/s].
    amplitude : float
        Road amplitude d [m].

    Returns
    -------
    dict of str to float
        ``valve``: mean body displacement of #1 [m]; ``wheel``: its mean wheel displacement [m];
        ``force``: its mean damper force [N]; ``force_over_k``: that over k [m]; ``locked``: the
        mean body displacement with the valve locked shut (#1's orifice alone) [m].
    """
    car = thesis_car(1)
    assert isinstance(car.damper, InertialValveDamper)
    valve = sine_steady_state(car, amplitude, angular_frequency, warn=False)
    locked = sine_steady_state(car.with_damper(car.damper.orifice), amplitude, angular_frequency, warn=False)
    return {"valve": valve.mean_displacement, "wheel": valve.mean_wheel_displacement,
            "force": valve.mean_damper_force, "force_over_k": valve.mean_damper_force / car.suspension_rate,
            "locked": locked.mean_displacement}


def _overshoot_tuned_area(ratio: float, wn: float, target: float = 50.0) -> float:
    """The fixed area Ac that gives ``target`` % step overshoot at Av_max/Ac = ratio."""
    from scipy.optimize import brentq

    def miss(ac_in2):
        car = retuned_valve_car(wn, ratio, ac_in2 * INCH**2)
        return simulate(car, Step(INCH), 1.3).summary().overshoot_percent - target

    return brentq(miss, 0.004, 0.06, xtol=1e-6) * INCH**2


def figure_9(quick: bool = False) -> Section:
    """Peak step jerk against Av_max/Ac at 50 % overshoot (Ac re-tuned for each ratio).

    Parameters
    ----------
    quick : bool
        Coarser grids and fewer cases, for a fast check (the verdicts may differ).

    Returns
    -------
    Section
        Its claim, findings, numbers, tables, figures and verdict.
    """
    sec = Section("fig9", "Figure 9: maximum jerk against Av_max/Ac at 50 % overshoot",
                  "At 50 % (+/- 1.5 %) overshoot the maximum step jerk falls with Av_max/Ac but is not substantially "
                  "reduced beyond about 2.5, the ratio the design procedure adopts.")
    ratios = [0.5, 1.5, 2.5, 4.0] if quick else [0.25, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 5.0, 6.0]
    shock1 = thesis_car(1).damper
    assert isinstance(shock1, InertialValveDamper)
    wn = shock1.valve.natural_frequency
    rows = []
    for ratio in ratios:
        ac = _overshoot_tuned_area(ratio, wn)
        s = simulate(retuned_valve_car(wn, ratio, ac), Step(INCH), 1.3).summary()
        rows.append([ratio, ac / INCH**2, s.overshoot_percent, s.max_jerk / INCH])
    arr = np.array(rows)
    drop = -np.diff(arr[:, 3]) / arr[:-1, 3] / np.diff(arr[:, 0]) * 100  # % jerk reduction per unit ratio
    flat = next((float(arr[i, 0]) for i in range(len(drop)) if np.all(drop[i:] < 5.0)), math.nan)
    at = {float(r[0]): r[3] for r in rows}
    sec.tables["fig9.csv"] = (["Av_max/Ac", "Ac [in^2]", "overshoot [%]", "max jerk [in/s^3]"],
                              [[f"{v:.4g}" for v in r] for r in rows])
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6, 3.6))
    ax.plot(arr[:, 0], arr[:, 3], "o-")
    ax.axvline(2.5, color="k", lw=0.8, ls="--")
    ax.set_xlabel("Av_max / Ac")
    ax.set_ylabel("max step jerk [in/s^3]")
    ax.set_title(f"50 % overshoot, omega_n = {wn:.0f} rad/s")
    ax.grid(True, alpha=0.3)
    sec.figures["fig9.png"] = finish(fig)
    sec.numbers = {"flattening_ratio": {"thesis": 2.5, "ours": flat, "unit": ""}}
    beyond = (1 - at[max(at)] / at[2.5]) * 100 if 2.5 in at else math.nan
    sec.findings = [f"Past Av_max/Ac = {flat:g} each further unit of ratio cuts peak jerk by less than 5 %; from 2.5 "
                    f"to {max(at):g} it falls a further {beyond:.1f} % (thesis: no substantial reduction past 2.5)."]
    upto = arr[arr[:, 0] <= 2.5]
    sec.check("Figure 9's maximum jerk falls as Av_max/Ac rises to 2.5", bool(np.all(np.diff(upto[:, 3]) < 0)), "",
              exactly(True, "the text: jerk 'is not substantially reduced after' 2.5, so it is before"))
    sec.check("'The value of jerk is not substantially reduced after the ratio of the areas reaches approximately "
              "2.5': the ratio past which each further unit cuts peak jerk by less than 5 % (our reading of "
              "'substantially')", flat, "",
              read_off_figure(2.5, 0.5, "Figure 9", "the knee of its curve; the figure is missing from our copy, "
                              "so to half a unit of ratio, our sweep's spacing"))
    return sec


def figure_10(quick: bool = False) -> Section:
    """Jerk-time curves at 20, 60, 120 rad/s and the best valve frequency by a fine sweep, in the
    thesis program's convention (:data:`PROGRAM_CONVENTION`) with the fixed-mass variant beside it.

    Parameters
    ----------
    quick : bool
        Coarser grids and fewer cases, for a fast check (the verdicts may differ).

    Returns
    -------
    Section
        Its claim, findings, numbers, tables, figures and verdict.
    """
    from smoothride.design.closed_form import valve_too_fast

    sec = Section("fig10", "Figure 10: jerk-time curves for valve natural frequencies 20, 60 and 120 rad/s",
                  "Too slow a valve (20 rad/s) gives a high first jerk peak, too fast (120 rad/s) a high second "
                  "peak; 60 rad/s is best.", convention=PROGRAM_CONVENTION)
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7, 3.6))
    peaks: dict[str, dict[float, tuple[float, float]]] = {"spring": {}, "mass": {}}
    for i, wn in enumerate((20.0, 60.0, 120.0)):
        for keep, style in (("spring", "-"), ("mass", ":")):
            r = simulate(retuned_valve_car(wn, keep=keep), Step(INCH), 0.2, RK4(dt=2e-5))
            shown = r.time <= 0.15
            ax.plot(r.time[shown], r["body_jerk"][shown] / INCH, style, color=f"C{i}",
                    label=f"{wn:g} rad/s" + (", fixed mass" if keep == "mass" else ""))
            peaks[keep][wn] = (first_jerk_peak(r.time, r["body_jerk"]).value / INCH,
                               float(np.max(r["body_jerk"]) / INCH))
    ax.set_xlabel("time [s]")
    ax.set_ylabel("jerk [in/s^3]")
    ax.legend(fontsize=8)
    ax.grid(True, alpha=0.3)
    sec.figures["fig10_jerk.png"] = finish(fig)
    sec.captions["fig10_jerk.png"] = (f"Figure 10, unit step: jerk against time. Solid: {PROGRAM_CONVENTION}. "
                                      f"Dotted: {FIXED_MASS_CONVENTION}.")
    grid = np.arange(20.0, 160.1, 10.0 if quick else 2.5)
    summaries = simulate_batch([retuned_valve_car(float(w), keep=keep) for keep in ("spring", "mass") for w in grid],
                               Step(INCH), 1.3)
    jerks_all = np.array([s.max_jerk for s in summaries]).reshape(2, grid.size) / INCH
    jerks, jerks_mass = jerks_all
    best, best_mass = (float(grid[int(np.argmin(j))]) for j in jerks_all)
    car = thesis_car(1)
    assert isinstance(car.damper, InertialValveDamper)
    poly = float(eq.valve_natural_frequency(car.damper.piston_area / car.damper.orifice.orifice_area,
                                            car.wheel_frequency))
    fig, ax = plt.subplots(figsize=(6, 3.4))
    ax.plot(grid, jerks, ".-", label="fixed spring (the program's)")
    ax.plot(grid, jerks_mass, ":", color="C1", label="fixed mass")
    ax.axvline(poly, color="k", ls="--", lw=0.8, label=f"eq. 2.14: {poly:.1f} rad/s")
    ax.set_xlabel("valve natural frequency [rad/s]")
    ax.set_ylabel("max step jerk [in/s^3]")
    ax.legend(fontsize=8)
    ax.grid(True, alpha=0.3)
    sec.figures["fig10_sweep.png"] = finish(fig)
    sec.captions["fig10_sweep.png"] = (f"Peak step jerk against the valve's natural frequency. Solid: "
                                       f"{PROGRAM_CONVENTION}. Dotted: {FIXED_MASS_CONVENTION}.")
    sec.tables["fig10_sweep.csv"] = (["omega_n [rad/s]", "max jerk [in/s^3]", "max jerk, fixed mass [in/s^3]"],
                                     [[f"{w:g}", f"{j:.1f}", f"{m:.1f}"] for w, j, m in zip(grid, jerks, jerks_mass)])
    not_fast = [float(w) for w in grid
                if not valve_too_fast(*_jerk_history(retuned_valve_car(float(w))))] if not quick else []
    rule_best = max(not_fast) if not_fast else math.nan
    spring, mass = peaks["spring"], peaks["mass"]
    apart = (mass[120.0][1] / spring[120.0][1] - 1.0) * 100.0
    wn0 = car.damper.valve.natural_frequency
    # the one difference per unit valve mass is f_v/M: the fixed-mass valve with f_v scaled by (omega_n/omega_n0)^2
    # is the fixed-spring valve's twin; shown by running it
    massive = retuned_valve_car(120.0, keep="mass")
    v = massive.damper.valve
    scaled = massive.with_damper(replace(massive.damper, valve=replace(
        v, flow_coefficient=v.flow_coefficient * (120.0 / wn0) ** 2)))
    twin = float(np.max(simulate(scaled, Step(INCH), 0.2, RK4(dt=2e-5))["body_jerk"]) / INCH)
    sec.numbers = {"convention": PROGRAM_CONVENTION,
                   "best_valve_frequency": {"thesis": 60.0, "ours": best, "unit": "rad/s"},
                   "eq_2_14_valve_frequency": {"ours": poly, "unit": "rad/s"},
                   **{f"max_jerk_{int(w)}": {"ours": spring[w][1], "unit": "in/s^3"} for w in spring},
                   **{f"first_jerk_peak_{int(w)}": {"ours": spring[w][0], "unit": "in/s^3"} for w in spring},
                   "best_by_too_fast_rule": {"ours": rule_best, "unit": "rad/s"},
                   "fixed_mass": {"convention": FIXED_MASS_CONVENTION,
                                  "best_valve_frequency": {"ours": best_mass, "unit": "rad/s"},
                                  **{f"max_jerk_{int(w)}": {"ours": mass[w][1], "unit": "in/s^3"} for w in mass}},
                   "max_jerk_120_fixed_mass_over_fixed_spring": {"ours": apart, "unit": "%"},
                   "max_jerk_120_fixed_mass_flow_scaled": {"ours": twin, "unit": "in/s^3"}}
    sec.findings = [
        f"Convention (the default of every valve-frequency sweep in this report): {PROGRAM_CONVENTION}. Beside it, "
        f"dotted: {FIXED_MASS_CONVENTION}. At the preset's {wn0:.1f} rad/s the two are the same valve.",
        "Peak step jerk (first peak / overall maximum) [in/s^3], program's convention: " + ", ".join(
            f"{w:g} rad/s: {p[0]:.0f} / {p[1]:.0f}" for w, p in spring.items()) + "; fixed mass: " + ", ".join(
            f"{w:g} rad/s: {p[0]:.0f} / {p[1]:.0f}" for w, p in mass.items()) + ".",
        f"Why they differ: per unit valve mass the two valves' equations differ only in the flow force's f_v/M "
        f"(damping 2 zeta omega_n, preload g and travel A2/omega_n^2 are the same), which with the spring held is "
        f"(omega_n/{wn0:.1f})^2 times the fixed-mass one: {(120.0 / wn0) ** 2:.2f} times at 120 rad/s, "
        f"{(20.0 / wn0) ** 2:.2f} at 20. The stronger "
        f"velocity-squared force holds back the fast valve's opening and lowers its second jerk peak: at 120 rad/s "
        f"the fixed-mass valve's peak is {apart:+.1f} % above the fixed spring's; the fixed-mass valve with f_v scaled "
        f"by (120/{wn0:.1f})^2 gives {twin:.0f} in/s^3 against {spring[120.0][1]:.0f}. At 20 rad/s the flow force is "
        f"small against the valve's inertia ('much smaller than the inertial force'): the peaks differ by "
        f"{(mass[20.0][1] / spring[20.0][1] - 1.0) * 100.0:+.2f} %.",
        f"The fine sweep puts the lowest peak jerk at {best:g} rad/s ({best_mass:g} with the mass held); eq. 2.14 "
        f"gives {poly:.1f} rad/s for this car (thesis: 60 rad/s best of 20, 60, 120). Above it the second peak takes "
        f"over and the maximum jumps.",
        f"The thesis's too-fast rule (jerk must turn negative after the first peak for half its width) passes up to "
        f"{rule_best:g} rad/s: choosing the fastest valve that passes it gives {rule_best:g} rad/s.",
    ]
    three = min(spring, key=lambda w: spring[w][1])
    sec.check("'An intermediate value (60 rad/sec) will give the best results': the one of 20, 60 and 120 rad/s "
              "with the lowest peak step jerk", three, "rad/s", exactly(60.0, "the best of Figure 10's three valves"))
    sec.check("'When the natural frequency is too low (20 rad/sec) ... a high first peak of jerk occurs': 20 rad/s's "
              "first jerk peak over 60 rad/s's", spring[20.0][0] / spring[60.0][0], "",
              more_than(1.0, "'high': higher than the best valve's"))
    sec.check("'If the natural frequency is too high (120 rad/sec), the valve will ... cause a high second peak of "
              "jerk': 120 rad/s's peak jerk, after its first peak, over 60 rad/s's peak",
              spring[120.0][1] / spring[60.0][1] if spring[120.0][1] > spring[120.0][0] else math.nan, "",
              more_than(1.0, "'high': higher than the best valve's; no value if the maximum is the first peak"))
    return sec


def _jerk_history(car):
    r = simulate(car, Step(INCH), 0.15, RK4(dt=2e-5))
    return r.time, r["body_jerk"]


def figure_28(quick: bool = False) -> Section:
    """The closed form of Appendix C against the full solution, and its speed.

    Parameters
    ----------
    quick : bool
        Coarser grids and fewer cases, for a fast check (the verdicts may differ).

    Returns
    -------
    Section
        Its claim, findings, numbers, tables, figures and verdict.
    """
    sec = Section("fig28", "Figure 28: closed-form against full solution",
                  "The closed form follows the full solution for about 0.035 s, deviating most at 20 rad/s, and is "
                  "about 20 times faster than Runge-Kutta.",
                  convention=FIXED_MASS_CONVENTION + " (both solutions of the same valve: the comparison does not "
                                                    "depend on the convention)")
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7, 3.6))
    t = np.linspace(0.0, 0.035, 3501)
    errs = {}
    for wn in (20.0, 60.0):
        car = retuned_valve_car(wn, keep="mass")
        full = simulate(car, Step(INCH), 0.035, RK4(dt=1e-5))
        closed = closed_form_step(car, INCH, full.time)
        ax.plot(full.time, full["body_jerk"] / INCH, label=f"full, {wn:g} rad/s")
        ax.plot(full.time, closed.body_jerk / INCH, "--", label=f"closed form, {wn:g} rad/s")
        pf, pc = first_jerk_peak(full.time, full["body_jerk"]).value, first_jerk_peak(full.time, closed.body_jerk).value
        errs[wn] = ((pc / pf - 1) * 100, float(np.max(np.abs(closed.body_jerk - full["body_jerk"])) / pf * 100))
    ax.set_xlabel("time [s]")
    ax.set_ylabel("jerk [in/s^3]")
    ax.legend(fontsize=8)
    ax.grid(True, alpha=0.3)
    sec.figures["fig28.png"] = finish(fig)
    rows = []
    deviation = {}
    for wn in (20.0, 40.0, 60.0, 80.0, 100.0, 120.0):
        car = retuned_valve_car(wn, keep="mass")
        full = simulate(car, Step(INCH), 0.035, RK4(dt=1e-5))
        closed = closed_form_step(car, INCH, full.time)
        peak_full = first_jerk_peak(full.time, full["body_jerk"])
        peak_closed = first_jerk_peak(full.time, closed.body_jerk)
        deviation[wn] = float(np.max(np.abs(closed.body_jerk - full["body_jerk"]))) / peak_full.value * 100
        rows.append([f"{wn:g}", f"{peak_full.value / INCH:.0f}", f"{peak_full.time * 1e3:.2f}",
                     f"{peak_closed.value / INCH:.0f}", f"{peak_closed.time * 1e3:.2f}",
                     f"{(peak_closed.value / peak_full.value - 1) * 100:+.2f}", f"{deviation[wn]:.1f}"])
    sec.tables["fig28_first_peak.csv"] = (
        ["omega_n [rad/s]", "full: first jerk peak [in/s^3]", "at [ms]", "closed form [in/s^3]", "at [ms]",
         "error [%]", "largest deviation over 0.035 s [% of first peak]"], rows)
    car = retuned_valve_car(60.0, keep="mass")
    n = 5 if quick else 20
    t0 = time.perf_counter()
    for _ in range(n):
        closed_form_step(car, INCH, t)
    t_closed = (time.perf_counter() - t0) / n
    t0 = time.perf_counter()
    for _ in range(n):
        simulate(car, Step(INCH), 0.035, RK4(dt=1e-5))
    t_full = (time.perf_counter() - t0) / n
    ratio = t_full / t_closed
    sec.numbers = {"speed_ratio": {"thesis": 20.0, "ours": ratio, "unit": ""},
                   **{f"first_peak_error_{int(w)}": {"ours": e[0], "unit": "%"} for w, e in errs.items()},
                   **{f"max_deviation_{int(w)}": {"ours": e[1], "unit": "% of first peak"} for w, e in errs.items()}}
    worst = max(abs(float(r[5])) for r in rows)
    sec.numbers["worst_first_peak_error_20_to_120"] = {"ours": worst, "unit": "%"}
    sec.findings = [
        f"From 20 to 120 rad/s the closed form's first jerk peak is within {worst:.2f} % of the full solution "
        "(table fig28_first_peak.csv).",
        "First jerk peak, closed form against full: " + ", ".join(f"{w:g} rad/s {e[0]:+.2f} %" for w, e in errs.items())
        + "; largest deviation over 0.035 s: "
        + ", ".join(f"{w:g} rad/s {e[1]:.0f} % of the peak" for w, e in errs.items())
        + ". The larger deviation at 20 rad/s comes after the peak; the wheel's Taylor series fail past about 20 ms.",
        "Largest deviation over 0.035 s, 20 to 120 rad/s [% of the first peak]: " + ", ".join(
            f"{w:g} rad/s {d:.0f}" for w, d in deviation.items()) + ". Judged over the whole 0.035 s, the fastest "
        "valves deviate most; the thesis's 'greatest deviation at 20 rad/sec' holds against the valves near the "
        "design's (40 to 80 rad/s), not against 100 and 120 rad/s (which its Figure 28 did not show).",
        f"Speed: the closed form is {ratio:.1f}x faster than our compiled RK4 on the same 3501 samples "
        f"(thesis: about 20x against its ALGOL Runge-Kutta); against RK4 at its default step the gain vanishes.",
    ]
    sec.check("'The Runge-Kutta method took approximately 20 times more calculating time than the closed-form "
              "solution': our compiled RK4 (1e-5 s steps) over the closed form, 0.035 s of the step at 60 rad/s",
              ratio, "", printed_digits(20.0, 1, "'approximately 20': one significant digit, the widest reading"))
    sec.check("'The closed-form solution of jerk for the valve having a natural frequency of 20 rad/sec showed the "
              "greatest deviation ... of all the combinations of parameters that were tried': the valve, of our "
              "20 to 120 rad/s, whose closed-form jerk deviates most over 0.035 s",
              max(deviation, key=lambda w: deviation[w]), "rad/s",
              exactly(20.0, "the worst of the valves tried"))
    return sec
