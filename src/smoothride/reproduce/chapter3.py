"""Chapter III (the lab rig, Tables 1-2, Figures 13-14), eq. 2.14's accuracy, and what is not
yet reproduced (the half car of Appendix D, Table 4)."""

from __future__ import annotations

import math
import warnings
from dataclasses import replace

import numpy as np

from smoothride.dampers import InertialValveDamper
from smoothride.design import equations as eq
from smoothride.design.procedure import retune_valve
from smoothride.figures import finish, pyplot
from smoothride.reproduce.base import Section, at_least, at_most, more_than, printed_digits
from smoothride.roads import Step
from smoothride.simulation import simulate_batch
from smoothride.solvers.packing import damper_force
from smoothride.thesis import lab
from smoothride.thesis.data import VISCOSITY_REYN
from smoothride.thesis.presets import thesis_car
from smoothride.units import INCH, POUND_FORCE

_LB_S2_IN = POUND_FORCE / INCH


def tables_1_2(quick: bool = False) -> Section:
    """Every row of Tables 1 and 2 simulated beside the measured values.

    Parameters
    ----------
    quick : bool
        Coarser grids and fewer cases, for a fast check (the verdicts may differ).

    Returns
    -------
    Section
        Its claim, findings, numbers, tables, figures and verdict.
    """
    sec = Section("table1_2", "Tables 1-2: the lab rig on the ramp, conventional and inertial valve",
                  "The computer solution agrees reasonably with the lab; with 18 holes and SAE 10W oil (damping like "
                  "real cars') the valve gave 29 % less jerk and 19 % less acceleration on the ramp.")
    rows = lab.reproduce_ramp_tables()
    header = ["table", "height [in]", "shock", "oil"]
    for c in lab.RowResult.COLUMNS:
        header += [f"{c} measured", f"{c} ours", f"{c} error"]
    table = []
    for r in rows:
        cells = [r.row.table, r.row.height_in, "inertial" if r.row.inertial else "conventional", r.row.oil]
        for c in lab.RowResult.COLUMNS:
            cells += [getattr(r.row, c), f"{r.simulated[c]:.4g}", f"{r.error(c):+.1f}"]
        table.append(cells)
    sec.tables["table1_2.csv"] = (header, table)
    agree = lab.agreement(rows)
    dry = lab.agreement([lab.simulate_row(r.row, friction=False) for r in rows])
    sec.tables["table1_2_agreement.csv"] = (
        ["column", "median error (1 lb friction)", "worst error (1 lb friction)", "median error (no friction)",
         "worst error (no friction)"],
        [[c, f"{agree[c]['median']:.1f}", f"{agree[c]['worst']:.1f}", f"{dry[c]['median']:.1f}",
          f"{dry[c]['worst']:.1f}"] for c in lab.RowResult.COLUMNS])
    h = lab.headline(rows)
    sec.numbers = {
        "jerk_reduction_18_holes_10W": {"thesis": 29.0, "measured_rows": h["measured_jerk_reduction"],
                                        "ours": h["simulated_jerk_reduction"], "unit": "%"},
        "acceleration_reduction_18_holes_10W": {"thesis": 19.0, "measured_rows": h["measured_acceleration_reduction"],
                                                "ours": h["simulated_acceleration_reduction"], "unit": "%"},
        **{f"median_error_{c}": {"ours": agree[c]["median"], "unit": "points" if c == "overshoot_percent" else "%"}
           for c in lab.RowResult.COLUMNS},
    }
    design = lab.lab_valve_design(18, "10W")
    sec.findings = [
        "Median / worst error per column (overshoot in points, the rest in % of measured): " + "; ".join(
            f"{c} {agree[c]['median']:.0f} / {agree[c]['worst']:.0f}" for c in lab.RowResult.COLUMNS) + ".",
        "Jerk leaves out the 1 lb Coulomb friction's jump at each reversal (an impulse in the ideal model, whose "
        "regularised height would only measure the smoothing velocity; the lab's filtered meter could not show it "
        "either). Without the friction at all the medians become: " + "; ".join(
            f"{c} {dry[c]['median']:.0f}" for c in lab.RowResult.COLUMNS) + ".",
        f"Table 2's own 10W pair gives {h['measured_jerk_reduction']:.1f} % less jerk and "
        f"{h['measured_acceleration_reduction']:.1f} % less acceleration (the text says 29 % and 19 %); our simulation "
        f"gives {h['simulated_jerk_reduction']:.1f} % and {h['simulated_acceleration_reduction']:.1f} %.",
        f"The rig's valve is not given. Derived with the design procedure it has omega_n = "
        f"{design.natural_frequency:.0f} rad/s (eq. 2.14 gives {design.polynomial_frequency:.1f} rad/s, "
        f"far outside its "
        f"ranges, so the 20 rad/s floor applies) and a travel of {design.max_opening / INCH:.1f} in; the real valve "
        f"was clearly different (the measured overshoot with the valve drops to about 30 %, ours hardly moves), so "
        f"the inertial rows are not reproduced. Oil density 870 kg/m^3 (not printed).",
    ]
    conventional = lab.agreement([r for r in rows if not r.row.inertial])
    sec.numbers["conventional_median_overshoot_error"] = {"ours": conventional["overshoot_percent"]["median"],
                                                          "unit": "points"}
    sec.findings.insert(1, "Conventional rows alone (the damper fully specified by the thesis): median error "
                        + "; ".join(
        f"{c} {conventional[c]['median']:.0f}" for c in lab.RowResult.COLUMNS) + ".")
    inertial = lab.agreement([r for r in rows if r.row.inertial])
    sec.numbers["inertial_median_overshoot_error"] = {"ours": inertial["overshoot_percent"]["median"], "unit": "points"}
    pair = "Table 2's 18-hole SAE 10W pair, inertial valve against conventional"
    sec.check(f"'For a ramp input in the laboratory a 29 per cent reduction of jerk': our simulation of {pair} "
              f"(the valve from the design procedure)", h["simulated_jerk_reduction"], "%", printed_digits(29.0, 2))
    sec.check(f"... 'and a 19 per cent reduction of acceleration': our simulation of {pair}",
              h["simulated_acceleration_reduction"], "%", printed_digits(19.0, 2))
    sec.check(f"The 29 per cent follows from the thesis's own rows: peak jerk of {pair}, as printed",
              h["measured_jerk_reduction"], "%", printed_digits(29.0, 2))
    sec.check(f"The 19 per cent follows from the thesis's own rows: peak acceleration of {pair}, as printed",
              h["measured_acceleration_reduction"], "%", printed_digits(19.0, 2))
    close = "'reasonably close': read as a median error of at most 10 points of overshoot (no number printed)"
    sec.check("'The reasonably close correlation of the experimental results to the computer solution for ... the "
              "conventional double-acting type' (Chapter IV): median overshoot error of the conventional rows",
              conventional["overshoot_percent"]["median"], "points", at_most(10.0, close))
    sec.check("... 'and the inertial valve type': median overshoot error of the inertial rows",
              inertial["overshoot_percent"]["median"], "points", at_most(10.0, close))
    _identified_valve(sec, quick)
    return sec


def _identified_valve(sec: Section, quick: bool) -> None:
    """The rig's valve identified from Table 1's inertial rows, Table 2's predicted, and the 29 % / 19 %
    headline with it (issue 15, part 4): findings, numbers and a table added to ``sec``, its verdict
    and its other numbers untouched."""
    from smoothride.thesis.lab_rig import FIT_COLUMNS, identify_lab_valve, peak_errors

    p = 2  # natural frequency and travel
    lv = identify_lab_valve(global_points=8 if quick else 32, starts=1 if quick else 2, bootstrap=0 if quick else 8,
                            max_evaluations=(10 if quick else 30) * (p + 1))
    fit = lv.identification
    h = lab.headline(lv.results)
    fit_err, check_err = peak_errors(lv.results, lv.fit_rows), peak_errors(lv.results, lv.check_rows)
    conventional = next(r for r in lv.results if not r.row.inertial and r.row.holes == 18 and r.row.oil == "10W")

    def shown(name, scale, unit):
        v, (lo, hi) = fit.value(name) / scale, (x / scale for x in fit.interval(name))
        return f"{v:.3g} {unit} (95 % interval {lo:.3g} to {hi:.3g})"

    wn = shown("valve.natural_frequency", 1.0, "rad/s")
    travel = shown("valve.max_opening", INCH, "in")
    split = ("fitted to the overshoot, peak |acceleration| and peak |jerk| of Table 1's 8 inertial rows (24 holes; "
             "10W, 20W, 30 and 40 oils) and checked on Table 2's 2 inertial rows (18 holes; hydraulic oil and 10W, "
             "the headline's run), which the fit never sees")
    rows = []
    for r in lv.results:
        if not r.row.inertial:
            continue
        role = "fit" if r.row in lv.fit_rows else "check" if r.row in lv.check_rows else "-"
        sim_acc = max(abs(r.simulated["max_acceleration"]), abs(r.simulated["min_acceleration"]))
        sim_jerk = max(abs(r.simulated["max_jerk"]), abs(r.simulated["min_jerk"]))
        rows.append([r.row.table, r.row.height_in, r.row.oil, role, r.row.overshoot_percent,
                     f"{r.simulated['overshoot_percent']:.1f}",
                     max(abs(r.row.max_acceleration), abs(r.row.min_acceleration)),
                     f"{sim_acc:.0f}", max(abs(r.row.max_jerk), abs(r.row.min_jerk)), f"{sim_jerk:.0f}"])
    sec.tables["table1_2_identified_valve.csv"] = (
        ["table", "height [in]", "oil", "rows used to", "overshoot measured [%]", "overshoot ours [%]",
         "peak |acceleration| measured [in/s^2]", "peak |acceleration| ours [in/s^2]",
         "peak |jerk| measured [in/s^3]", "peak |jerk| ours [in/s^3]"], rows)
    follows = (abs(h["simulated_jerk_reduction"] - 29.0) <= 10.0
               and abs(h["simulated_acceleration_reduction"] - 19.0) <= 10.0)
    trusted = not [w for w in fit.warnings if "identifiable" in w or "bound" in w or "correlated" in w]
    sec.numbers["identified_valve"] = {
        "split": {"fit": "Table 1 inertial rows (8)", "check": "Table 2 inertial rows (2)"},
        "columns": list(FIT_COLUMNS),
        "parameters": fit.as_dict()["parameters"], "warnings": list(fit.warnings),
        "condition_number": fit.condition_number, "evaluations": fit.evaluations, "converged": fit.converged,
        "median_error_fit_rows": fit_err, "median_error_check_rows": check_err,
        "jerk_reduction_18_holes_10W": {"thesis": 29.0, "ours": h["simulated_jerk_reduction"], "unit": "%"},
        "acceleration_reduction_18_holes_10W": {"thesis": 19.0, "ours": h["simulated_acceleration_reduction"],
                                                "unit": "%"},
        "headline_follows": bool(follows and trusted),
    }
    verdict = ("follows" if follows and trusted else
               "does not follow" if trusted else "cannot be judged (the valve is not identified)")
    def errors(err):
        return ", ".join(f"{c} {err[c]:.0f}" for c in FIT_COLUMNS)

    def change(value, what):
        return f"{value:.1f} % less {what}" if value >= 0 else f"{-value:.1f} % more {what}"

    quality = ("The fit is poor: the two free parameters cannot make the model's valve behave like the rig's, and the "
               "checked rows are not predicted" if check_err["overshoot_percent"] > 10 or check_err["peak_jerk"] > 25
               else "The checked rows are predicted about as well as the fitted ones")
    warned = f" Warnings: {'; '.join(fit.warnings)}." if fit.warnings else ""
    sec.findings.append(
        f"Identified valve (issue 15): one valve for every inertial run, its natural frequency and travel {split}; "
        f"its mass, zeta = 0.25, f_v and Av_max = 0.196 in^2 as above. omega_n = {wn}, travel r_max = {travel} "
        f"(condition number {fit.condition_number:.3g}, {fit.evaluations} evaluations, "
        f"{'converged' if fit.converged else 'not converged'}; intervals from the Jacobian"
        f"{', checked by a residual bootstrap' if fit.bootstrap_samples else ''}).{warned} Median |error| (overshoot "
        f"in points, peaks in %): fitted rows {errors(fit_err)}; checked rows {errors(check_err)}. {quality}. With "
        f"the identified valve Table 2's 10W pair gives {change(h['simulated_jerk_reduction'], 'jerk')} and "
        f"{change(h['simulated_acceleration_reduction'], 'acceleration')} (thesis: 29 % and 19 % less; the "
        f"conventional run as above, {conventional.simulated['max_jerk']:.0f} in/s^3 max jerk): the headline "
        f"{verdict}, read as both reductions within 10 points of the thesis's.")


def figures_13_14(quick: bool = False) -> Section:
    """Force against velocity of the lab damper: eq. 2.5 (theory) against eq. 3.1 (measured fit).

    Parameters
    ----------
    quick : bool
        Coarser grids and fewer cases, for a fast check (the verdicts may differ).

    Returns
    -------
    Section
        Its claim, findings, numbers, tables, figures and verdict.
    """
    sec = Section("fig13_14", "Figures 13-14: damper force against velocity",
                  "Measured forces are 0.92 of the Hagen-Poiseuille and 0.79 of the Bernoulli prediction (eq. 3.1).")
    v = np.linspace(0.0, 42.1, 60)  # the shaper's speeds reached 42.1 in/s
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7, 4))
    rows = []
    for oil in VISCOSITY_REYN:
        fitted = lab.conventional_damper(24, oil)
        theory = replace(fitted, viscous_coefficient=fitted.viscous_coefficient / lab.VISCOUS_CORRECTION,
                         bernoulli_coefficient=fitted.bernoulli_coefficient / lab.BERNOULLI_CORRECTION,
                         coulomb_friction=0.0)
        fitted = replace(fitted, coulomb_friction=0.0)
        f_fit, f_th = damper_force(fitted, v * INCH) / POUND_FORCE, damper_force(theory, v * INCH) / POUND_FORCE
        (line,) = ax.plot(v, f_fit, label=f"{oil}: eq. 3.1")
        ax.plot(v, f_th, "--", color=line.get_color(), lw=0.8)
        rows.append([oil, f"{f_th[-1]:.2f}", f"{f_fit[-1]:.2f}"])
    ax.set_xlabel("velocity [in/s]")
    ax.set_ylabel("force [lb] (dashed: eq. 2.5)")
    ax.legend(fontsize=8)
    ax.grid(True, alpha=0.3)
    sec.figures["fig13_14.png"] = finish(fig)
    sec.tables["fig13_14.csv"] = (["oil", "eq. 2.5 force at 42.1 in/s [lb]", "eq. 3.1 force at 42.1 in/s [lb]"], rows)
    sec.findings = ["Curves drawn from the 24-hole damper's geometry; the measured points of Figure 14 are not "
                    "in our copy, so only the two laws can be shown (the 0.92 and 0.79 factors are the thesis's fit). "
                    "With no measured point there is no claim to check: the section is not judged."]
    return sec


def eq_2_14_accuracy(quick: bool = False) -> Section:
    """Eq. 2.14 against the best valve frequency found by full simulation on a sample of its range.

    Parameters
    ----------
    quick : bool
        Coarser grids and fewer cases, for a fast check (the verdicts may differ).

    Returns
    -------
    Section
        Its claim, findings, numbers, tables, figures and verdict.
    """
    from scipy.stats import qmc

    from smoothride.reproduce.chapter2 import PROGRAM_CONVENTION

    sec = Section("eq2_14", "Eq. 2.14: accuracy of the valve-frequency polynomial",
                  "'Accuracy of better than 5 per cent can be expected for any combination of the variables in the "
                  "range' (Ac 0.005-0.09 in^2, A 0.375-1.6 in^2, Kt 600-1850 lb/in, m2 0.2-0.55 lb s^2/in).",
                  convention=PROGRAM_CONVENTION)
    n = 16 if quick else 64
    sample = qmc.scale(qmc.Sobol(4, seed=7).random(n), [0.005, 0.375, 600, 0.2], [0.09, 1.6, 1850, 0.55])
    grid = np.arange(20.0, 200.1, 10.0 if quick else 5.0)
    base = thesis_car(1)
    assert isinstance(base.damper, InertialValveDamper)
    rows, error_pairs = [], []
    for ac, a, kt, m2 in sample:
        car = replace(base, tire_rate=kt * POUND_FORCE / INCH, unsprung_mass=m2 * _LB_S2_IN)
        orifice = replace(base.damper.orifice, piston_area=a * INCH**2, orifice_area=ac * INCH**2)
        car = car.with_damper(replace(base.damper, orifice=orifice))

        def car_at(w, car=car):
            return retune_valve(car, w, area_ratio=eq.AREA_RATIO, damping_ratio=eq.VALVE_DAMPING_RATIO, keep="spring")

        jerks = np.array([s.max_jerk for s in simulate_batch([car_at(w) for w in grid], Step(INCH), 1.3)])
        best = float(grid[int(np.argmin(jerks))])
        rule = _fastest_passing_rule(car_at)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            poly = float(eq.valve_natural_frequency(a / ac, math.sqrt(kt / m2)))
        err = (poly / best - 1.0) * 100.0
        rule_err = (poly / rule - 1.0) * 100.0
        error_pairs.append((err, rule_err))
        rows.append([f"{ac:.4f}", f"{a:.3f}", f"{kt:.0f}", f"{m2:.3f}", f"{best:g}", f"{rule:.1f}", f"{poly:.1f}",
                     f"{err:+.1f}", f"{rule_err:+.1f}"])
    errors = np.array(error_pairs)
    sec.tables["eq2_14.csv"] = (["Ac [in^2]", "A [in^2]", "Kt [lb/in]", "m2 [lb s^2/in]",
                                 "best omega_n, lowest max jerk [rad/s]", "fastest passing the too-fast rule [rad/s]",
                                 "eq. 2.14 [rad/s]", "error vs lowest jerk [%]", "error vs rule [%]"], rows)
    within = float(np.mean(np.abs(errors[:, 0]) <= 5.0) * 100)
    within_rule = float(np.mean(np.abs(errors[:, 1]) <= 5.0) * 100)
    sec.numbers = {"median_abs_error": {"thesis": "< 5", "ours": float(np.median(np.abs(errors[:, 0]))), "unit": "%"},
                   "median_abs_error_rule": {"thesis": "< 5", "ours": float(np.median(np.abs(errors[:, 1]))),
                                             "unit": "%"},
                   "share_within_5_percent": {"ours": within, "unit": "%"},
                   "share_within_5_percent_rule": {"ours": within_rule, "unit": "%"}, "combinations": n}
    sec.findings = [
        f"Over {n} Sobol-sampled combinations (m1, k, Cv, Cb of the medium car; each valve in the thesis program's "
        f"convention: K = 1.0 lb/in held, M = K/omega_n^2, the text's f_v; Av_max = 2.5 Ac; zeta = 0.25; "
        f"r_max = A2/omega_n^2; best = lowest maximum step jerk on a {grid[1] - grid[0]:g} rad/s grid from 20 to 200): "
        f"median |error| {np.median(np.abs(errors[:, 0])):.0f} %, {within:.0f} % of cases within 5 %. Taking instead "
        f"the fastest valve that passes the thesis's too-fast rule (its own procedure): median |error| "
        f"{np.median(np.abs(errors[:, 1])):.0f} %, {within_rule:.0f} % within 5 %.",
        "The thesis's best value came from nine candidate frequencies per combination and from its closed form; ours "
        "from the full nonlinear model with the maximum jerk as criterion, which past the too-fast limit is set by "
        "the second peak.",
    ]
    every = "'for any combination of the variables in the range': every one"
    sec.check(f"'Accuracy of better than 5 per cent ... for any combination': the share of our {n} combinations "
              f"where eq. 2.14 is within 5 % of the valve with the lowest peak step jerk", within, "%",
              at_least(100.0, every))
    sec.check(f"... the share of our {n} combinations where eq. 2.14 is within 5 % of the fastest valve passing the "
              f"thesis's too-fast rule (its own way of choosing)", within_rule, "%", at_least(100.0, every))
    return sec


def _fastest_passing_rule(car_at, low: float = 20.0, high: float = 200.0, iterations: int = 8) -> float:
    """Highest valve frequency in [low, high] whose step jerk passes the too-fast rule (bisection)."""
    from smoothride.design.closed_form import valve_too_fast
    from smoothride.simulation import simulate

    def too_fast(w):
        r = simulate(car_at(w), Step(INCH), 0.15)
        return valve_too_fast(r.time, r["body_jerk"])

    if too_fast(low):
        return low
    if not too_fast(high):
        return high
    for _ in range(iterations):
        mid = 0.5 * (low + high)
        low, high = (mid, high) if not too_fast(mid) else (low, mid)
    return 0.5 * (low + high)


def half_car(quick: bool = False) -> Section:
    """Figures 30-31: the half car of Appendix D striking a 1-inch rise at 30 mph.

    Parameters
    ----------
    quick : bool
        Coarser grids and fewer cases, for a fast check (the verdicts may differ).

    Returns
    -------
    Section
        Its claim, findings, numbers, tables, figures and verdict.
    """
    from smoothride.simulation import simulate
    from smoothride.thesis.presets import HALF_CAR_SPEED_IPS, thesis_half_car
    from smoothride.units import quantity

    sec = Section("fig30_31", "Figures 30-31: the half car of Appendix D at 30 mph",
                  "Striking a 1-inch rise at 30 mph (front wheel first, rear 0.239 s later), the half car with "
                  "inertial-valve dampers shows less jerk and less third derivative of pitch than with conventional "
                  "ones.")
    speed = quantity(HALF_CAR_SPEED_IPS, "m/s")
    runs = {name: simulate(thesis_half_car(inertial), Step(INCH), 1.3, speed=speed)
            for name, inertial in (("inertial valve", True), ("conventional (valve fixed)", False))}
    plt = pyplot()
    fig, axes = plt.subplots(2, 2, figsize=(10, 6), sharex=True)
    for name, r in runs.items():
        axes[0, 0].plot(r.time, r["heave_displacement"] / INCH, label=name)
        axes[0, 1].plot(r.time, np.degrees(r["pitch"]), label=name)
        axes[1, 0].plot(r.time, r["heave_jerk"] / INCH, label=name)
        axes[1, 1].plot(r.time, np.degrees(r["pitch_jerk"]), label=name)
    labels = ("heave [in]", "pitch [deg]", "heave jerk [in/s^3]", "third derivative of pitch [deg/s^3]")
    for ax, label in zip(axes.ravel(), labels):
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[0, 0].legend()
    for ax in axes[1]:
        ax.set_xlabel("time [s]")
    sec.figures["fig30_31.png"] = finish(fig)

    def peaks(r):
        return {"heave_jerk": float(np.max(np.abs(r["heave_jerk"])) / INCH),
                "pitch_jerk": float(np.degrees(np.max(np.abs(r["pitch_jerk"])))),
                "heave": float(np.max(np.abs(r["heave_displacement"])) / INCH),
                "pitch": float(np.degrees(np.max(np.abs(r["pitch"]))))}

    p = {name: peaks(r) for name, r in runs.items()}
    iv, cv = p["inertial valve"], p["conventional (valve fixed)"]
    sec.tables["fig30_31.csv"] = (
        ["dampers", "peak |heave jerk| [in/s^3]", "peak |third derivative of pitch| [deg/s^3]", "peak |heave| [in]",
         "peak |pitch| [deg]"],
        [[name, f"{v['heave_jerk']:.0f}", f"{v['pitch_jerk']:.0f}", f"{v['heave']:.3f}", f"{v['pitch']:.3f}"]
         for name, v in p.items()])
    cut_h = (1 - iv["heave_jerk"] / cv["heave_jerk"]) * 100
    cut_p = (1 - iv["pitch_jerk"] / cv["pitch_jerk"]) * 100
    sec.numbers = {"heave_jerk_reduction": {"ours": cut_h, "unit": "%"},
                   "pitch_jerk_reduction": {"ours": cut_p, "unit": "%"}}
    sec.findings = [
        f"Peak |heave jerk| {iv['heave_jerk']:.0f} against {cv['heave_jerk']:.0f} in/s^3 ({cut_h:.0f} % less); peak "
        f"|third derivative of pitch| {iv['pitch_jerk']:.0f} against {cv['pitch_jerk']:.0f} deg/s^3 "
        f"({cut_p:.0f} % less); peak heave {iv['heave']:.2f} against {cv['heave']:.2f} in, peak pitch "
        f"{iv['pitch']:.2f} against {cv['pitch']:.2f} deg. The thesis gives no numbers for Figures 30-31.",
        "Model: eqs. D.1-D.4 as the library's rigid body on corners (the quarter car's damper and valve equations "
        "at each axle); valve at the text's 65 rad/s (the program used 70), zeta = 0.25.",
    ]
    read = "'less' jerk, as Figure 31's curves show it (the figure is missing from our copy; no number printed)"
    sec.check("Figure 31: the inertial valves give the body less jerk than conventional dampers: the cut in peak "
              "|heave jerk|", cut_h, "%", more_than(0.0, read))
    sec.check("... and less third derivative of pitch: the cut in its peak", cut_p, "%", more_than(0.0, read))
    return sec


def release_overshoot(holes: int, oil: str, displacement_in: float) -> float:
    """First overshoot [%] of the lab rig's body released from ``displacement_in`` (valve fixed).

    Parameters
    ----------
    holes : int
        Orifice holes of the piston: 24 or 18.
    oil : str
        The oil, a key of :data:`~smoothride.thesis.data.VISCOSITY_REYN`.
    displacement_in : float
        Initial displacement of the body [in].

    Returns
    -------
    float
        The largest excursion past equilibrium, over the initial displacement [%].
    """
    from smoothride.simulation import InitialState, simulate

    car = lab.rig(lab.conventional_damper(holes, oil))
    d = displacement_in * INCH
    x = simulate(car, Step(0.0), 3.0, initial=InitialState.held_body(car, d))["body_displacement"]
    return float(max(0.0, -np.min(x)) / d * 100.0)


def table_4(quick: bool = False) -> Section:
    """Table 4: release from a displaced position, first overshoot, by simulation.

    Parameters
    ----------
    quick : bool
        Coarser grids and fewer cases, for a fast check (the verdicts may differ).

    Returns
    -------
    Section
        Its claim, findings, numbers, tables, figures and verdict.
    """
    from smoothride.thesis.data import RELEASE_TESTS

    sec = Section("table4", "Table 4: release from a displaced position",
                  "Released from a displaced position, the rig's body overshoots 0-50 % depending on oil and holes; "
                  "the 18-hole SAE 10W damper (15 %) matches the damping of real cars (12 % rebound, 25 % "
                  "compression on average).")
    rows, differences, simulated = [], [], []
    for r in RELEASE_TESTS:
        ours = release_overshoot(r.holes, r.oil, r.displacement_in)
        simulated.append(ours)
        differences.append(ours - r.overshoot_percent)
        rows.append([r.displacement_in, r.oil, r.holes, r.overshoot_percent, f"{ours:.1f}",
                     f"{ours - r.overshoot_percent:+.1f}"])
    sec.tables["table4.csv"] = (["displacement [in]", "oil", "holes", "measured overshoot [%]", "ours [%]",
                                 "difference [points]"], rows)
    errors = np.abs(differences)
    sec.numbers = {"median_abs_difference": {"ours": float(np.median(errors)), "unit": "points"},
                   "worst_abs_difference": {"ours": float(np.max(errors)), "unit": "points"}}
    sec.findings = [
        f"Median difference {np.median(errors):.0f} points, worst {np.max(errors):.0f} (the body held and let go, "
        "the wheel at its static balance, the valve fixed, 1 lb Coulomb friction). The simulated rig is "
        "less damped than the real one for the thin oils and more for the thick ones: the lab's damping varied "
        "with temperature (the viscosities are rated at 80 F) and with friction, possible causes we do not model.",
    ]
    for r, ours in zip(RELEASE_TESTS, simulated):
        sec.check(f"Table 4: released from {r.displacement_in:g} in, {r.oil} oil, {r.holes} holes, the body overshoots "
                  f"{r.overshoot_percent:g} %", ours, "%",
                  printed_digits(float(r.overshoot_percent), max(1, len(str(int(r.overshoot_percent)))),
                                 "a measured overshoot printed to the per cent"))
    return sec
