"""Chapter I's comfort indices and Appendices A (the jerk meter) and B (the comfort cams)."""

from __future__ import annotations

import math

import numpy as np

from smoothride.comfort import cams, indices, jerk_meter
from smoothride.figures import finish, pyplot
from smoothride.reproduce.base import Section, about, at_least, exactly, more_than, printed_digits
from smoothride.thesis.data import COMFORT_SURVEY
from smoothride.units import INCH


def comfort_indices(quick: bool = False) -> Section:
    """Chapter I: the comfort indices of the same motions disagree.

    Parameters
    ----------
    quick : bool
        Coarser grids and fewer cases, for a fast check (the verdicts may differ).

    Returns
    -------
    Section
        Its claim, findings, numbers, tables, figures and verdict.
    """
    sec = Section("chapter1", "Chapter I: comfort indices",
                  "'For equal values of acceleration and frequency, the various comfort indices may yield widely "
                  "differing index values' (Jacklin-Liddell, Janeway, Sperling).")
    cmp = indices.compare_comfort_indices()
    names = list(cmp.values)
    rows = [[f"{f:g}", f"{a:g}"] + [f"{cmp.values[n][i]:.3g} (#{cmp.ranks[n][i]})" for n in names]
            for i, (f, a) in enumerate(zip(cmp.frequency, cmp.acceleration))]
    sec.tables["chapter1_indices.csv"] = (["frequency [Hz]", "acceleration [m/s^2]"] + [f"{n} (rank)" for n in names],
                                          rows)
    sec.numbers = {"rankings_agree": cmp.rankings_agree}
    sec.findings = [f"Five sinusoidal motions ranked by {len(names)} indices: the rankings "
                    + ("agree." if cmp.rankings_agree else "differ, as the thesis says.")]
    sec.check(f"'The various comfort indices may yield widely differing index values': the {len(names)} indices "
              f"rank the same five motions differently", not cmp.rankings_agree, "",
              exactly(True, "read as: they do not even agree on the order of the motions"))
    return sec


def jerk_meter_section(quick: bool = False) -> Section:
    """Appendix A: the seismic jerk meter, its error over frequency and its calibration.

    Parameters
    ----------
    quick : bool
        Coarser grids and fewer cases, for a fast check (the verdicts may differ).

    Returns
    -------
    Section
        Its claim, findings, numbers, tables, figures and verdict.
    """
    sec = Section("appendixA", "Appendix A: the jerk-measuring instrument",
                  "A seismic mass-spring-damper (643 rad/s, 4 % damping) reads jerk as its relative velocity below a "
                  "tenth of its natural frequency; on the slider-crank (22.2 in rod, 2.45 in crank, 34-213 rpm) the "
                  "jerk ranged from 119 to 29,300 in/s^3 (Figure 25).")
    plt = pyplot()
    w = np.logspace(0, math.log10(643.0), 200)
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.8))
    for meter, label in ((jerk_meter.THESIS_JERK_METER, "4 % (the thesis's)"), (jerk_meter.RECOMMENDED_JERK_METER,
                                                                             "20 % (recommended)")):
        err = jerk_meter.jerk_meter_amplitude_error(w, meter.natural_frequency, meter.damping_ratio)
        axes[0].semilogx(w, 100 * np.asarray(err), label=label)
    axes[0].axvline(64.3, color="k", ls="--", lw=0.8)
    axes[0].set_xlabel("frequency [rad/s]")
    axes[0].set_ylabel("amplitude error [%]")
    axes[0].set_ylim(-20, 40)
    axes[0].legend()
    rpm = np.linspace(34, 213, 40)
    peak = np.asarray(jerk_meter.slider_crank_peak_jerk(rpm * 2 * math.pi / 60)) / INCH
    axes[1].loglog(rpm, peak)
    axes[1].set_xlabel("crank speed [rpm]")
    axes[1].set_ylabel("peak jerk of the slider [in/s^3]")
    for ax in axes:
        ax.grid(True, which="both", alpha=0.3)
    sec.figures["appendixA.png"] = finish(fig)
    lo, hi = float(peak[0]), float(peak[-1])
    err10 = float(jerk_meter.jerk_meter_amplitude_error(64.3, 643.0, 0.04)) * 100
    sec.numbers = {"jerk_at_34_rpm": {"thesis": 119.0, "ours": lo, "unit": "in/s^3"},
                   "jerk_at_213_rpm": {"thesis": 29300.0, "ours": hi, "unit": "in/s^3"},
                   "error_at_a_tenth_of_natural_frequency": {"ours": err10, "unit": "%"}}
    sec.findings = [f"Exact slider-crank jerk: {lo:.1f} in/s^3 at 34 rpm and {hi:.0f} at 213 rpm (printed 119 and "
                    f"29,300: {(lo / 119 - 1) * 100:+.1f} % and {(hi / 29300 - 1) * 100:+.1f} %). Both printed values "
                    f"are below ours by about the same fraction ({(119 / lo - 1) * 100:.2f} % and "
                    f"{(29300 / hi - 1) * 100:.2f} %), so the thesis computed its jerk a little differently (an "
                    f"approximation of the slider-crank's kinematics, or slightly different speeds: printed to the "
                    f"rpm, the speeds alone would allow +/- {3 * 0.5 / 34 * 100:.1f} % and "
                    f"+/- {3 * 0.5 / 213 * 100:.1f} %, jerk going as the speed cubed).",
                    f"At a tenth of its natural frequency the 4 %-damped meter reads {err10:+.1f} % off in amplitude."]
    sec.check("Calibration: 'the speed of the crank ranged from 34 rpm ... which gave values of jerk that ranged from "
              "119 in/sec^3': the slider's peak jerk at 34 rpm", lo, "in/s^3", printed_digits(119.0, 3))
    sec.check("... 'to 29,300 in/sec^3' at 213 rpm", hi, "in/s^3",
              printed_digits(29300.0, 3, "the trailing zeros of 29,300 taken as placeholders"))
    sec.check("Below 1/10 of the natural frequency 'the ratio of actual displacement to static displacement (q) is "
              "approximately one': q of the 4 %-damped meter at a tenth of 643 rad/s", 1.0 + err10 / 100.0, "",
              about(1.0, 0.05, "'approximately one' prints no digits; read as within 5 %, the accuracy the thesis "
                               "asks of its design equations"))
    return sec


def comfort_cams(quick: bool = False) -> Section:
    """Appendix B: the cycloidal cam's maxima of Table 5 and the survey's answers.

    Parameters
    ----------
    quick : bool
        Coarser grids and fewer cases, for a fast check (the verdicts may differ).

    Returns
    -------
    Section
        Its claim, findings, numbers, tables, figures and verdict.
    """
    sec = Section("appendixB", "Appendix B and Table 5: jerk and ride comfort",
                  "With the same rise and similar acceleration, the smoother (cycloidal) ride was chosen as more "
                  "comfortable over 75 % of the time; 92 % chose it when its jerk was at least 750 in/s^3.")
    rows, errs, within = [], [], []
    for r in COMFORT_SURVEY:
        j, a, v = (float(x) for x in cams.cycloidal_cam_maxima(r.frequency_cpm / 60.0, r.stroke_in * INCH))
        j, a, v = j / INCH, a / INCH, v / INCH
        e = [(j / r.max_jerk - 1) * 100, (a / r.max_acceleration - 1) * 100, (v / r.max_velocity - 1) * 100]
        errs.append(max(abs(x) for x in e))
        allowed = _table5_precision(r)
        fits = all(abs(x) <= t for x, t in zip(e, allowed))
        within.append(fits)
        rows.append([r.frequency_cpm, r.stroke_in, r.max_jerk, f"{j:.0f}", r.max_acceleration, f"{a:.1f}",
                     r.max_velocity, f"{v:.2f}", f"{max(e, key=abs):+.1f}", "/".join(f"{t:.1f}" for t in allowed),
                     "yes" if fits else "no"])
    sec.tables["table5.csv"] = (["cpm", "stroke [in]", "max jerk printed", "ours", "max acc printed", "ours",
                                 "max vel printed", "ours", "worst error [%]", "allowed jerk/acc/vel error [%]",
                                 "within the printed precision"], rows)
    total = np.array([[r.a, r.b, r.c, r.d, r.e] for r in COMFORT_SURVEY]).sum(axis=0)
    smoother = float(total[2:].sum() / total.sum() * 100)
    larger = float(total[0] / total.sum() * 100)
    big = [r for r in COMFORT_SURVEY if r.max_jerk >= 750]
    big_share = float(sum(r.c + r.d + r.e for r in big) / sum(r.a + r.b + r.c + r.d + r.e for r in big) * 100)
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(9, 3.6))
    labels = [f"{r.frequency_cpm:g}/{r.stroke_in:g}" for r in COMFORT_SURVEY]
    bottom = np.zeros(len(COMFORT_SURVEY))
    names = ("A: larger jerk slightly better", "B: no difference", "C: smaller jerk slightly better",
             "D: smaller jerk better", "E: smaller jerk much better")
    for k, name in enumerate(names):
        counts = np.array([[r.a, r.b, r.c, r.d, r.e][k] for r in COMFORT_SURVEY])
        ax.bar(range(len(labels)), counts, bottom=bottom, label=name)
        bottom += counts
    ax.set_xticks(range(len(labels)), labels, rotation=45, fontsize=8)
    ax.set_xlabel("cam speed [cpm] / stroke [in]")
    ax.set_ylabel("subjects")
    ax.legend(fontsize=7)
    sec.figures["table5_survey.png"] = finish(fig)
    good = sum(e < 5 for e in errs)
    sec.numbers = {"rows_within_5_percent": {"ours": good, "of": len(errs)},
                   "chose_smoother": {"thesis": 75.0, "ours": smoother, "unit": "%"},
                   "chose_smoother_at_750": {"thesis": 92.0, "ours": big_share, "unit": "%"},
                   "chose_larger": {"thesis": 15.0, "ours": larger, "unit": "%"},
                   "rows_within_printed_precision": {"ours": sum(within), "of": len(within)}}
    sec.findings = [
        f"Cycloidal rise over half a revolution, mirrored return: {good} of {len(errs)} rows within 5 % of the printed "
        "maxima; the 175 cpm row's 633 in/s^2 is ten times too large (64.1 computed: a misprint of 63.3) and the "
        "150 cpm row repeats the 120 cpm, 0.30 in maxima.",
        f"Answers: {smoother:.0f} % chose the smaller-jerk ride as more comfortable to some extent "
        f"(thesis: over 75 %); {big_share:.0f} % where its jerk was at least 750 in/s^3 (thesis: 92 %).",
        f"{sum(within)} of {len(within)} rows agree with a cycloidal cam of their printed speed and stroke to the "
        "precision of those printed inputs (jerk goes as stroke x speed^3, acceleration as stroke x speed^2, velocity "
        "as stroke x speed: each input's half unit in its last digit, times that power, plus half a unit in the "
        "maximum's own last digit).",
    ]
    sec.check("Table 5's maxima are those of a cycloidal cam of the printed speed and stroke: rows whose jerk, "
              "acceleration and velocity all agree with ours to the precision of the printed speed, stroke and "
              "maxima", sum(within), "rows", exactly(len(within), "every row of Table 5"))
    sec.check("'The ride with the smaller value of jerk was chosen to be more comfortable to some extent over 75 per "
              "cent of the time'", smoother, "%", more_than(75.0, "'over 75 per cent'"))
    sec.check("'The ride with the larger value of jerk was considered to be \"only slightly more comfortable\" only "
              "15 per cent of the time' (answer A)", larger, "%", printed_digits(15.0, 2))
    sec.check("'92 per cent of the people subjected to a ride where the cycloidal cam provided a maximum value of "
              "jerk equal to or greater than 750 in/sec^3 chose the ride with the smaller value of jerk'", big_share,
              "%", printed_digits(92.0, 2))
    return sec


def _decimals(x: float) -> int:
    """Decimal places of a value as transcribed (0.56: 2; 0.3: 1; 750: 0)."""
    text = repr(float(x))
    return 0 if text.endswith(".0") else len(text.split(".")[1])


def _table5_precision(row) -> tuple[float, float, float]:
    """The relative error [%] of jerk, acceleration and velocity that Table 5's printed precision allows.

    Each maximum goes as stroke x speed^p (p = 3, 2, 1); a printed input stands for +/- half a unit
    in its last digit, so the maximum may be off by p times the speed's relative half unit plus the
    stroke's, and by half a unit in its own last printed digit.
    """
    speed = 0.5 * 10.0 ** -_decimals(row.frequency_cpm) / row.frequency_cpm
    stroke = 0.5 * 10.0 ** -_decimals(row.stroke_in) / row.stroke_in
    out = []
    for power, printed in ((3, row.max_jerk), (2, row.max_acceleration), (1, row.max_velocity)):
        own = 0.5 * 10.0 ** -_decimals(printed) / printed
        out.append((power * speed + stroke + own) * 100.0)
    return out[0], out[1], out[2]


def design_study_section(folder) -> Section:
    """The thesis's design study redone (from ``smoothride thesis-study --out DIR``).

    Parameters
    ----------
    folder : str or path-like
        The folder written by ``smoothride thesis-study --out DIR`` (its
        ``report.json``).

    Returns
    -------
    Section
        Its claim, findings, numbers, tables and verdict.
    """
    import json
    from pathlib import Path

    path = Path(folder) / "report.json"
    report = json.loads(path.read_text())
    sec = Section("design_study", "The design study behind eq. 2.14, redone by full simulation",
                  "669 combinations x 9 valve frequencies, the best of the nine fitted by a polynomial (eq. 2.14) to "
                  "better than 5 % over its ranges.")
    rows = []
    for target, fits in report["fits"].items():
        for name, entry in fits.items():
            fit = (entry["cv"] if "cv" in entry else entry["fit"]) if isinstance(entry, dict) else {}
            rows.append([target, name, f"{fit.get('median_abs', float('nan')):.1f}",
                         f"{fit.get('within_5', float('nan')):.0f}"])
    sec.tables["design_study_fits.csv"] = (["target", "law", "median |error| [%]", "within 5 % [% of cases]"], rows)
    printed = report["fits"]["optimum"]["eq. 2.14 as printed"]["fit"]
    penalty = report["jerk_penalty"]["eq. 2.14 as printed"]["median"]
    sec.numbers = {"eq_2_14_median_error": {"thesis": "< 5", "ours": printed["median_abs"], "unit": "%"},
                   "eq_2_14_jerk_penalty_median": {"ours": penalty, "unit": ""}, "combinations": report["combinations"]}
    sec.check("'Accuracy of better than 5 per cent can be expected for any combination of the variables in the "
              "range': the share of the redone study's combinations where eq. 2.14 as printed is within 5 % of the "
              "continuous optimum", printed["within_5"], "%", at_least(100.0, "'any combination': every one"))
    sec.findings = [f"{report['combinations']} combinations (full results and the fitted law in {folder}: "
                    f"report.json, results.parquet, fitted_law.json). Eq. 2.14 as printed against the continuous "
                    f"optimum: median |error| {printed['median_abs']:.0f} %, {printed['within_5']:.0f} % of cases "
                    f"within 5 %; designing with it costs a median {penalty:.2f}x the optimum's peak jerk."]
    return sec
